#pragma once
// Run-time numbers of the contact model (normal law, friction, damping), SI units, per unit
// thickness.
namespace sbfdem::dem {

template <class Scalar = double>
struct contact_params {
  // Area penalty (overlap_area_penalty): potential w(A) = k A^2 / 2, so F_n = k A |l_c| [N/m] and a
  // flat contact of length L behaves as a linear spring of stiffness k L^2 [N/m per m of overlap].
  Scalar area_stiffness = Scalar(1e12);  // k [N/m^4]
  // Munjiza potential contact (munjiza_potential): penalty p [Pa]; F = -p ∫ φ n dΓ.
  Scalar penalty = Scalar(1e8);
  Scalar tangential_stiffness = Scalar(1e7);  // k_t of the tangential spring [N/m^2 = Pa]
  Scalar friction_coefficient = Scalar(0.5);  // Coulomb μ [-]
  Scalar restitution = Scalar(1);    // target restitution e in (0, 1] (viscous_restitution)
  Scalar local_damping = Scalar(0);  // Cundall's local damping coefficient α in [0, 1)
};

}  // namespace sbfdem::dem
