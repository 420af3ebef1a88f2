#pragma once
// The breakage model: the `breakage_model` policy of basic_simulation. Every k steps, for each
// breakable grain: contact forces -> running sums on its S-element (+ d'Alembert load) -> centre
// and average stress -> criterion -> split rule (then fallback cuts, fallback_cuts.hpp) -> guarded
// fragments -> replace_grain; stats() counts hits, splits by cut and refusals by reason. S-elements
// are built lazily, once per grain (the body-frame shape never changes), and only for grains
// that are checked; a split grain's element is dropped and its children get theirs when checked.
// A check runs in four passes: the grains to check (in storage order), their missing S-elements
// and then their stresses and verdicts on the simulation's threads (Sim::threads(),
// parallel/serial_threads.hpp; each grain writes only its own slot), then the splits one at a time
// in that order, so the outcome is the same for any number of threads. The configuration and the
// event are model_params.hpp's, the contact loads and one grain's stress from them model_loads.hpp's,
// the S-elements model_elements.hpp's.
//
//   struct traits : sbfdem::default_traits<> {
//     using breakage_model = sbfdem::breakage::stress_breakage<sbfdem::breakage::tensile_at_centre<>>;
//   };
//   sbfdem::basic_simulation<traits> sim(params, {{4e6}, {}, sbfdem::breakage::default_model_params()});
#include <algorithm>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/breakage/criterion.hpp"
#include "sbfdem/breakage/decision.hpp"
#include "sbfdem/breakage/fallback_cuts.hpp"
#include "sbfdem/breakage/fragments.hpp"
#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/breakage/model_elements.hpp"
#include "sbfdem/breakage/model_loads.hpp"
#include "sbfdem/breakage/model_params.hpp"
#include "sbfdem/breakage/split_rules.hpp"
#include "sbfdem/breakage/stats.hpp"
#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/core/profiler.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/parallel/serial_threads.hpp"

