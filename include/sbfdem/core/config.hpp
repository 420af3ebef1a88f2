#pragma once
// How sbfdem is compiled. By default it is header-only: every function is defined in the headers.
// A program of many translation units can instead define SBFDEM_SEPARATE_COMPILATION in all of
// them and include <sbfdem/src.hpp> in exactly one: the heavy non-template kernels (S-element
// construction and stress recovery, which instantiate Eigen's dense decompositions, about a
// minute of compile time) are then compiled once instead of in every translation unit that
// includes them. The results are the same; only where the code is compiled changes.
#if defined(SBFDEM_SEPARATE_COMPILATION)
#define SBFDEM_DECL
#else
#define SBFDEM_DECL inline
#endif
