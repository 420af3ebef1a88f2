#pragma once
// Who came from whom: a host observer that records the parent of every fragment and counts the
// breakage events (a split removes the parent, then adds its children).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "sbfdem/dem/grain.hpp"

namespace sbfdem::experiments {

struct lineage {
  std::vector<std::int64_t> parent;  // by grain id; -1 for a grain of the initial specimen
  std::size_t events = 0;            // splits seen since attach()
  std::int64_t pending = -1;         // the grain removed last (the parent of what is added next)

  std::int64_t parent_of(dem::grain_id id) const { return id < parent.size() ? parent[id] : -1; }
  bool is_fragment(dem::grain_id id) const { return parent_of(id) >= 0; }
};

// Registers observers on `sim` that keep `l` up to date; `l` must outlive them.
template <class Simulation>
void attach(Simulation& sim, const std::shared_ptr<lineage>& l) {
  sim.observers().grain_removed.push_back([l](const Simulation&, dem::grain_id id) {
    l->pending = std::int64_t(id);
    ++l->events;
  });
  sim.observers().grain_added.push_back([l](const Simulation&, dem::grain_id id) {
    if (l->parent.size() <= id) l->parent.resize(std::size_t(id) + 1, -1);
    l->parent[id] = l->pending;
  });
}

}  // namespace sbfdem::experiments
