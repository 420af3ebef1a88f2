#pragma once
// `sbfdem element`: one S-element from a JSON object on standard input to a JSON object on standard
// output, so the element can be cross-checked against other codes and scripts. Input fields:
// polygon, material {E, nu, density, plane}, elements_per_edge, order, strategy
// ("eigen" | "schur" | "auto"), scaling_centre, displacements or forces (one pair per boundary node,
// in output order), or point_loads [{point, force}, ...] (on the boundary, self-equilibrated),
// discretisation ("book": order and elements_per_edge as given; "breakage": the breakage model's
// default S-element and load mapping for this polygon), points. Bad input: a one-line message on standard error and exit code 1.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <iostream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "field_table.hpp"
#include "json_reader.hpp"

#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/breakage/model.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/sbfem/sbfem.hpp"

namespace sbfdem_cli::element {

using json = nlohmann::ordered_json;
using sbfdem::vec2;

[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
  throw sbfdem::config_error(path + ": " + what);
}

enum class strategy_choice { automatic, eigen, schur };
enum class discretisation_choice { book, breakage };

// The input (README, "sbfdem element"); every field is read through its description
// (json_reader.hpp). polygon and material (with E, nu, density) must be given.
struct material_input {
  double E = 1;
  double nu = 0;
  double density = 1;
  sbfdem::sbfem::plane plane = sbfdem::sbfem::plane::stress;
};

template <class V>
void describe(V& v, material_input& m) {
  v.field("E", m.E, {"Pa", sbfdem::interval::closed(1e-6, 1e15), "Young's modulus"});
  v.field("nu", m.nu, {"-", sbfdem::interval::open(-1, 0.5), "Poisson's ratio"});
  v.field("density", m.density, {"kg/m^3", sbfdem::interval::closed(0, 1e6), "mass density (0: no mass matrix)"});
  v.choice("plane", m.plane,
           sbfdem::choice_list<sbfdem::sbfem::plane>{{"stress", sbfdem::sbfem::plane::stress},
                                                     {"strain", sbfdem::sbfem::plane::strain}},
           "plane stress or plane strain");
}

// The most degrees of freedom an element may have: its eigenproblem has twice as many unknowns,
// dense matrices of that size squared, and a cost that grows as about its cube. Measured on the
// shared 2-core machine under load (Release, "schur"): 216 DOF 1.5 s, 1024 DOF 320 s (the fuzzer
// found the latter kind as a timeout); 256 keeps the worst input to a few seconds.
inline constexpr std::size_t max_degrees_of_freedom = 256;

// A concentrated force at a point of the boundary (issue 11).
struct point_load_input {
  vec2 point{0, 0};
  vec2 force{0, 0};
};

template <class V>
void describe(V& v, point_load_input& l) {
  v.field("point", l.point, {"m", sbfdem::interval::magnitude(1e10), "a point on the polygon boundary [x, y]"});
  v.field("force", l.force, {"N/m", sbfdem::interval::magnitude(1e30), "the force there [fx, fy]"});
}

struct element_input {
  std::vector<vec2> polygon{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  material_input material{};
  int elements_per_edge = 1;
  int order = 1;
  strategy_choice strategy = strategy_choice::automatic;
  std::optional<vec2> scaling_centre;
  std::vector<double> displacements;          // one pair per boundary node, in output order
  std::vector<double> forces;                 // or these nodal forces
  std::vector<point_load_input> point_loads;  // or these point forces on the boundary
  discretisation_choice discretisation = discretisation_choice::book;
  std::vector<vec2> points;  // stresses at these points
};

template <class V>
void describe(V& v, element_input& in) {
  v.field("polygon", in.polygon,
          {"m", sbfdem::interval::magnitude(1e10), "vertices [[x, y], ...], counter-clockwise", 3, 256});
  v.object("material", in.material);
  v.field("elements_per_edge", in.elements_per_edge,
          {"", sbfdem::interval::closed(1, 64), "line elements on each edge"});
  v.field("order", in.order, {"", sbfdem::interval::closed(1, 10), "order of the line elements"});
  v.choice(
      "strategy", in.strategy,
      sbfdem::choice_list<strategy_choice>{
          {"auto", strategy_choice::automatic}, {"eigen", strategy_choice::eigen}, {"schur", strategy_choice::schur}},
      "decomposition of the eigenproblem");
  v.field("scaling_centre", in.scaling_centre,
          {"m", sbfdem::interval::magnitude(1e10), "the scaling centre (default: the centroid)"});
  v.field("displacements", in.displacements,
          {"m", sbfdem::interval::magnitude(1e10), "nodal displacements, one pair per boundary node", 0,
           2 * max_degrees_of_freedom});
  v.field("forces", in.forces,
          {"N/m", sbfdem::interval::magnitude(1e30), "or nodal forces (solved for the displacements)", 0,
           2 * max_degrees_of_freedom});
  v.field("point_loads", in.point_loads,
          {"", sbfdem::interval::any(),
           "or point forces on the boundary, self-equilibrated (solved for the displacements)", 0, 10000});
  v.choice(
      "discretisation", in.discretisation,
      sbfdem::choice_list<discretisation_choice>{{"book", discretisation_choice::book},
                                                 {"breakage", discretisation_choice::breakage}},
      "book: order and elements_per_edge as given; breakage: the breakage model's default S-element and load mapping");
  v.field(
      "points", in.points,
      {"m", sbfdem::interval::magnitude(1e10), "stresses at these points (needs displacements or forces)", 0, 10000});
}

// Refuses point loads off the boundary (naming the load) or not self-equilibrated (with the
// residual; NaN-safe: a residual that overflows refuses).
inline void check_point_loads(const element_input& in) {
  const sbfdem::geometry::polygon poly(in.polygon, "polygon");
  const vec2 c = sbfdem::geometry::centroid(poly);
  double size = 0, scale = 0;
  for (const vec2& v : poly) size = std::max(size, 2 * (v - c).norm());
  Eigen::Vector3d net = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < in.point_loads.size(); ++i) {
    const point_load_input& l = in.point_loads[i];
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t e = 0; e < poly.size(); ++e) {
      const vec2 a = poly.vertex(e), ab = poly.vertex(e + 1) - a;
      d = std::min(d, (a + std::clamp((l.point - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) * ab - l.point).norm());
    }
    if (!(d <= 1e-6 * size)) {
      fail("point_loads[" + std::to_string(i) + "].point",
           "(" + sbfdem::interval::number(l.point.x()) + ", " + sbfdem::interval::number(l.point.y()) +
               ") is not on the polygon boundary (distance " + sbfdem::interval::number(d) +
               ", tolerance 1e-6 of the polygon size)");
    }
    net += Eigen::Vector3d(l.force.x(), l.force.y(), sbfdem::cross<double>(l.point - c, l.force));
    scale += l.force.norm();
  }
  const double residual = Eigen::Vector3d(net(0), net(1), net(2) / (0.5 * size)).norm();
  if (!(residual <= 1e-9 * scale)) {
    std::ostringstream m;
    m << "the loads are not self-equilibrated: net force (" << net(0) << ", " << net(1) << "), net moment " << net(2)
      << " about the centroid (relative residual " << (scale > 0 ? residual / scale : residual) << " > 1e-9)";
    fail("point_loads", m.str());
  }
}

// Reads the input and refuses what the element cannot be built from, naming the field.
inline element_input read_input(std::string_view text) {
  const sbfdem::cli::input_json j = sbfdem::cli::parse_input(text, "standard input");
  if (!j.is_object()) fail("input", "must be an object {...}");
  for (const char* k : {"polygon", "material"})
    if (!j.contains(k)) fail(k, "missing");
  if (j["material"].is_object())
    for (const char* k : {"E", "nu", "density"})
      if (!j["material"].contains(k)) fail(std::string("material.") + k, "missing");
  if (j.contains("point_loads") && j["point_loads"].is_array())
    for (std::size_t i = 0; i < j["point_loads"].size(); ++i)
      if (!j["point_loads"][i].is_object() || !j["point_loads"][i].contains("point") ||
          !j["point_loads"][i].contains("force"))
        fail("point_loads[" + std::to_string(i) + "]", "needs \"point\" and \"force\"");
  element_input in;
  sbfdem::cli::reading::read_value(j, std::string(), in, sbfdem::field_info{});
  if (int(!in.displacements.empty()) + int(!in.forces.empty()) + int(!in.point_loads.empty()) > 1)
    fail("forces", "give one of displacements, forces or point_loads");
  if (!in.points.empty() && in.displacements.empty() && in.forces.empty() && in.point_loads.empty())
    fail("points", "stresses need displacements, forces or point_loads");
  if (in.discretisation == discretisation_choice::breakage &&
      (in.order != 1 || in.elements_per_edge != 1 || in.strategy != strategy_choice::automatic || in.scaling_centre))
    fail("discretisation", "\"breakage\" sets order, elements_per_edge, strategy and scaling_centre; leave them out");
  // The polygon first: a bad polygon is the root cause of any odd area below.
  const double area = sbfdem::geometry::area(sbfdem::geometry::polygon(in.polygon, "polygon"));
  if (in.material.density > 0 && !(in.material.density * area > 1e-200))
    fail("material.density", "the mass density x area = " + sbfdem::interval::number(in.material.density * area) +
                                 " underflows (must be 0 or > 1e-200 kg/m)");
  const std::size_t dofs = 2 * in.polygon.size() * std::size_t(in.elements_per_edge) * std::size_t(in.order);
  if (dofs > max_degrees_of_freedom)
    fail("elements_per_edge", "the element would have " + std::to_string(dofs) + " degrees of freedom (2 x " +
                                  std::to_string(in.polygon.size()) + " edges x " +
                                  std::to_string(in.elements_per_edge) + " elements x order " +
                                  std::to_string(in.order) + "); the bound is " +
                                  std::to_string(max_degrees_of_freedom));
  if (!in.point_loads.empty()) check_point_loads(in);
  return in;
}

inline Eigen::VectorXd vector_of(const std::vector<double>& values, const std::string& path, Eigen::Index size) {
  if (static_cast<Eigen::Index>(values.size()) != size) {
    fail(path, "expected " + std::to_string(size) + " values (one pair per boundary node), got " +
                   std::to_string(values.size()));
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), size);
}

