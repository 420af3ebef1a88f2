#pragma once
// Decomposition strategies for the Z matrix of an S-element: the invariant subspace of the
// eigenvalues with positive real part, from one real Schur form, by eigenvectors (back
// substitution, for the wanted eigenvalues only), by reordering it (no eigenvectors; robust for
// repeated eigenvalues, Song CMAME 2004) or by block Sylvester back substitution (neither).
// The strategies are tags; their kernels are in impl/decomposition.ipp, compiled with the element.

namespace sbfdem::sbfem {

// Eigenvectors of the preconditioned Z (the book's route).
struct eigen_decomposition {};
// Ordered real Schur form of Z (no eigenvectors).
struct schur_decomposition {};
// The wanted subspace as the graph over the wanted Schur coordinates, from one block back
// substitution of Sylvester equations in the (unordered) Schur form: no eigenvectors and no
// reordering; each equation couples a wanted with an unwanted block only, so repeated wanted
// eigenvalues do no harm (docs/method.md §1.5).
struct sylvester_decomposition {};
// Sylvester route, switching to the ordered Schur route (on the same Schur form) when its
// invariance residual exceeds 1e-10 or its basis is ill-conditioned (1-norm condition number of the
// column-normalised displacement modes above max_condition).
struct automatic_decomposition {
  double max_condition = 1e8;
};

enum class strategy { eigen, schur, sylvester };

inline const char* to_string(strategy s) {
  switch (s) {
    case strategy::eigen:
      return "eigen";
    case strategy::sylvester:
      return "sylvester";
    case strategy::schur:
      break;
  }
  return "schur";
}

}  // namespace sbfdem::sbfem
