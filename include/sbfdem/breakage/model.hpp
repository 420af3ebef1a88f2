#pragma once
// The breakage model: the `breakage_model` policy of basic_simulation. Every k steps, for each
// breakable grain: contact forces -> nodal loads on its S-element (+ d'Alembert load) -> centre
// and average stress -> criterion -> split rule (then fallback cuts, fallback_cuts.hpp) -> guarded
// fragments -> replace_grain; stats() counts hits, splits by cut and refusals by reason. S-elements
// are built lazily, once per grain (the body-frame shape never changes), and only for grains
// that are checked; a split grain's element is dropped and its children get theirs when checked.
//
//   struct traits : sbfdem::default_traits<> {
//     using breakage_model = sbfdem::breakage::stress_breakage<sbfdem::breakage::tensile_at_centre<>>;
//   };
//   sbfdem::basic_simulation<traits> sim(params, {{4e6}, {}, sbfdem::breakage::default_model_params()});
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "sbfdem/breakage/criterion.hpp"
#include "sbfdem/breakage/decision.hpp"
#include "sbfdem/breakage/fallback_cuts.hpp"
#include "sbfdem/breakage/fragments.hpp"
#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/breakage/split_rules.hpp"
#include "sbfdem/breakage/stats.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/core/profiler.hpp"
#include "sbfdem/dem/contact.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/sbfem/element.hpp"
#include "sbfdem/sbfem/line_element.hpp"
#include "sbfdem/sbfem/material.hpp"
#include "sbfdem/sbfem/stress.hpp"

namespace sbfdem::breakage {

// What to do when the fragments of a split would be too small for the current time step.
enum class time_step_rule {
  refuse_split,      // keep the grain whole this time (it is checked again later)
  mark_unbreakable,  // keep it whole and never check it again
  reduce_time_step,  // split; the host then lowers the time step to the new stable limit
};

// Stages of a stress check, for a benchmark's profiler (the library never reads a clock): `check`
// spans a whole checking step (it contains the others, splits included).
enum class stage : std::size_t { contacts, elements, stress, criterion, split, check, count };

struct model_params {
  std::size_t check_interval = 1;  // k: stresses are checked every k steps
  // Elastic constants of every grain's S-element (the density comes from the grain).
  sbfem::material material{70e9, 0.25, 0.0, sbfem::plane::stress};
  // Each grain's S-element and load mapping (grain_stress.hpp): corner-graded cubic elements by
  // default; rule::uniform with element_order 1, elements_per_edge 1 is the pre-issue-11 choice.
  grain_discretisation discretisation{};
  fragment_guards<double> guards{};
  time_step_rule on_unstable_fragments = time_step_rule::refuse_split;
};

inline model_params default_model_params() { return model_params{}; }

// One breakage, as reported to observers.
struct breakage_event {
  dem::grain_id parent = 0;
  std::array<dem::grain_id, 2> children{};
  dem::grain<double> parent_state;                         // the parent just before the split
  double time = 0;                                         // simulation time [s]
  voigt3<double> stress = voigt3<double>::Zero();          // centre stress, world frame [Pa]
  decision<double> verdict;                                // the criterion's decision
  geometry::line<double> cut{vec2::Zero(), vec2::UnitX()};  // the split line, world frame
  cut_origin rule = cut_origin::split_rule;                 // which candidate cut made it (fallback_cuts.hpp)
};

template <class Criterion, class SplitRule = split_by_failure_mode, class Profiler = sbfdem::no_profiler>
class stress_breakage {
  static_assert(check_breakage_criterion<Criterion>());
  static_assert(check_split_rule<SplitRule>());

 public:
  using criterion_type = Criterion;
  using split_rule_type = SplitRule;

  explicit stress_breakage(Criterion c = {}, SplitRule r = {}, model_params p = default_model_params())
      : criterion_(std::move(c)), split_rule_(std::move(r)), params_(std::move(p)) {
    if (params_.check_interval == 0) throw invalid_parameter("breakage check_interval must be >= 1");
    params_.guards.validate();
    sbfem::validate(params_.material, "breakage.material");
    validate(params_.discretisation);
  }

