#pragma once
// openmp_threads: a threading policy (serial_threads.hpp states what a policy does) that shares
// the blocks of a loop among OpenMP threads (a loop of one block runs on the calling thread:
// the caller's block size is the least work worth a parallel region), dynamically (the blocks, not the threads, fix which
// item goes to which result slot, so the bits do not depend on the schedule). Needs OpenMP when
// used: compile and link with -fopenmp (GCC's libgomp), e.g. through the CMake target
// sbfdem::openmp. Without OpenMP the header still compiles (the umbrella header includes it), but a
// loop run with this policy is a compile-time error.
//
//   struct traits : sbfdem::default_traits<> { using threads = sbfdem::parallel::openmp_threads; };
//   sbfdem::basic_simulation<traits> sim(params);
//   sim.threads().threads = 4;  // 0 (the default): OpenMP's default, OMP_NUM_THREADS or every core
#include <algorithm>
#include <cstddef>
#include <exception>
#include <type_traits>
#if defined(_OPENMP)
#include <omp.h>
#endif

namespace sbfdem::parallel {
// Two definitions, with OpenMP and without, under different (inline) namespaces: a program that
// mixes translation units compiled with and without -fopenmp links the two apart.
#if defined(_OPENMP)
inline namespace with_openmp {
#else
inline namespace without_openmp {
#endif

struct openmp_threads {
  // The number of threads; 0: omp_get_max_threads() (OMP_NUM_THREADS, omp_set_num_threads, or
  // one per core).
  std::size_t threads = 0;

  std::size_t thread_count() const noexcept {
#if defined(_OPENMP)
    return threads > 0 ? threads : static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
#else
    return 1;
#endif
  }

  // `block` >= 1.
  template <class Body>
  void for_blocks(std::size_t n, std::size_t block, Body&& body) const {
#if defined(_OPENMP)
    const std::size_t blocks = (n + block - 1) / block, t = thread_count();
    if (t <= 1 || blocks <= 1) {
      for (std::size_t b = 0; b < n; b += block) body(b, std::min(n, b + block), std::size_t(0));
      return;
    }
    std::exception_ptr error;
    std::size_t failed = blocks;  // the lowest block that threw
#pragma omp parallel for num_threads(static_cast <int>(t)) schedule(dynamic, 1)
    for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(blocks); ++k) {
      const std::size_t b = static_cast<std::size_t>(k) * block;
      try {
        body(b, std::min(n, b + block), static_cast<std::size_t>(omp_get_thread_num()));
      } catch (...) {
#pragma omp critical(sbfdem_parallel_for_blocks)
        if (static_cast<std::size_t>(k) < failed) {
          failed = static_cast<std::size_t>(k);
          error = std::current_exception();
        }
      }
    }
    if (error) std::rethrow_exception(error);
#else
    static_assert(!std::is_same_v<Body, Body>,
                  "sbfdem::parallel::openmp_threads needs OpenMP: compile and link with -fopenmp "
                  "(CMake: link sbfdem::openmp), or use serial_threads");
    (void)n, (void)block, (void)body;
#endif
  }
};

}  // namespace with_openmp / without_openmp
}  // namespace sbfdem::parallel
