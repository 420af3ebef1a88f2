#pragma once
// The traits bundle: compile-time choices of the simulation. Derive and override one alias:
//   struct my_traits : sbfdem::default_traits<> { using damping = sbfdem::dem::local_damping; };
#include "sbfdem/body/rigid.hpp"
#include "sbfdem/core/detection.hpp"
#include "sbfdem/dem/broad_phase.hpp"
#include "sbfdem/dem/contact_law.hpp"
#include "sbfdem/dem/damping.hpp"
#include "sbfdem/dem/friction.hpp"
#include "sbfdem/dem/integrator.hpp"
#include "sbfdem/dem/munjiza.hpp"
#include "sbfdem/dem/profiler.hpp"
#include "sbfdem/parallel/serial_threads.hpp"

namespace sbfdem {

// No breakage: the host skips every stress computation at compile time.
struct no_breakage {};

template <class Scalar = double>
struct default_traits {
  using scalar_type = Scalar;
  using broad_phase = dem::cell_grid;
  using contact_law = dem::overlap_area_penalty;
  using friction = dem::coulomb_spring;
  using damping = dem::no_damping;
  using integrator = dem::velocity_verlet;
  using breakage_model = no_breakage;
  using profiler = sbfdem::no_profiler;  // stage timing hooks (optional in a user's traits)
  // How the loops of a step run (parallel/serial_threads.hpp; optional in a user's traits):
  // parallel::openmp_threads shares them among OpenMP threads with the same results.
  using threads = parallel::serial_threads;
  // How a grain moves (optional in a user's traits): body::rigid, or body::deformable
  // (body/deformable.hpp: each grain's S-element deformation integrated with it).
  using body_model = body::rigid;
};

namespace detail {
template <class T>
using profiler_alias_t = typename T::profiler;
template <class T>
using threads_alias_t = typename T::threads;
template <class T>
using body_model_alias_t = typename T::body_model;
}  // namespace detail

// Traits::profiler when declared, else sbfdem::no_profiler.
template <class Traits>
using profiler_t = detected_or_t<sbfdem::no_profiler, detail::profiler_alias_t, Traits>;
// Traits::threads when declared, else parallel::serial_threads.
template <class Traits>
using threads_t = detected_or_t<parallel::serial_threads, detail::threads_alias_t, Traits>;
// Traits::body_model when declared, else body::rigid.
template <class Traits>
using body_model_t = detected_or_t<body::rigid, detail::body_model_alias_t, Traits>;

}  // namespace sbfdem
