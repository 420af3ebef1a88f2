#pragma once
// The breakage model's S-elements, one per grain id: built when the grain is first checked or
// loaded (the body-frame shape never changes), dropped when it splits or is marked unbreakable. An
// S-element is a pure function of the grain's body shape and density, the material and the
// discretisation, so a checkpoint keeps only which grains have one: after restore() they are
// rebuilt on use (the same bits) and not counted again in breakage_stats::elements_built.
#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/breakage/model_params.hpp"
#include "sbfdem/breakage/stats.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/sbfem/element.hpp"
#include "sbfdem/sbfem/material.hpp"

namespace sbfdem::breakage {

class element_cache {
 public:
  // `flexibility`: the elements keep K^+ (a criterion that samples stresses away from the centre;
  // make_grain_stress_element).
  explicit element_cache(bool flexibility = false) : flexibility_(flexibility) {}

  // The S-element of grain g, or nothing when it cannot be built. A template (as get()), so that a
  // header-only translation unit compiles the S-element kernels only where a model is used.
  template <class Grain>
  std::optional<stress_element> try_build(const Grain& g, const model_params& p) const {
    sbfem::material m = p.material;
    m.density = g.density;
    const std::string label = "S-element of grain " + std::to_string(g.id);
    sbfem::element_options opt;
    opt.label = label;
    try {
      return make_grain_stress_element(g.body_shape, m, p.discretisation, opt, flexibility_);
    } catch (const numerical_error&) {
      return std::nullopt;
    }
  }

  // The element of grain `id`, or nullptr when it has none (stays valid until the grain's drop()).
  const stress_element* find(dem::grain_id id) const {
    const auto it = elements_.find(id);
    return it != elements_.end() ? &it->second : nullptr;
  }

  // Grain g's element, built on first use (counted in `stats`: elements_built or element_failures);
  // nullptr when it cannot be built.
  template <class Grain>
  const stress_element* get(const Grain& g, const model_params& p, breakage_stats& stats) {
    const auto it = elements_.find(g.id);
    if (it != elements_.end()) return &it->second;
    std::optional<stress_element> e = try_build(g, p);
    if (!e) ++stats.element_failures;
    return e ? &add(g.id, std::move(*e), stats) : nullptr;
  }

  // The elements of the grains `ids` of `sim` (none has one yet), built on `threads` and stored in
  // order (counted in `stats`); returns the ids whose element cannot be built.
  template <class Sim, class Threads>
  std::vector<dem::grain_id> build(const std::vector<dem::grain_id>& ids, const Sim& sim, const Threads& threads,
                                   const model_params& p, breakage_stats& stats) {
    std::vector<dem::grain_id> failed;
    if (ids.empty()) return failed;
    built_.assign(ids.size(), std::nullopt);
    threads.for_blocks(ids.size(), 1, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t k = begin; k < end; ++k) built_[k] = try_build(sim.grain(ids[k]), p);
    });
    for (std::size_t k = 0; k < ids.size(); ++k) {
      if (built_[k]) {
        add(ids[k], std::move(*built_[k]), stats);
      } else {
        ++stats.element_failures;
        failed.push_back(ids[k]);
      }
    }
    built_.clear();
    return failed;
  }

  // The grain split or will not be checked again.
  void drop(dem::grain_id id) {
    elements_.erase(id);
    restored_.erase(id);
  }

  // The grains with an element (built, or built before a restore), ascending.
  std::vector<dem::grain_id> ids() const {
    std::vector<dem::grain_id> v;
    for (const auto& [id, e] : elements_) v.push_back(id);
    v.insert(v.end(), restored_.begin(), restored_.end());
    std::sort(v.begin(), v.end());
    return v;
  }
  // Every element dropped; the grains `ids` had one, rebuilt on use without counting.
  void restore(const std::vector<dem::grain_id>& ids) {
    elements_.clear();
    restored_ = std::unordered_set<dem::grain_id>(ids.begin(), ids.end());
  }

 private:
  // Stores a built element; counted unless the grain had one before a restore.
  stress_element& add(dem::grain_id id, stress_element e, breakage_stats& stats) {
    if (restored_.erase(id) == 0) ++stats.elements_built;
    return elements_.emplace(id, std::move(e)).first->second;
  }

  bool flexibility_ = false;
  std::unordered_map<dem::grain_id, stress_element> elements_;
  std::unordered_set<dem::grain_id> restored_;        // grains with an element before a restore
  std::vector<std::optional<stress_element>> built_;  // by slot of build()'s ids
};

}  // namespace sbfdem::breakage
