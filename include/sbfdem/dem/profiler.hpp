#pragma once
// Stage timing hooks of the step pipeline. The default no_profiler compiles to nothing; a
// benchmark supplies a profiler reading its own clock (the library never reads one).
#include <cstddef>

namespace sbfdem::dem {

enum class stage : std::size_t { broad_phase, grain_contacts, wall_contacts, integration, count };

// Requirement: begin(stage) and end(stage).
struct no_profiler {
  void begin(stage) noexcept {}
  void end(stage) noexcept {}
};

}  // namespace sbfdem::dem