// Finite numbers only: a NaN or infinity in a result is a failure, never output.
inline double finite(double v, const char* what) {
  if (!std::isfinite(v)) throw sbfdem::numerical_error(std::string("non-finite result in ") + what);
  return v;
}

inline json matrix_json(const Eigen::MatrixXd& m, const char* what) {
  json out = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(finite(m(i, j), what));
    out.push_back(row);
  }
  return out;
}

inline json vector_json(const Eigen::VectorXd& v, const char* what) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(finite(v(i), what));
  return out;
}

template <class Strategy>
sbfdem::sbfem::s_element build(const element_input& in, const Strategy& s) {
  const sbfdem::geometry::polygon poly(in.polygon, "polygon");
  const sbfdem::sbfem::material mat{in.material.E, in.material.nu, in.material.density, in.material.plane};
  sbfdem::sbfem::validate(mat, "material");
  return sbfdem::sbfem::make_element(poly, mat, sbfdem::sbfem::runtime_edges{in.order, in.elements_per_edge}, s,
                                     in.scaling_centre);
}

inline sbfdem::sbfem::s_element build_any(const element_input& in) {
  switch (in.strategy) {
    case strategy_choice::eigen:
      return build(in, sbfdem::sbfem::eigen_decomposition{});
    case strategy_choice::schur:
      return build(in, sbfdem::sbfem::schur_decomposition{});
    case strategy_choice::automatic:
      break;
  }
  return build(in, sbfdem::sbfem::automatic_decomposition{});
}

