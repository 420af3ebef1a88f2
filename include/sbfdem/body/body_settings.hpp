#pragma once
// How the grains of a scene or an experiment move, described once (core/describe.hpp) for the
// readers of the sbfdem program, the checks and the field tables: "body": "rigid" | "deformable"
// (body_kind) and the deformable grains' parameters (deformable_settings, the "deformable" block,
// read by body "deformable" only). make_body_model() turns them into the host's body model
// (Traits::body_model: body::rigid or body::deformable, docs/method.md §5), refusing a kind the
// host was not compiled for.
#include <string>

#include "sbfdem/body/deformable.hpp"
#include "sbfdem/body/rigid.hpp"
#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/sbfem/line_element.hpp"
#include "sbfdem/sbfem/material.hpp"

namespace sbfdem::body {

enum class body_kind { rigid, deformable };

inline choice_list<body_kind> body_choices() {
  return {{"rigid", body_kind::rigid}, {"deformable", body_kind::deformable}};
}

// The help text of the "body" choice (the same in every configuration).
inline constexpr const char* body_help =
    "rigid: rigid grains, stress quasi-static from the contacts; deformable: each grain's S-element "
    "integrated with it (the \"deformable\" block, docs/method.md §5)";

// The deformable grains' parameters (every grain the same; its density is its own). The mesh
// default, one linear element per edge, was measured against order 2 (docs/method.md §5.3).
struct deformable_settings {
  double youngs_modulus = 50e9;               // E [Pa]
  double poisson_ratio = 0.25;                // nu [-]
  sbfem::plane plane = sbfem::plane::stress;  // plane stress or strain
  double damping_mass = 0;                    // Rayleigh alpha: C = alpha M + beta K [1/s]
  double damping_stiffness = 0;               // Rayleigh beta [s]
  int element_order = 1;                      // line elements of the boundary mesh ...
  int elements_per_edge = 1;                  // ... and how many per polygon edge
};

template <class V>
void describe(V& v, deformable_settings& s) {
  v.field("youngs_modulus", s.youngs_modulus,
          {"Pa", interval::open_closed(0, 1e15), "Young's modulus of the deformable grains"});
  v.field("poisson_ratio", s.poisson_ratio, {"-", interval::open(-1, 0.5), "Poisson's ratio"});
  v.choice("plane", s.plane,
           choice_list<sbfem::plane>{{"stress", sbfem::plane::stress}, {"strain", sbfem::plane::strain}},
           "plane stress or plane strain");
  v.field("damping_mass", s.damping_mass,
          {"1/s", interval::closed(0, 1e12),
           "Rayleigh alpha (C = alpha M + beta K): damping ratio alpha / (2 omega) of a mode omega"});
  v.field("damping_stiffness", s.damping_stiffness,
          {"s", interval::closed(0, 1), "Rayleigh beta: damping ratio beta omega / 2 (lowers the stable step)"});
  v.field("element_order", s.element_order,
          {"", interval::closed(1, double(sbfem::max_element_order)), "order of the boundary's line elements"});
  v.field("elements_per_edge", s.elements_per_edge, {"", interval::closed(1, 16), "line elements per polygon edge"});
}

// body::deformable's parameters; throws invalid_parameter naming the dotted field under `path`
// ("deformable.youngs_modulus: must be in (0, 1e+15] [Pa], got -1").
inline deformable_params make_deformable_params(const deformable_settings& s, const std::string& path) {
  check_fields(s, path);
  deformable_params p;
  p.material = {s.youngs_modulus, s.poisson_ratio, 0.0, s.plane};
  p.damping = {s.damping_mass, s.damping_stiffness};
  p.discretisation = {s.element_order, s.elements_per_edge};
  return p;
}

// The body model `Model` (body::rigid or body::deformable) of `kind` and `s`; throws
// invalid_parameter naming `path`.body when the host's model is not the kind asked for, and the
// dotted field under `path`.deformable for a bad deformable parameter. `path` empty: top level.
template <class Model>
Model make_body_model(body_kind kind, const deformable_settings& s, const std::string& path = {}) {
  const std::string prefix = path.empty() ? std::string() : path + ".";
  const bool wanted = kind == body_kind::deformable;
  if (wanted != is_deformable_v<Model>)
    throw invalid_parameter(prefix + "body: \"" + (wanted ? "deformable" : "rigid") +
                            "\" but the host's body model is " +
                            (is_deformable_v<Model> ? "body::deformable" : "body::rigid"));
  if constexpr (is_deformable_v<Model>)
    return Model(make_deformable_params(s, prefix + "deformable"));
  else
    return Model{};
}

}  // namespace sbfdem::body
