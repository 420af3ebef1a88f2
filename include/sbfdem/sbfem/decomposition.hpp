#pragma once
// Decomposition strategies for the Z matrix of an S-element: the invariant subspace of the
// eigenvalues with positive real part, from one real Schur form, either by eigenvectors (back
// substitution, for the wanted eigenvalues only) or by reordering it (no eigenvectors; robust for
// repeated eigenvalues, Song CMAME 2004).
// The strategies are tags; their kernels are in impl/decomposition.ipp, compiled with the element.

namespace sbfdem::sbfem {

// Eigenvectors of the preconditioned Z (the book's route).
struct eigen_decomposition {};
// Ordered real Schur form of Z (no eigenvectors).
struct schur_decomposition {};
// Eigen route, switching to the Schur route when the eigenvector basis is ill-conditioned
// (1-norm condition number of the column-normalised displacement modes above max_condition).
struct automatic_decomposition {
  double max_condition = 1e8;
};

enum class strategy { eigen, schur };

inline const char* to_string(strategy s) { return s == strategy::eigen ? "eigen" : "schur"; }

}  // namespace sbfdem::sbfem
