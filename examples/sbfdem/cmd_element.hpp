#pragma once
// `sbfdem element`: one S-element from a JSON object on standard input to a JSON object on standard
// output, so the element can be cross-checked against other codes and scripts. Input fields:
// polygon, material {E, nu, density, plane}, elements_per_edge, order, strategy
// ("eigen" | "schur" | "auto"), scaling_centre, displacements or forces (one pair per boundary node,
// in output order), points; point_loads [{"point": [x, y], "force": [fx, fy]}, ...] (on the
// boundary, self-equilibrated) with discretisation "book" (order and elements_per_edge as given,
// the default) or "breakage" (the breakage model's default S-element and load mapping). Bad input: a one-line message on standard error and exit code 1.
#include <cmath>
#include <cstddef>
#include <algorithm>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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

inline double number(const json& j, const std::string& path) {
  if (!j.is_number()) fail(path, "expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "is not finite");
  return v;
}

inline int integer(const json& j, const std::string& path) {
  if (!j.is_number_integer()) fail(path, "expected an integer");
  return j.get<int>();
}

inline vec2 point(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 2) fail(path, "expected a point [x, y]");
  return vec2(number(j[0], path + "[0]"), number(j[1], path + "[1]"));
}

inline std::vector<vec2> points(const json& j, const std::string& path) {
  if (!j.is_array()) fail(path, "expected an array of points [[x, y], ...]");
  std::vector<vec2> out;
  for (std::size_t i = 0; i < j.size(); ++i) out.push_back(point(j[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

inline Eigen::VectorXd vector_of(const json& j, const std::string& path, Eigen::Index size) {
  if (!j.is_array()) fail(path, "expected an array of numbers");
  if (static_cast<Eigen::Index>(j.size()) != size) {
    fail(path, "expected " + std::to_string(size) + " values (one pair per boundary node), got " +
                   std::to_string(j.size()));
  }
  Eigen::VectorXd v(size);
  for (Eigen::Index i = 0; i < size; ++i) v(i) = number(j[static_cast<std::size_t>(i)], path + "[" + std::to_string(i) + "]");
  return v;
}

inline void check_keys(const json& j, const std::string& path, std::initializer_list<const char*> allowed) {
  if (!j.is_object()) fail(path, "expected an object {...}");
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* a : allowed) known = known || it.key() == a;
    if (!known) fail(path + "." + it.key(), "unknown field");
  }
}

inline sbfdem::sbfem::material read_material(const json& j) {
  check_keys(j, "material", {"E", "nu", "density", "plane"});
  for (const char* k : {"E", "nu", "density"}) {
    if (!j.contains(k)) fail(std::string("material.") + k, "missing");
  }
  sbfdem::sbfem::material m{number(j["E"], "material.E"), number(j["nu"], "material.nu"),
                            number(j["density"], "material.density"), sbfdem::sbfem::plane::stress};
  if (j.contains("plane")) {
    if (j["plane"] == "strain") {
      m.condition = sbfdem::sbfem::plane::strain;
    } else if (j["plane"] != "stress") {
      fail("material.plane", "expected \"stress\" or \"strain\"");
    }
  }
  sbfdem::sbfem::validate(m, "material");
  return m;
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
sbfdem::sbfem::s_element build(const json& in, const Strategy& s) {
  const sbfdem::geometry::polygon poly(points(in["polygon"], "polygon"), "polygon");
  const sbfdem::sbfem::material mat = read_material(in.at("material"));
  const sbfdem::sbfem::runtime_edges disc{in.contains("order") ? integer(in["order"], "order") : 1,
                                          in.contains("elements_per_edge")
                                              ? integer(in["elements_per_edge"], "elements_per_edge")
                                              : 1};
  std::optional<vec2> centre;
  if (in.contains("scaling_centre")) centre = point(in["scaling_centre"], "scaling_centre");
  return sbfdem::sbfem::make_element(poly, mat, disc, s, centre);
}

inline sbfdem::sbfem::s_element build_any(const json& in) {
  std::string s = "auto";
  if (in.contains("strategy")) {
    if (!in["strategy"].is_string()) fail("strategy", "expected a string");
    s = in["strategy"].get<std::string>();
  }
  if (s == "eigen") return build(in, sbfdem::sbfem::eigen_decomposition{});
  if (s == "schur") return build(in, sbfdem::sbfem::schur_decomposition{});
  if (s != "auto") fail("strategy", "expected \"eigen\", \"schur\" or \"auto\"");
  return build(in, sbfdem::sbfem::automatic_decomposition{});
}

// point_loads and discretisation (issue 11): the loads, checked on the boundary and in equilibrium.
struct point_load {
  vec2 point, force;
};

inline std::vector<point_load> read_point_loads(const json& j, const sbfdem::geometry::polygon& poly) {
  if (!j.is_array()) fail("point_loads", "expected an array of {\"point\": [x, y], \"force\": [fx, fy]}");
  const vec2 c = sbfdem::geometry::centroid(poly);
  double size = 0, scale = 0;
  for (const vec2& v : poly) size = std::max(size, 2 * (v - c).norm());
  std::vector<point_load> out;
  Eigen::Vector3d net = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = "point_loads[" + std::to_string(i) + "]";
    check_keys(j[i], at, {"point", "force"});
    if (!j[i].contains("point") || !j[i].contains("force")) fail(at, "needs \"point\" and \"force\"");
    const point_load l{point(j[i]["point"], at + ".point"), point(j[i]["force"], at + ".force")};
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t e = 0; e < poly.size(); ++e) {
      const vec2 a = poly.vertex(e), ab = poly.vertex(e + 1) - a;
      d = std::min(d, (a + std::clamp((l.point - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) * ab - l.point).norm());
    }
    if (!(d <= 1e-6 * size)) {
      fail(at + ".point", "(" + std::to_string(l.point.x()) + ", " + std::to_string(l.point.y()) +
                              ") is not on the polygon boundary (distance " + std::to_string(d) +
                              ", tolerance 1e-6 of the polygon size)");
    }
    net += Eigen::Vector3d(l.force.x(), l.force.y(), sbfdem::cross<double>(l.point - c, l.force));
    scale += l.force.norm();
    out.push_back(l);
  }
  const double residual = Eigen::Vector3d(net(0), net(1), net(2) / (0.5 * size)).norm();
  if (!(residual <= 1e-9 * scale)) {
    std::ostringstream m;
    m << "the loads are not self-equilibrated: net force (" << net(0) << ", " << net(1) << "), net moment "
      << net(2) << " about the centroid (relative residual " << (scale > 0 ? residual / scale : residual)
      << " > 1e-9)";
    fail("point_loads", m.str());
  }
  return out;
}

// The element and the nodal loads of the point loads: "book" through sbfem::add_point_force on the
// element as asked, "breakage" through the breakage model's own default (make_grain_element,
// add_point_load).
inline sbfdem::sbfem::s_element build_for_loads(const json& in, bool breakage, json& out) {
  if (!breakage) {
    out["discretisation"] = "book";
    out["order"] = in.contains("order") ? integer(in["order"], "order") : 1;
    out["elements_per_edge"] = in.contains("elements_per_edge") ? integer(in["elements_per_edge"], "elements_per_edge") : 1;
    return build_any(in);
  }
  for (const char* k : {"order", "elements_per_edge", "strategy", "scaling_centre"}) {
    if (in.contains(k)) fail(k, "is set by discretisation \"breakage\"; leave it out");
  }
  const sbfdem::breakage::grain_discretisation d = sbfdem::breakage::default_model_params().discretisation;
  out["discretisation"] = "breakage";
  out["edge_division"] = sbfdem::breakage::to_string(d.choice);
  out["order"] = d.element_order;
  out["elements_per_edge"] = sbfdem::breakage::elements_per_edge(d);
  return sbfdem::breakage::make_grain_element(sbfdem::geometry::polygon(points(in["polygon"], "polygon"), "polygon"),
                                             read_material(in.at("material")), d);
}

inline Eigen::VectorXd nodal_loads(const sbfdem::sbfem::s_element& el, const std::vector<point_load>& loads,
                                   bool breakage) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(el.dof_count());
  for (const point_load& l : loads) {
    if (breakage) sbfdem::breakage::add_point_load(el.mesh(), l.point - el.scaling_centre(), l.force, f, 0);
    else sbfdem::sbfem::add_point_force(el, l.point, l.force, f, 1e-6);
  }
  return f;
}

inline json run(const json& in) {
  check_keys(in, "input", {"polygon", "material", "elements_per_edge", "order", "strategy", "scaling_centre",
                           "displacements", "forces", "points", "point_loads", "discretisation"});
  if (!in.contains("polygon")) fail("polygon", "missing");
  if (!in.contains("material")) fail("material", "missing");
  if (in.contains("displacements") + in.contains("forces") + in.contains("point_loads") > 1)
    fail("forces", "give one of displacements, forces or point_loads");
  const std::string disc = in.contains("discretisation") && in["discretisation"].is_string()
                               ? in["discretisation"].get<std::string>() : (in.contains("discretisation") ? "?" : "book");
  if (disc != "book" && disc != "breakage") fail("discretisation", "expected \"book\" or \"breakage\"");
  std::vector<point_load> loads;
  if (in.contains("point_loads")) {
    loads = read_point_loads(in["point_loads"], sbfdem::geometry::polygon(points(in["polygon"], "polygon"), "polygon"));
  }
  using namespace sbfdem::sbfem;
  json out;
  const s_element el = build_for_loads(in, disc == "breakage", out);
  json nodes = json::array();
  for (const vec2& p : el.boundary_nodes()) nodes.push_back({finite(p.x(), "boundary_nodes"), finite(p.y(), "boundary_nodes")});
  out["boundary_nodes"] = nodes;
  out["eigenvalues"] = vector_json(el.eigenvalues().real(), "eigenvalues");
  out["stiffness"] = matrix_json(el.stiffness(), "stiffness");
  out["mass"] = matrix_json(el.mass(), "mass");
  const double dt = el.critical_time_step();
  out["critical_time_step"] = std::isinf(dt) ? json(nullptr) : json(finite(dt, "critical_time_step"));
  out["strategy"] = to_string(el.strategy_used());
  out["conditioning"] = finite(el.conditioning(), "conditioning");
  std::optional<Eigen::VectorXd> u;
  if (in.contains("displacements")) u = vector_of(in["displacements"], "displacements", el.dof_count());
  if (in.contains("forces") || in.contains("point_loads")) {
    const quasi_static_result r = quasi_static_solve(
        el, in.contains("forces") ? vector_of(in["forces"], "forces", el.dof_count()) : nodal_loads(el, loads, disc == "breakage"),
        {}, true);
    u = r.displacements;
    out["displacements"] = vector_json(*u, "displacements");
  }
  if (u) {
    out["stress_at_centre"] = vector_json(stress_at_centre(el, *u), "stress_at_centre");
    out["average_stress"] = vector_json(average_stress(el, *u), "average_stress");
    if (in.contains("points")) {
      json s = json::array();
      for (const vec2& p : points(in["points"], "points")) s.push_back(vector_json(stress_at(el, *u, p), "stress_at_points"));
      out["stress_at_points"] = s;
    }
  } else if (in.contains("points")) {
    fail("points", "stresses need displacements or forces");
  }
  return out;
}

inline int command(int argc, char** /*argv*/) {
  if (argc > 1) throw sbfdem::config_error("sbfdem element takes no arguments: it reads JSON on standard input");
  const std::string text((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
  json in;
  try {
    in = json::parse(text);
  } catch (const json::exception& e) {
    throw sbfdem::config_error(std::string("malformed JSON on standard input (") + e.what() + ")");
  }
  try {
    std::cout << run(in).dump() << "\n";
  } catch (const json::exception& e) {
    throw sbfdem::config_error(std::string("invalid input (") + e.what() + ")");
  }
  return 0;
}

}  // namespace sbfdem_cli::element