  const Criterion& criterion() const noexcept { return criterion_; }
  const SplitRule& split_rule() const noexcept { return split_rule_; }
  const model_params& params() const noexcept { return params_; }
  const breakage_stats& stats() const noexcept { return stats_; }
  // One line for a run's summary, with a warning when a split was refused (stats.hpp).
  std::string summary() const { return breakage::summary(stats_); }
  // Called with every breakage event, in the order of the splits.
  std::vector<std::function<void(const breakage_event&)>>& observers() noexcept { return observers_; }
  bool is_unbreakable(dem::grain_id id) const { return id < unbreakable_.size() && unbreakable_[id]; }
  Profiler& profiler() noexcept { return profiler_; }

  // What a checkpoint keeps (simulation/state.hpp): the step counter of the check interval, the
  // counters, the grains marked unbreakable and the grains that have an S-element. The strengths
  // need nothing: each is a pure function of (seed, grain id) (strength.hpp). S-elements are
  // rebuilt when next used (the same bits: the same shape and material), not counted again.
  struct state_type {
    unsigned long long steps = 0;
    breakage_stats stats{};
    std::vector<dem::grain_id> unbreakable;    // ascending
    std::vector<dem::grain_id> with_elements;  // ascending
  };
  state_type save_state() const {
    state_type s{steps_, stats_, {}, {}};
    for (std::size_t id = 0; id < unbreakable_.size(); ++id)
      if (unbreakable_[id]) s.unbreakable.push_back(dem::grain_id(id));
    for (const auto& [id, e] : elements_) s.with_elements.push_back(id);
    s.with_elements.insert(s.with_elements.end(), restored_elements_.begin(), restored_elements_.end());
    std::sort(s.with_elements.begin(), s.with_elements.end());
    return s;
  }
  // Takes the counters and marks of `s`; the configuration (criterion, split rule, parameters)
  // stays this model's. Throws invalid_parameter, changing nothing, for ids out of order.
  void restore_state(state_type s) {
    if (!std::is_sorted(s.unbreakable.begin(), s.unbreakable.end()) ||
        !std::is_sorted(s.with_elements.begin(), s.with_elements.end()))
      throw invalid_parameter("breakage model state: grain ids not in ascending order");
    std::vector<bool> unbreakable(s.unbreakable.empty() ? 0 : std::size_t(s.unbreakable.back()) + 1, false);
    for (const dem::grain_id id : s.unbreakable) unbreakable[id] = true;
    steps_ = s.steps;
    stats_ = s.stats;
    unbreakable_ = std::move(unbreakable);
    elements_.clear();
    restored_elements_ = std::unordered_set<dem::grain_id>(s.with_elements.begin(), s.with_elements.end());
    for (const dem::grain_id id : touched_)
      if (id < contacts_.size()) contacts_[id].clear();
    touched_.clear();
    gathered_at_step_ = ~0ULL;
  }

  // The hook basic_simulation calls after each step.
  template <class Sim>
  void after_step(Sim& sim) {
    if (++steps_ % params_.check_interval != 0) return;
    ++stats_.checks;
    profiler_.begin(stage::check);
    profiler_.begin(stage::contacts);
    gather_contacts(sim);
    profiler_.end(stage::contacts);
    ids_.clear();
    for (const auto& g : sim.grains()) ids_.push_back(g.id);
    for (const dem::grain_id id : ids_) check_grain(sim, id);
    profiler_.end(stage::check);
  }

  // The stress of one grain from the contacts of the last step (world frame), exposed so tests
  // and post-processing see what the criterion sees. Builds the grain's S-element if needed.
  template <class Sim>
  loaded_grain<double> load(Sim& sim, dem::grain_id id) {
    std::optional<loaded_grain<double>> g = try_load(sim, id);
    if (!g) throw numerical_error("grain " + std::to_string(id) + ": its S-element cannot be built");
    return *std::move(g);
  }
  // The same, or nothing when the grain's S-element cannot be built (for output of every grain).
  // The contacts are gathered once per step: a frame of every grain costs O(grains + contacts).
  template <class Sim>
  std::optional<loaded_grain<double>> try_load(Sim& sim, dem::grain_id id) {
    if (gathered_at_step_ != steps_) gather_contacts(sim);
    const stress_element* e = element_for(sim.grain(id));
    if (!e) return std::nullopt;
    return loaded(sim, id, *e);
  }

