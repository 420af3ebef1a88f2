// `--threads N`, an option of every subcommand (main.cpp takes it off the command line before the
// subcommand parses the rest): the threads the simulation loops share. The program's simulation
// types pick sbfdem::parallel::openmp_threads with its default count, OpenMP's (one per core, or
// OMP_NUM_THREADS), which --threads sets for the whole process. The results are the same bits for
// any N; the summaries report the count used. Compiled without OpenMP (the readers' fuzz
// targets, which run no simulation), the loops run serially and --threads is only checked.
#pragma once
#if defined(_OPENMP)
#include <omp.h>
#endif

#include <string>

#include "sbfdem/core/error.hpp"
#include "sbfdem/parallel/openmp_threads.hpp"
#include "sbfdem/parallel/serial_threads.hpp"

namespace sbfdem::cli {

inline constexpr int max_threads = 1024;

#if defined(_OPENMP)
using program_threads = parallel::openmp_threads;
inline void set_threads(int n) { omp_set_num_threads(n); }
// The threads a simulation of the program uses.
inline int threads_in_use() { return omp_get_max_threads(); }
#else
using program_threads = parallel::serial_threads;
inline void set_threads(int) {}
inline int threads_in_use() { return 1; }
#endif

// The value of --threads: a positive integer up to max_threads, digits only.
inline int parse_threads(const std::string& text) {
  const std::string bad =
      "--threads: expected a positive integer (1.." + std::to_string(max_threads) + "), got '" + text + "'";
  if (text.empty() || text.size() > 4 || text.find_first_not_of("0123456789") != std::string::npos)
    throw config_error(bad);
  const int n = std::stoi(text);
  if (n < 1 || n > max_threads) throw config_error(bad);
  return n;
}

// Removes `--threads N` and `--threads=N` from argv[1..argc) (argc shrinks) and sets the thread
// count; throws config_error for a missing or bad value.
inline void take_threads_option(int& argc, char** argv) {
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--threads") {
      if (i + 1 == argc) throw config_error("--threads needs a value (a positive integer)");
      set_threads(parse_threads(argv[++i]));
    } else if (a.rfind("--threads=", 0) == 0) {
      set_threads(parse_threads(a.substr(10)));
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
}

// The traits `Traits` with the loops shared among the program's threads.
template <class Traits>
struct with_threads : Traits {
  using threads = program_threads;
};

}  // namespace sbfdem::cli
