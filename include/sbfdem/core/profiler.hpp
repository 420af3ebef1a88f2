#pragma once
// The profiler that compiles to nothing. A pipeline (the DEM step, the breakage check) calls
// begin(stage) and end(stage) with its own stage enum; a benchmark supplies a profiler that reads
// its own clock (the library never reads one).

namespace sbfdem {

struct no_profiler {
  template <class Stage>
  void begin(Stage) noexcept {}
  template <class Stage>
  void end(Stage) noexcept {}
};

}  // namespace sbfdem
