#pragma once
// The compiled part of a program built with SBFDEM_SEPARATE_COMPILATION (core/config.hpp):
// include this in exactly one translation unit, e.g. a file sbfdem_src.cpp holding only
//   #include <sbfdem/src.hpp>
// and define SBFDEM_SEPARATE_COMPILATION for every translation unit of the program.
#if !defined(SBFDEM_SEPARATE_COMPILATION)
#error "<sbfdem/src.hpp> is only for programs built with SBFDEM_SEPARATE_COMPILATION (see sbfdem/core/config.hpp)"
#endif

#include "sbfdem/breakage/impl/grain_stress.ipp"
#include "sbfdem/sbfem/impl/element.ipp"
#include "sbfdem/sbfem/impl/quasi_static.ipp"
#include "sbfdem/sbfem/impl/stress.ipp"