// The element for the input, reporting the discretisation it used: "book" as asked, "breakage"
// through the breakage model's own default (breakage::make_grain_element).
inline sbfdem::sbfem::s_element build_for_input(const element_input& in, json& out) {
  if (in.discretisation == discretisation_choice::book) {
    out["discretisation"] = "book";
    out["order"] = in.order;
    out["elements_per_edge"] = in.elements_per_edge;
    return build_any(in);
  }
  const sbfdem::breakage::grain_discretisation d = sbfdem::breakage::default_model_params().discretisation;
  out["discretisation"] = "breakage";
  out["edge_division"] = sbfdem::breakage::to_string(d.choice);
  const sbfdem::sbfem::material mat{in.material.E, in.material.nu, in.material.density, in.material.plane};
  sbfdem::sbfem::validate(mat, "material");
  const sbfdem::geometry::polygon poly(in.polygon, "polygon");
  const sbfdem::sbfem::edge_layout layout = sbfdem::breakage::grain_layout(poly, d);
  out["order"] = layout.order;
  json per_edge = json::array();  // the resolved rule chooses the count per edge
  for (const std::vector<double>& t : layout.breaks) per_edge.push_back(t.size() - 1);
  out["elements_per_edge"] = per_edge;
  return sbfdem::breakage::make_grain_element(poly, mat, d);
}