 private:
  Criterion criterion_;
  SplitRule split_rule_;
  model_params params_;
  breakage_stats stats_{};
  Profiler profiler_{};
  std::vector<std::function<void(const breakage_event&)>> observers_;
  std::unordered_map<dem::grain_id, stress_element> elements_;
  std::vector<bool> unbreakable_;
  std::vector<std::vector<contact_load<double>>> contacts_;  // by grain id, world frame
  std::vector<dem::grain_id> ids_, touched_;
  Eigen::VectorXd loads_;
  loaded_grain<double> grain_;
  unsigned long long steps_ = 0;
  unsigned long long gathered_at_step_ = ~0ULL;  // steps_ when contacts_ was last gathered
  // Grains whose S-element was built before a restore_state: rebuilt on use without counting.
  std::unordered_set<dem::grain_id> restored_elements_;

  void mark_unbreakable(dem::grain_id id) {
    if (unbreakable_.size() <= id) unbreakable_.resize(id + 1, false);
    unbreakable_[id] = true;
    ++stats_.marked_unbreakable;
    elements_.erase(id);
    restored_elements_.erase(id);
  }

  // The contact forces on each grain, bucketed by grain id (buckets reused between checks).
  template <class Sim>
  void gather_contacts(const Sim& sim) {
    gathered_at_step_ = steps_;
    for (const dem::grain_id id : touched_) contacts_[id].clear();
    touched_.clear();
    const auto add = [&](const dem::body_ref& b, const vec2& p, const vec2& f) {
      if (b.kind != dem::body_kind::grain) return;
      if (contacts_.size() <= b.id) contacts_.resize(b.id + 1);
      if (contacts_[b.id].empty()) touched_.push_back(b.id);
      contacts_[b.id].push_back({p, f});
    };
    for (const dem::contact<double>& c : sim.contacts()) {
      const vec2 f = c.force();
      add(c.first, c.point, f);
      add(c.second, c.point, -f);
    }
  }

  const std::vector<contact_load<double>>& contacts_of(dem::grain_id id) const {
    static const std::vector<contact_load<double>> none;
    return id < contacts_.size() ? contacts_[id] : none;
  }

  // The grain's S-element, built on first use; nullptr when it cannot be built.
  const stress_element* element_for(const dem::grain<double>& g) {
    const auto it = elements_.find(g.id);
    if (it != elements_.end()) return &it->second;
    sbfem::material m = params_.material;
    m.density = g.density;
    const std::string label = "S-element of grain " + std::to_string(g.id);
    sbfem::element_options opt;
    opt.label = label;
    try {
      stress_element e = make_stress_element(make_grain_element(g.body_shape, m, params_.discretisation, opt));
      if (restored_elements_.erase(g.id) == 0) ++stats_.elements_built;
      return &elements_.emplace(g.id, std::move(e)).first->second;
    } catch (const numerical_error&) {
      ++stats_.element_failures;
      return nullptr;
    }
  }

  // Contacts -> nodal loads (body frame) -> stress, filled into grain_ (world frame).
  template <class Sim>
  const loaded_grain<double>& loaded(const Sim& sim, dem::grain_id id, const stress_element& e) {
    const dem::grain<double>& g = sim.grain(id);
    const mat2 r = rotation(g.angle), rt = r.transpose();
    const vec2 centre = g.position + r * e.element.scaling_centre();
    loads_.setZero(e.element.dof_count());
    for (const contact_load<double>& c : contacts_of(id)) {
      add_point_load(e.element.mesh(), vec2(rt * (c.point - centre)), vec2(rt * c.force), loads_, id);
    }
    add_dalembert_load(e, g.angular_velocity, loads_);
    const stress_pair s = stress_from_loads(e, loads_);
    ++stats_.stress_evaluations;
    grain_.id = id;
    grain_.shape.assign_valid_ccw(sim.world_vertices(id));
    grain_.centre = centre;
    grain_.size = geometry::equivalent_diameter(g.body_shape);
    grain_.centre_stress = rotate_stress(s.centre, r);
    grain_.average_stress = rotate_stress(s.average, r);
    grain_.out_of_plane_stress.reset();
    if (params_.material.condition == sbfem::plane::strain) {
      grain_.out_of_plane_stress = params_.material.poisson_ratio * (s.centre[0] + s.centre[1]);
    }
    grain_.contacts = contacts_of(id);
    if constexpr (wants_stress_samples_v<Criterion>) add_samples(g.position, r, e);
    return grain_;
  }

