// A library error in the middle of a run, given the step and the time it happened at, so that the
// operator sees where the run stopped: "in step 121 (t = 0.0012 s): grain 3: ...". The state check
// (check_finite_state: "step 120 (t = ...): ...") names them itself and is passed on as it is.
#pragma once
#include <sstream>
#include <string>

#include "sbfdem/core/error.hpp"

namespace sbfdem::cli {

// `e`, thrown during the step after `sim`'s last completed one, with that step and time prefixed.
template <class Sim>
numerical_error at_step(const Sim& sim, const numerical_error& e) {
  const std::string what = e.what();
  if (what.rfind("step ", 0) == 0) return e;
  std::ostringstream s;
  s.precision(6);
  s << "in step " << sim.stats().steps + 1 << " (t = " << sim.time() << " s): " << what;
  return numerical_error(s.str());
}

}  // namespace sbfdem::cli
