// The threading policies (parallel/): every block of a loop visited once, the exception of the
// lowest block rethrown; and a crushing run with walls, friction, damping and breakage under
// openmp_threads on 1, 2 and 3 threads ending in the serial policy's state hash, bit for bit.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "sanitizer.hpp"
#include "sbfdem/breakage/criteria.hpp"
#include "sbfdem/breakage/model.hpp"
#include "sbfdem/breakage/strength.hpp"
#include "sbfdem/parallel/openmp_threads.hpp"
#include "sbfdem/parallel/serial_threads.hpp"
#include "sbfdem/simulation/simulation.hpp"
#include "sbfdem/testing/grain_stub.hpp"

namespace b = sbfdem::breakage;
namespace par = sbfdem::parallel;
using sbfdem::vec2;

namespace {

// How often each item of [0, n) was visited, and whether every block was [k block, (k+1) block).
template <class Policy>
std::vector<int> visits(const Policy& policy, std::size_t n, std::size_t block, bool& aligned, bool& threads_ok) {
  std::vector<int> seen(n, 0);  // each block writes only its own items
  std::atomic<bool> blocks_aligned{true}, thread_in_range{true};
  policy.for_blocks(n, block, [&](std::size_t begin, std::size_t end, std::size_t thread) {
    if (begin % block != 0 || end != std::min(n, begin + block)) blocks_aligned = false;
    if (thread >= policy.thread_count()) thread_in_range = false;
    for (std::size_t i = begin; i < end; ++i) ++seen[i];
  });
  aligned = blocks_aligned;
  threads_ok = thread_in_range;
  return seen;
}

template <class Policy>
void check_partition(const Policy& policy) {
  for (const std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(255), std::size_t(256), std::size_t(1000)}) {
    CAPTURE(n);
    bool aligned = false, threads_ok = false;
    const std::vector<int> seen = visits(policy, n, 64, aligned, threads_ok);
    CHECK(seen == std::vector<int>(n, 1));
    CHECK(aligned);
    CHECK(threads_ok);
  }
}

// The first block that throws is the one reported, whichever thread ran it first.
template <class Policy>
std::string first_error(const Policy& policy) {
  try {
    policy.for_blocks(100, 1, [](std::size_t begin, std::size_t, std::size_t) {
      if (begin == 37 || begin == 61 || begin == 98) throw std::runtime_error("block " + std::to_string(begin));
    });
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "none";
}

template <class Threads>
struct crush_traits : sbfdem::default_traits<> {
  using damping = sbfdem::dem::local_damping;
  using breakage_model = b::stress_breakage<b::tensile_at_centre<double>>;
  using threads = Threads;
};

struct run_result {
  std::uint64_t hash = 0;
  std::size_t events = 0, grains = 0, contacts = 0, candidates = 0;
  double energy = 0;
};

// cols x cols random heptagons of 1 cm, placed overlapping their neighbours, in a box whose lid
// moves down at 1 m/s; weak grains of
// Weibull-random strength break (the scene of test_breakage_model's crushing run, larger).
template <class Threads>
run_result crush(std::size_t threads, int cols, int steps) {
  using traits = crush_traits<Threads>;
  const double cell = 0.01, w = cols * cell;
  sbfdem::simulation_params_for<traits> p;
  p.contact.law.area_stiffness = 1e13;
  p.contact.damping.coefficient = 0.3;
  p.time_step = 4e-6;
  p.time_step_safety = 0.5;
  b::model_params mp = b::default_model_params();
  mp.guards.min_size = 0.004;
  mp.on_unstable_fragments = b::time_step_rule::reduce_time_step;
  // Under the sanitizer one linear element per edge: the resolved S-elements (built for every grain
  // checked) made this test 356 s there; threading, not the element layout, is what it checks.
  if (sbfdem_test::sanitized) mp.discretisation = b::grain_discretisation::uniform();
  const b::tensile_at_centre<double> criterion{2e3, {cell, 3.0, true, 5}};
  sbfdem::basic_simulation<traits> sim(p, typename traits::breakage_model(criterion, {}, mp));
  if constexpr (std::is_same_v<Threads, par::openmp_threads>) sim.threads().threads = threads;
  for (int i = 0; i < cols * cols; ++i) {
    const double turn = b::uniform_open01(9, std::uint64_t(i)) * 2 * sbfdem::pi;
    const vec2 centre((i % cols + 0.5) * cell, (i / cols + 0.5) * cell);
    sim.add_grain(sbfdem::testing::regular_polygon<double>(7, 0.5 * cell, turn, centre), 2650.0);
  }
  sim.add_half_plane(vec2(0, 0), vec2(1, 0));
  sim.add_half_plane(vec2(0, 1), vec2(0, 0));
  const auto side = sim.add_segment(vec2(w, 0), vec2(w, 2 * w));
  sim.set_wall_friction(side, 0.2);
  sim.add_half_plane(vec2(1, w), vec2(0, w), vec2(0, -1.0));
  sim.run(static_cast<std::size_t>(steps));
  return {sim.state_hash(),      sim.breakage().stats().events, sim.grain_count(),
          sim.contacts().size(), sim.stats().candidate_pairs,   sim.energy().total()};
}

}  // namespace

TEST_CASE("a threading policy visits every block of a loop once and rethrows the lowest block's exception") {
  static_assert(std::is_same_v<sbfdem::threads_t<sbfdem::default_traits<>>, par::serial_threads>);
  struct bare_traits {};  // traits without a `threads` alias run serially
  static_assert(std::is_same_v<sbfdem::threads_t<bare_traits>, par::serial_threads>);
  check_partition(par::serial_threads{});
  CHECK(first_error(par::serial_threads{}) == "block 37");
  for (const std::size_t t : {1, 2, 3}) {
    CAPTURE(t);
    const par::openmp_threads policy{t};
    CHECK(policy.thread_count() == t);
    check_partition(policy);
    CHECK(first_error(policy) == "block 37");
  }
  CHECK(par::openmp_threads{}.thread_count() >= 1);  // 0: OpenMP's default
}

TEST_CASE("a crushing run with walls and breakage ends in the same bits on 1, 2 and 3 threads as serially") {
  // 24 x 24 grains: the grain loops (blocks of 512) and the pair loops (blocks of 256) both split.
  const int cols = 24, steps = 250;
  const run_result serial = crush<par::serial_threads>(1, cols, steps);
  MESSAGE("serial: " << serial.events << " splits, " << serial.grains << " grains, " << serial.contacts << " contacts, "
                     << serial.candidates << " candidate pairs, hash " << serial.hash);
  REQUIRE(serial.events >= 5);  // the splits are part of what is compared
  REQUIRE(serial.candidates > 2 * 256);
  for (const std::size_t t : {1, 2, 3}) {
    CAPTURE(t);
    const run_result r = crush<par::openmp_threads>(t, cols, steps);
    CHECK(r.hash == serial.hash);
    CHECK(r.events == serial.events);
    CHECK(r.grains == serial.grains);
    CHECK(r.contacts == serial.contacts);
    CHECK(r.energy == serial.energy);  // every energy sum in the same order
  }
}
