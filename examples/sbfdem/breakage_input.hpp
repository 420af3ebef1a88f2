#pragma once
// The "breakage" block of a scene of `sbfdem run` (README, "Scene runner"), described once:
// the criterion by "type" with its strengths [Pa] and angles [deg] beside it and a Weibull block,
// the split rule, the grains' S-element (material and discretisation), the guards, the time-step
// rule and the log. make_breakage_spec() turns it into the library's types (angles in radians).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "described_alternatives.hpp"
#include "field_kinds.hpp"
#include "json_reader.hpp"
#include "sbfdem/breakage/criteria.hpp"
#include "sbfdem/breakage/model.hpp"
#include "sbfdem/breakage/split_rules.hpp"
#include "sbfdem/breakage/variant.hpp"
#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/math.hpp"

namespace sbfdem_cli::run {

namespace br = sbfdem::breakage;
using sbfdem::field_info;
using sbfdem::interval;
using sbfdem::cli::required;

inline constexpr double degree = sbfdem::pi / 180;  // [rad]

struct weibull_input {
  double reference_size = 0;
  std::optional<double> modulus;
  bool random = false;
  std::uint64_t seed = 0;
};

template <class V>
void describe(V& v, weibull_input& w) {
  v.field("reference_size", w.reference_size, {"m", interval::non_negative(), "d0 of the size effect (0: none)"});
  v.field("modulus", w.modulus,
          {"-", interval::positive(), "Weibull modulus m (required with a size effect or random)"});
  v.field("random", w.random, {"", interval::any(), "a per-grain Weibull-distributed strength"});
  v.field("seed", w.seed, {"", interval::any(), "seed of the random strengths"});
}

// The criteria, each with its own strengths (tension positive).
struct tensile_input {
  required<double> tensile_strength{1e6};
};
struct tensile_sampled_input {
  required<double> tensile_strength{1e6};
  std::vector<double> levels{0.5};
};
struct mohr_coulomb_input {
  required<double> cohesion{1e6}, friction_angle_deg{30}, tensile_cutoff{1e6};
};
struct hoek_brown_input {
  required<double> sigma_ci{1e6}, m_b{10};
  double s = 1, a = 0.5;
};
struct octahedral_shear_input {
  required<double> shear_strength{1e6};
};

template <class V>
void describe(V& v, tensile_input& c) {
  v.field("tensile_strength", c.tensile_strength, {"Pa", interval::positive(), "σ_t at the scaling centre"});
}
template <class V>
void describe(V& v, tensile_sampled_input& c) {
  v.field("tensile_strength", c.tensile_strength, {"Pa", interval::positive(), "σ_t on the sampled sector mid-lines"});
  v.field("levels", c.levels,
          {"-", interval::open_closed(0, 1), "ξ of the sampled points on each sector mid-line", 1, 64});
}
template <class V>
void describe(V& v, mohr_coulomb_input& c) {
  v.field("cohesion", c.cohesion, {"Pa", interval::positive(), "cohesion c"});
  v.field("friction_angle_deg", c.friction_angle_deg, {"deg", interval::closed_open(0, 90), "friction angle φ"});
  v.field("tensile_cutoff", c.tensile_cutoff, {"Pa", interval::positive(), "tension cut-off"});
}
template <class V>
void describe(V& v, hoek_brown_input& c) {
  v.field("sigma_ci", c.sigma_ci, {"Pa", interval::positive(), "uniaxial compressive strength of the intact material"});
  v.field("m_b", c.m_b, {"-", interval::positive(), "Hoek-Brown constant m_b"});
  v.field("s", c.s, {"-", interval::open_closed(0, 1), "Hoek-Brown constant s"});
  v.field("a", c.a, {"-", interval::open(0, 1), "Hoek-Brown exponent a"});
}
template <class V>
void describe(V& v, octahedral_shear_input& c) {
  v.field("shear_strength", c.shear_strength, {"Pa", interval::positive(), "octahedral shear strength τ_f"});
}

using criterion_kind =
    std::variant<tensile_input, tensile_sampled_input, mohr_coulomb_input, hoek_brown_input, octahedral_shear_input>;

inline const sbfdem::choice_list<std::size_t>& criterion_names() {
  static const sbfdem::choice_list<std::size_t> names{
      {"tensile", 0}, {"tensile_sampled", 1}, {"mohr_coulomb", 2}, {"hoek_brown", 3}, {"octahedral_shear", 4}};
  return names;
}

struct criterion_input {
  criterion_kind kind{};
  weibull_input weibull{};
};

template <class V>
void describe(V& v, criterion_input& c) {
  sbfdem::cli::describe_alternatives(
      v, "type", c.kind, criterion_names(),
      [](std::size_t i) { return sbfdem::cli::default_alternative<criterion_kind>(i); },
      "the breakage criterion at the scaling centre; its fields beside it", true);
  v.object("weibull", c.weibull);
}

struct grain_material_input {
  double youngs_modulus = br::model_params{}.material.youngs_modulus;
  double poisson_ratio = br::model_params{}.material.poisson_ratio;
  sbfdem::sbfem::plane plane = sbfdem::sbfem::plane::stress;
};

template <class V>
void describe(V& v, grain_material_input& m) {
  v.field("youngs_modulus", m.youngs_modulus, {"Pa", interval::open_closed(0, 1e15), "Young's modulus of the grains"});
  v.field("poisson_ratio", m.poisson_ratio, {"-", interval::open(-1, 0.5), "Poisson's ratio of the grains"});
  v.choice("plane", m.plane,
           sbfdem::choice_list<sbfdem::sbfem::plane>{{"stress", sbfdem::sbfem::plane::stress},
                                                     {"strain", sbfdem::sbfem::plane::strain}},
           "plane strain adds σz = ν(σx + σy) to the criteria");
}

struct guards_input {
  double min_size = 0;
  double min_area_fraction = br::fragment_guards<double>{}.min_area_fraction;
  double min_angle_deg = 10;  // degree x 10 is the library's default min_angle, bit for bit
  double min_edge_length = 0;
};

template <class V>
void describe(V& v, guards_input& g) {
  v.field("min_size", g.min_size, {"m", interval::non_negative(), "comminution limit: smaller grains never split"});
  v.field("min_area_fraction", g.min_area_fraction,
          {"-", interval::closed_open(0, 0.5), "smallest child / parent area"});
  v.field("min_angle_deg", g.min_angle_deg,
          {"deg", interval::closed_open(0, 60), "smallest interior angle of a child"});
  v.field("min_edge_length", g.min_edge_length, {"m", interval::non_negative(), "shortest edge of a child"});
}

enum class split_rule_kind { failure_mode, major_compression, shear_angle, loaded_contacts };
using discretisation_rule = br::grain_discretisation::rule;

struct breakage_input {
  required<criterion_input> criterion{};
  split_rule_kind split_rule = split_rule_kind::failure_mode;
  std::size_t check_interval = br::model_params{}.check_interval;
  grain_material_input material{};
  discretisation_rule discretisation = br::model_params{}.discretisation.choice;
  std::optional<int> element_order;
  std::optional<int> elements_per_edge;
  guards_input guards{};
  br::time_step_rule time_step_rule = br::model_params{}.on_unstable_fragments;
  bool log = true;
};

template <class V>
void describe(V& v, breakage_input& b) {
  v.field("criterion", b.criterion, {"", interval::any(), "the criterion: type, its strengths, weibull"});
  v.choice("split_rule", b.split_rule,
           sbfdem::choice_list<split_rule_kind>{{"failure_mode", split_rule_kind::failure_mode},
                                                {"major_compression", split_rule_kind::major_compression},
                                                {"shear_angle", split_rule_kind::shear_angle},
                                                {"loaded_contacts", split_rule_kind::loaded_contacts}},
           "failure_mode: along the major compression in tension, at the shear angle in shear; loaded_contacts: "
           "through the two most loaded contacts");
  v.field("check_interval", b.check_interval, {"", interval::closed(1, 1e6), "stresses checked every this many steps"});
  v.object("material", b.material);
  v.choice("discretisation", b.discretisation,
           sbfdem::choice_list<discretisation_rule>{{"resolved", discretisation_rule::resolved},
                                                    {"uniform", discretisation_rule::uniform},
                                                    {"corner_graded", discretisation_rule::corner_graded}},
           "the S-elements' line elements: resolved (order and element ends per grain shape, docs/method.md §1.8), "
           "uniform (elements_per_edge equal elements), or cubic elements graded toward the corners");
  v.field("element_order", b.element_order,
          {"", interval::closed(1, 10),
           "uniform and corner_graded: order of the line elements (null: 1 uniform, 3 corner_graded)"});
  v.field("elements_per_edge", b.elements_per_edge,
          {"", interval::closed(1, 64), "uniform only: elements per edge (null: 1)"});
  v.object("guards", b.guards);
  v.choice("time_step_rule", b.time_step_rule,
           sbfdem::choice_list<br::time_step_rule>{{"refuse_split", br::time_step_rule::refuse_split},
                                                   {"mark_unbreakable", br::time_step_rule::mark_unbreakable},
                                                   {"reduce_time_step", br::time_step_rule::reduce_time_step}},
           "when the fragments would need a smaller Δt: refuse the split, mark the grain unbreakable, or split and "
           "lower Δt");
  v.field("log", b.log, {"", interval::any(), "write breakage.csv"});
}

// Every criterion and split rule of the library, chosen at run time (one simulation type).
using any_criterion = br::criterion_variant<br::tensile_at_centre<>, br::tensile_sampled<>, br::mohr_coulomb<>,
                                            br::hoek_brown<>, br::octahedral_shear<>>;
using any_split_rule = br::split_rule_variant<br::split_along_major_compression, br::split_at_shear_angle,
                                              br::split_by_failure_mode, br::split_through_loaded_contacts<>>;
using breakage_model = br::stress_breakage<any_criterion, any_split_rule>;

struct breakage_spec {
  any_criterion criterion;
  any_split_rule split_rule;
  br::model_params params = br::default_model_params();
  bool log = true;  // write breakage.csv
};

// Refuses what the ranges cannot: a Weibull block without its modulus, elements per edge other
// than uniform's, an element order of the resolved discretisation.
inline void validate(const breakage_input& b) {
  const weibull_input& w = b.criterion.value.weibull;
  if ((w.reference_size > 0 || w.random) && !w.modulus)
    sbfdem::cli::reading::refuse("breakage.criterion.weibull.modulus",
                                 "missing (the Weibull modulus m > 0, needed by a size effect or random strengths)");
  if (b.elements_per_edge && b.discretisation != discretisation_rule::uniform)
    sbfdem::cli::reading::refuse("breakage.elements_per_edge", "only used by discretisation \"uniform\"");
  if (b.element_order && b.discretisation == discretisation_rule::resolved)
    sbfdem::cli::reading::refuse("breakage.element_order",
                                 "not used by discretisation \"resolved\" (its orders come from each grain's shape); "
                                 "give \"discretisation\": \"uniform\" or \"corner_graded\"");
}

inline any_criterion make_criterion(const criterion_input& c) {
  const br::weibull_strength<double> w{c.weibull.reference_size, c.weibull.modulus.value_or(0), c.weibull.random,
                                       c.weibull.seed};
  switch (c.kind.index()) {
    case 0:
      return {br::tensile_at_centre<>{std::get<0>(c.kind).tensile_strength.value, w}};
    case 1: {
      br::tensile_sampled<> t;
      t.tensile_strength = std::get<1>(c.kind).tensile_strength.value;
      t.levels = std::get<1>(c.kind).levels;
      t.weibull = w;
      return {t};
    }
    case 2: {
      const mohr_coulomb_input& in = std::get<2>(c.kind);
      br::mohr_coulomb<> m;
      m.cohesion = in.cohesion.value;
      m.friction_angle = degree * in.friction_angle_deg.value;
      m.tensile_cutoff = in.tensile_cutoff.value;
      m.weibull = w;
      return {m};
    }
    case 3: {
      const hoek_brown_input& in = std::get<3>(c.kind);
      br::hoek_brown<> h;
      h.sigma_ci = in.sigma_ci.value;
      h.m_b = in.m_b.value;
      h.s = in.s;
      h.a = in.a;
      h.weibull = w;
      return {h};
    }
    default:
      return {br::octahedral_shear<>{std::get<4>(c.kind).shear_strength.value, w}};
  }
}

inline any_split_rule make_split_rule(split_rule_kind r) {
  switch (r) {
    case split_rule_kind::major_compression:
      return {br::split_along_major_compression{}};
    case split_rule_kind::shear_angle:
      return {br::split_at_shear_angle{}};
    case split_rule_kind::loaded_contacts:
      return {br::split_through_loaded_contacts<>{}};
    case split_rule_kind::failure_mode:
      break;
  }
  return {br::split_by_failure_mode{}};
}

// The library's breakage model settings of a checked breakage block.
inline breakage_spec make_breakage_spec(const breakage_input& in) {
  breakage_spec b;
  b.criterion = make_criterion(in.criterion.value);
  b.split_rule = make_split_rule(in.split_rule);
  br::model_params& p = b.params;
  p.check_interval = in.check_interval;
  p.material.youngs_modulus = in.material.youngs_modulus;
  p.material.poisson_ratio = in.material.poisson_ratio;
  p.material.condition = in.material.plane;
  if (in.discretisation == discretisation_rule::corner_graded)
    p.discretisation = br::grain_discretisation::corner_graded();
  if (in.discretisation == discretisation_rule::uniform) p.discretisation = br::grain_discretisation::uniform();
  if (in.element_order) p.discretisation.element_order = *in.element_order;
  if (in.elements_per_edge) p.discretisation.elements_per_edge = *in.elements_per_edge;
  p.guards.min_size = in.guards.min_size;
  p.guards.min_area_fraction = in.guards.min_area_fraction;
  p.guards.min_angle = degree * in.guards.min_angle_deg;
  p.guards.min_edge_length = in.guards.min_edge_length;
  p.on_unstable_fragments = in.time_step_rule;
  b.log = in.log;
  return b;
}

}  // namespace sbfdem_cli::run
