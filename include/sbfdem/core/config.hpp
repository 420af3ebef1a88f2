#pragma once
// How sbfdem's kernels are compiled. The kernels are the non-template functions of the impl/*.ipp
// files (S-element construction, stress recovery, quasi-static solves, grain stress): they
// instantiate Eigen's dense decompositions, about a minute of compile time.
//
// Header-only (the default): a kernel is a function template with one unused, defaulted
// parameter. It is called exactly like a function, and a translation unit compiles it only if
// it calls it: including the umbrella header costs seconds, and a program pays for the
// S-element only where it builds one.
//
// SBFDEM_SEPARATE_COMPILATION: for a program of many translation units that use the kernels.
// Define it in all of them and include <sbfdem/src.hpp> in exactly one: the kernels are then
// plain functions, declared by the headers and compiled once. The results are the same; only
// where the code is compiled changes.
//
// SBFDEM_KERNEL opens the first declaration of a kernel, SBFDEM_KERNEL_DEF its out-of-line
// definition (a template may not repeat its default argument), SBFDEM_KERNEL_FRIEND befriends one.
#if defined(SBFDEM_SEPARATE_COMPILATION)
#define SBFDEM_KERNEL
#define SBFDEM_KERNEL_DEF
#define SBFDEM_KERNEL_FRIEND friend
#else
#define SBFDEM_KERNEL template <class = void>
#define SBFDEM_KERNEL_DEF template <class>
#define SBFDEM_KERNEL_FRIEND \
  template <class>           \
  friend
#endif
