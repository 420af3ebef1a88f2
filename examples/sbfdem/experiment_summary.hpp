// The breakage counts of an experiment's summary (the biaxial and crushing commands): criterion
// hits, splits made (by the cut that made them), refusals by reason, S-elements not built and
// grains marked unbreakable, as JSON and as the one-line text of breakage::summary.
#pragma once
#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>

#include "sbfdem/breakage/stats.hpp"

namespace sbfdem::cli {

inline nlohmann::json breakage_counts_json(const breakage::breakage_stats& s) {
  nlohmann::json refused = nlohmann::json::object();
  for (std::size_t k = 0; k < s.refused.size(); ++k) {
    if (breakage::fragment_status(k) != breakage::fragment_status::split)
      refused[breakage::name(breakage::fragment_status(k))] = s.refused[k];
  }
  refused["no_cut"] = s.no_cut;
  refused["time_step"] = s.refused_time_step;
  nlohmann::json by_cut = nlohmann::json::object();
  for (std::size_t k = 0; k < s.splits_by_cut.size(); ++k)
    by_cut[breakage::name(breakage::cut_origin(k))] = s.splits_by_cut[k];
  return {{"checks", s.checks},
          {"criterion_hits", s.criterion_hits},
          {"splits", s.events},
          {"splits_by_cut", by_cut},
          {"refused", s.refusals()},
          {"refused_by_reason", refused},
          {"elements_built", s.elements_built},
          {"elements_not_built", s.element_failures},
          {"marked_unbreakable", s.marked_unbreakable},
          {"time_step_reductions", s.time_step_reductions},
          {"summary", breakage::summary(s)}};
}

}  // namespace sbfdem::cli