namespace sbfdem::breakage {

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
    s.with_elements = elements_.ids();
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
    elements_.restore(s.with_elements);
    contacts_.clear();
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
    select_checked(sim);
    profiler_.begin(stage::elements);
    build_elements(sim);
    profiler_.end(stage::elements);
    profiler_.begin(stage::stress);
    evaluate_checked(sim);
    profiler_.end(stage::stress);
    profiler_.begin(stage::split);
    for (const pending_split& p : splits_) try_split(sim, checked_[p.order], p.grain, p.verdict);
    profiler_.end(stage::split);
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
    const stress_element* e = nullptr;  // a deformable grain's stress is its body's field: no element
    if constexpr (!deformable_host<Sim>()) {
      e = elements_.get(sim.grain(id), params_, stats_);
      if (!e) return std::nullopt;
    }
    if (scratch_.empty()) scratch_.resize(1);
    ++stats_.stress_evaluations;
    return load_into(sim, id, e, scratch_[0]);
  }

 private:
  Criterion criterion_;
  SplitRule split_rule_;
  model_params params_;
  breakage_stats stats_{};
  Profiler profiler_{};
  std::vector<std::function<void(const breakage_event&)>> observers_;
  element_cache elements_{wants_stress_samples_v<Criterion>};  // model_elements.hpp
  std::vector<bool> unbreakable_;
  contact_buckets contacts_;  // of the last gather, by grain id
  // A grain whose criterion holds, with what it saw; `order` is its place in checked_.
  struct pending_split {
    std::size_t order = 0;
    loaded_grain<double> grain;
    decision<double> verdict;
  };
  std::vector<check_scratch> scratch_;                   // one per thread
  std::vector<dem::grain_id> checked_, unbuilt_;         // this check's grains; those without element
  std::vector<const stress_element*> checked_elements_;  // the element of each of checked_
  std::vector<std::vector<pending_split>> found_;        // per thread
  std::vector<pending_split> splits_;                    // in checked_ order
  unsigned long long steps_ = 0;
  unsigned long long gathered_at_step_ = ~0ULL;  // steps_ when contacts_ was last gathered

  void mark_unbreakable(dem::grain_id id) {
    if (unbreakable_.size() <= id) unbreakable_.resize(id + 1, false);
    unbreakable_[id] = true;
    ++stats_.marked_unbreakable;
    elements_.drop(id);
  }

  // The contact forces on each grain of the host's last evaluation (model_loads.hpp).
  template <class Sim>
  void gather_contacts(const Sim& sim) {
    gathered_at_step_ = steps_;
    contacts_.gather(sim.contacts());
  }

  // This check's grains, in storage order: breakable, loaded by a contact and above the
  // comminution limit (a grain below it is marked unbreakable: never checked again, no S-element).
  template <class Sim>
  void select_checked(const Sim& sim) {
    checked_.clear();
    checked_elements_.clear();
    unbuilt_.clear();
    for (const dem::grain<double>& g : sim.grains()) {
      if (is_unbreakable(g.id) || contacts_.of(g.id).empty()) continue;
      if (geometry::equivalent_diameter(g.body_shape) < params_.guards.min_size) {
        mark_unbreakable(g.id);
        continue;
      }
      // A deformable grain's stress is its body's field: it has no element of the model.
      const stress_element* e = deformable_host<Sim>() ? nullptr : elements_.find(g.id);
      checked_.push_back(g.id);
      checked_elements_.push_back(e);
      if (!deformable_host<Sim>() && !e) unbuilt_.push_back(g.id);
    }
  }

  // The missing S-elements, built on the simulation's threads, stored in order; a grain whose
  // element cannot be built is marked unbreakable and not checked.
  template <class Sim>
  void build_elements(const Sim& sim) {
    if (unbuilt_.empty()) return;
    const std::vector<dem::grain_id> failed = elements_.build(unbuilt_, sim, threads_of(sim), params_, stats_);
    for (const dem::grain_id id : failed) mark_unbreakable(id);
    std::size_t kept = 0;
    for (std::size_t k = 0; k < checked_.size(); ++k) {
      if (!checked_elements_[k]) {
        if (is_unbreakable(checked_[k])) continue;
        checked_elements_[k] = elements_.find(checked_[k]);
      }
      checked_[kept] = checked_[k];
      checked_elements_[kept++] = checked_elements_[k];
    }
    checked_.resize(kept);
    checked_elements_.resize(kept);
  }

  // Stress and criterion of every checked grain on the simulation's threads; the grains whose
  // criterion holds go to splits_, in checked_ order.
  template <class Sim>
  void evaluate_checked(const Sim& sim) {
    const auto& threads = threads_of(sim);
    const std::size_t t = threads.thread_count();
    if (scratch_.size() < t) scratch_.resize(t);
    found_.resize(std::max(found_.size(), t));
    for (std::vector<pending_split>& f : found_) f.clear();
    threads.for_blocks(checked_.size(), check_block, [&](std::size_t begin, std::size_t end, std::size_t thread) {
      for (std::size_t k = begin; k < end; ++k) {
        if (k + 1 < end && checked_elements_[k + 1]) prefetch(*checked_elements_[k + 1]);
        const dem::grain_id id = checked_[k];
        const loaded_grain<double>& lg = load_into(sim, id, checked_elements_[k], scratch_[thread]);
        const decision<double> d = criterion_.evaluate(lg);
        if (d.breaks) found_[thread].push_back({k, lg, d});
      }
    });
    stats_.stress_evaluations += checked_.size();
    splits_.clear();
    for (std::vector<pending_split>& f : found_)
      for (pending_split& p : f) splits_.push_back(std::move(p));
    std::sort(splits_.begin(), splits_.end(),
              [](const pending_split& a, const pending_split& b) { return a.order < b.order; });
  }

  // Asks for the start of what a check reads of element `e` (its element ends and rows: a check
  // of the grain before reads other memory meanwhile).
  static void prefetch(const stress_element& e) {
#if defined(__GNUC__)
    __builtin_prefetch(e.element_ends.data());
    __builtin_prefetch(e.rows.data());
#else
    (void)e;
#endif
  }

  // The simulation's threading policy (serial for a host without one).
  template <class Sim>
  static const auto& threads_of(const Sim& sim) {
    if constexpr (is_detected_v<threads_member_t, Sim>) {
      return sim.threads();
    } else {
      static constexpr parallel::serial_threads serial{};
      return serial;
    }
  }
  template <class Sim>
  using threads_member_t = decltype(std::declval<const Sim&>().threads());
  // Grains per block of the stress pass (a check costs about a microsecond).
  static constexpr std::size_t check_block = 64;

  // Whether Sim's grains are deformable (basic_simulation<Traits>::deformable, body/deformable.hpp).
  template <class Sim>
  using deformable_flag_t = decltype(Sim::deformable);
  template <class Sim>
  static constexpr bool deformable_host() {
    if constexpr (is_detected_v<deformable_flag_t, Sim>) return Sim::deformable;
    return false;
  }
  // Contacts -> stress on the S-element `e` (body frame), filled into s.grain (world frame); a
  // deformable grain's stress is its field's (body::deformable::load_from_field, docs/method.md
  // §5.5), and it has no element of the model (`e` null).
  template <class Sim>
  const loaded_grain<double>& load_into(const Sim& sim, dem::grain_id id, const stress_element* e,
                                        check_scratch& s) const {
    if constexpr (deformable_host<Sim>())
      return sim.body().load_from_field(sim.grain(id), contacts_.of(id), criterion_, s);
    return load_grain(sim.grain(id), sim.world_vertices(id), contacts_.of(id), *e, params_.material, criterion_, s);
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
    const std::vector<dem::grain_id> children = sim.replace_grain(id, {f.children[0], f.children[1]});
    elements_.drop(id);
    ev.children = {children[0], children[1]};
    ++stats_.events;
    ++stats_.splits_by_cut[static_cast<std::size_t>(cut.origin)];
    for (const auto& o : observers_) o(ev);
  }
};

}  // namespace sbfdem::breakage
