#pragma once
// What the breakage model counts (cumulative), and a one-line summary of it that warns when a
// split the criterion asked for was refused: such a grain stays whole and is stronger than its
// criterion, which a result must declare.
#include <array>
#include <cstddef>
#include <string>

#include "sbfdem/breakage/fallback_cuts.hpp"
#include "sbfdem/breakage/fragments.hpp"

namespace sbfdem::breakage {

struct breakage_stats {
  using count = unsigned long long;
  count checks = 0;              // steps on which stresses were checked
  count elements_built = 0;      // S-elements made
  count element_failures = 0;    // grains whose S-element could not be built (then unbreakable)
  count stress_evaluations = 0;  // grain stresses computed
  count criterion_hits = 0;      // decisions with breaks == true
  count events = 0;              // splits made
  count no_cut = 0;              // refused: the split rule gave no line
  // Refused: no candidate cut (fallback_cuts.hpp) passed the guards; by the status of the split
  // rule's own cut.
  std::array<count, fragment_status_count> refused{};
  count refused_time_step = 0;     // refused by the time-step rule
  count time_step_reductions = 0;  // splits made although they lowered the host's stable limit below Δt
  // The split rule's own cut refused by a guard, whether or not a fallback cut then split.
  std::array<count, fragment_status_count> rule_refused{};
  // Splits made, by the cut that made them (events is their sum).
  std::array<count, static_cast<std::size_t>(cut_origin::count)> splits_by_cut{};
  count marked_unbreakable = 0;  // grains never checked again (comminution limit, no S-element, time step)

  // Criterion hits that did not split: criterion_hits - events.
  count refusals() const {
    count n = no_cut + refused_time_step;
    for (const count r : refused) n += r;
    return n;
  }
};

// "breakage: H criterion hits, S splits (by cut: ...), R refused (reason n, ...), E S-elements not
// built, U grains unbreakable" and, when anything was refused or an S-element failed,
// "; WARNING: ...".
inline std::string summary(const breakage_stats& s) {
  const auto list = [](std::string& out, const char* label, breakage_stats::count n) {
    if (n == 0) return;
    out += (out.empty() ? "" : ", ") + std::string(label) + " " + std::to_string(n);
  };
  std::string cuts, reasons;
  for (std::size_t k = 0; k < s.splits_by_cut.size(); ++k) list(cuts, name(cut_origin(k)), s.splits_by_cut[k]);
  for (std::size_t k = 0; k < s.refused.size(); ++k) list(reasons, name(fragment_status(k)), s.refused[k]);
  list(reasons, "no_cut", s.no_cut);
  list(reasons, "time_step", s.refused_time_step);
  std::string line = "breakage: " + std::to_string(s.criterion_hits) + " criterion hits, " + std::to_string(s.events) +
                     " splits" + (cuts.empty() ? "" : " (" + cuts + ")") + ", " + std::to_string(s.refusals()) +
                     " refused" + (reasons.empty() ? "" : " (" + reasons + ")") + ", " +
                     std::to_string(s.element_failures) + " S-elements not built, " +
                     std::to_string(s.marked_unbreakable) + " grains unbreakable";
  if (s.refusals() > 0 || s.element_failures > 0) {
    line += "; WARNING: " + std::to_string(s.refusals()) + " splits the criterion asked for were refused and " +
            std::to_string(s.element_failures) +
            " grains have no S-element: those grains stayed whole, stronger than their criterion";
  }
  return line;
}

}  // namespace sbfdem::breakage
