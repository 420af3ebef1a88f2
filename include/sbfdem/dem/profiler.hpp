#pragma once
// Stages of the step pipeline, for a profiler with begin(stage) and end(stage); the default is
// sbfdem::no_profiler (core/profiler.hpp), which compiles to nothing.
#include <cstddef>

#include "sbfdem/core/profiler.hpp"

namespace sbfdem::dem {

enum class stage : std::size_t { broad_phase, grain_contacts, wall_contacts, integration, count };

}  // namespace sbfdem::dem