  // Stresses on the sector mid-lines from the displacements u = K^+ f (sbfem::sampled_stresses).
  // No levels (a criterion_variant holding a centre criterion): no samples, no work.
  void add_samples(const vec2& position, const mat2& r, const stress_element& e) {
    grain_.samples.clear();
    const std::vector<double> levels = criterion_.sample_levels();
    if (levels.empty()) return;
    const Eigen::VectorXd u = e.element.flexibility() * loads_;
    for (const sbfem::stress_sample& s : sbfem::sampled_stresses(e.element, u, levels)) {
      grain_.samples.push_back({vec2(position + r * s.point), rotate_stress(s.stress, r)});
    }
  }

  template <class Sim>
  void check_grain(Sim& sim, dem::grain_id id) {
    if (is_unbreakable(id) || contacts_of(id).empty()) return;
    const dem::grain<double>& g = sim.grain(id);
    if (geometry::equivalent_diameter(g.body_shape) < params_.guards.min_size) {
      mark_unbreakable(id);  // the comminution limit: never checked again, no S-element
      return;
    }
    profiler_.begin(stage::elements);
    const stress_element* e = element_for(g);
    profiler_.end(stage::elements);
    if (!e) {
      mark_unbreakable(id);
      return;
    }
    profiler_.begin(stage::stress);
    const loaded_grain<double>& lg = loaded(sim, id, *e);
    profiler_.end(stage::stress);
    profiler_.begin(stage::criterion);
    const decision<double> d = criterion_.evaluate(lg);
    profiler_.end(stage::criterion);
    if (!d.breaks) return;
    profiler_.begin(stage::split);
    try_split(sim, id, lg, d);
    profiler_.end(stage::split);
  }

  // The split rule's cut, then the fallbacks of candidate_cuts, until one passes the guards; a
  // refusal is counted by the reason the rule's own cut was refused.
  template <class Sim>
  void try_split(Sim& sim, dem::grain_id id, const loaded_grain<double>& lg, const decision<double>& d) {
    ++stats_.criterion_hits;
    const std::optional<geometry::line<double>> rule_cut = split_rule_.cut(lg, d);
    if (!rule_cut) {
      ++stats_.no_cut;
      return;
    }
    std::size_t rule_status = 0;
    for (const cut_candidate<double>& c : candidate_cuts(lg, d, *rule_cut)) {
      const fragments<double> f = make_fragments(lg.shape, c.line, params_.guards);
      if (f) {
        if (time_step_allows(sim, f, sim.grain(id).density, id)) split(sim, id, lg, d, c, f);
        return;
      }
      if (c.origin == cut_origin::split_rule) {
        rule_status = static_cast<std::size_t>(f.status);
        ++stats_.rule_refused[rule_status];
      }
    }
    ++stats_.refused[rule_status];
  }

  // The time-step rule, applied before the split: the host's limit with the children added
  // (simulation/time_step.hpp owns Δt; after a split it lowers Δt itself when needed).
  template <class Sim>
  bool time_step_allows(Sim& sim, const fragments<double>& f, double density, dem::grain_id id) {
    const double limit = sim.time_step_limit_with({f.children[0], f.children[1]}, density);
    if (!(sim.params().time_step > limit)) return true;
    switch (params_.on_unstable_fragments) {
      case time_step_rule::reduce_time_step:
        ++stats_.time_step_reductions;
        return true;
      case time_step_rule::mark_unbreakable:
        mark_unbreakable(id);
        break;
      case time_step_rule::refuse_split:
        break;
    }
    ++stats_.refused_time_step;
    return false;
  }

  template <class Sim>
  void split(Sim& sim, dem::grain_id id, const loaded_grain<double>& lg, const decision<double>& d,
             const cut_candidate<double>& cut, const fragments<double>& f) {
    breakage_event ev;
    ev.parent = id;
    ev.parent_state = sim.grain(id);
    ev.time = sim.time();
    ev.stress = lg.centre_stress;
    ev.verdict = d;
    ev.cut = cut.line;
    ev.rule = cut.origin;
    const std::vector<dem::grain_id> children =
        sim.replace_grain(id, {f.children[0], f.children[1]});
    elements_.erase(id);
    restored_elements_.erase(id);
    ev.children = {children[0], children[1]};
    ++stats_.events;
    ++stats_.splits_by_cut[static_cast<std::size_t>(cut.origin)];
    for (const auto& o : observers_) o(ev);
  }
};

}  // namespace sbfdem::breakage