// The nodal loads of the point loads: the breakage model's mapping (breakage::add_point_load) for
// "breakage", sbfem::add_point_force on the element as asked for "book".
inline Eigen::VectorXd nodal_loads(const sbfdem::sbfem::s_element& el, const element_input& in) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(el.dof_count());
  for (const point_load_input& l : in.point_loads) {
    if (in.discretisation == discretisation_choice::breakage)
      sbfdem::breakage::add_point_load(el.mesh(), l.point - el.scaling_centre(), l.force, f, 0);
    else
      sbfdem::sbfem::add_point_force(el, l.point, l.force, f, 1e-6);
  }
  return f;
}

// The stress at points[i], the point named when it lies outside the element.
inline json stress_at_point(const sbfdem::sbfem::s_element& el, const Eigen::VectorXd& u, const vec2& p,
                            std::size_t i) {
  try {
    return vector_json(sbfdem::sbfem::stress_at(el, u, p), "stress_at_points");
  } catch (const sbfdem::error& e) {
    fail("points[" + std::to_string(i) + "]", e.what());
  }
}

inline json run(const element_input& in) {
  using namespace sbfdem::sbfem;
  json out;
  const s_element el = build_for_input(in, out);
  json nodes = json::array();
  for (const vec2& p : el.boundary_nodes())
    nodes.push_back({finite(p.x(), "boundary_nodes"), finite(p.y(), "boundary_nodes")});
  out["boundary_nodes"] = nodes;
  out["eigenvalues"] = vector_json(el.eigenvalues().real(), "eigenvalues");
  out["stiffness"] = matrix_json(el.stiffness(), "stiffness");
  out["mass"] = matrix_json(el.mass(), "mass");
  const double dt = el.critical_time_step();
  out["critical_time_step"] = std::isinf(dt) ? json(nullptr) : json(finite(dt, "critical_time_step"));
  out["strategy"] = to_string(el.strategy_used());
  out["conditioning"] = finite(el.conditioning(), "conditioning");
  std::optional<Eigen::VectorXd> u;
  if (!in.displacements.empty()) u = vector_of(in.displacements, "displacements", el.dof_count());
  if (!in.forces.empty() || !in.point_loads.empty()) {
    const quasi_static_result r = quasi_static_solve(
        el, in.point_loads.empty() ? vector_of(in.forces, "forces", el.dof_count()) : nodal_loads(el, in), {}, true);
    u = r.displacements;
    out["displacements"] = vector_json(*u, "displacements");
  }
  if (u) {
    out["stress_at_centre"] = vector_json(stress_at_centre(el, *u), "stress_at_centre");
    out["average_stress"] = vector_json(average_stress(el, *u), "average_stress");
    if (!in.points.empty()) {
      json s = json::array();
      for (std::size_t i = 0; i < in.points.size(); ++i) s.push_back(stress_at_point(el, *u, in.points[i], i));
      out["stress_at_points"] = s;
    }
  }
  return out;
}

// The element's output for JSON input text.
inline json run_text(std::string_view text) { return run(read_input(text)); }

inline int command(int argc, char** argv) {
  const std::string option = argc == 2 ? argv[1] : "";
  if (option == "--print-default-config") {
    std::cout << sbfdem::cli::to_json_described(element_input{}).dump(2) << "\n";
    return 0;
  }
  if (option == "--print-fields") {
    std::cout << sbfdem::cli::field_table<element_input>();
    return 0;
  }
  const bool check = option == "--check";  // print "ok" instead of the output
  if (argc > 2 || (argc == 2 && !check))
    throw sbfdem::config_error(
        "usage: sbfdem element [--check | --print-default-config | --print-fields] < INPUT.json (JSON on standard "
        "input)");
  const std::string text = sbfdem::cli::read_text_stream(std::cin, "standard input");
  const json out = run_text(text);
  std::cout << (check ? std::string("ok") : out.dump()) << "\n";
  return 0;
}

}  // namespace sbfdem_cli::element
