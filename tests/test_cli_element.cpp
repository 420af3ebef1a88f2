// `sbfdem element`: the book square (Song 2018, Example 3.1) round-trips through the JSON driver,
// stresses come back for displacements and for forces, and each class of bad input gives a
// non-zero exit with a one-line message naming the problem and no output.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

struct result {
  int status = -1;
  std::string out, err;
};

// Runs `sbfdem element` with `input` on standard input (files in the build tree).
result element(const std::string& input) {
  const fs::path dir = fs::current_path() / "cli_element_io";
  fs::create_directories(dir);
  const fs::path in = dir / "in.json", err = dir / "err.txt";
  std::ofstream(in) << input;
  const cli_result run = run_sbfdem("element < \"" + in.string() + "\" 2> \"" + err.string() + "\"");
  result r{run.status, run.output, {}};
  std::ifstream e(err);
  r.err.assign(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
  return r;
}

const char* square = R"("polygon": [[-1,-1],[1,-1],[1,1],[-1,1]],
  "material": {"E": 10, "nu": 0, "density": 2, "plane": "stress"})";

// Refused: exit 1, nothing on stdout, one line on stderr containing `what`.
void refused(const std::string& input, const std::string& what) {
  const result r = element(input);
  CAPTURE(input);
  CHECK(r.status == 1);
  CHECK(r.out.empty());
  CHECK(r.err.find(what) != std::string::npos);
  CHECK(r.err.find('\n') == r.err.size() - 1);
  CHECK(r.err.find("nan") == std::string::npos);
}

}  // namespace

TEST_CASE("sbfdem element: the book square round trip (Song 2018, Example 3.1)") {
  const result r = element(std::string("{") + square + "}");
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  const json o = json::parse(r.out);
  CHECK(o["boundary_nodes"].size() == 4);
  CHECK(o["boundary_nodes"][1][0].get<double>() == 1.0);
  CHECK(o["boundary_nodes"][1][1].get<double>() == -1.0);
  // Printed values: lambda = 1.914854 (x2), 1 (x4), 0 (x2); K11 = 4.8936, K12 = 1.25, K13 = -2.3936.
  CHECK(std::abs(o["eigenvalues"][0].get<double>() - 1.914854) < 5e-7);
  CHECK(std::abs(o["eigenvalues"][5].get<double>() - 1.0) < 1e-15);
  CHECK(std::abs(o["eigenvalues"][7].get<double>()) < 1e-15);
  CHECK(std::abs(o["stiffness"][0][0].get<double>() - 4.8936) < 5e-5);
  CHECK(std::abs(o["stiffness"][0][1].get<double>() - 1.25) < 5e-5);
  CHECK(std::abs(o["stiffness"][0][2].get<double>() + 2.3936) < 5e-5);
  // Mass: the x-x entries sum to rho A = 8 (to 1e-12).
  double mx = 0;
  for (int i = 0; i < 8; i += 2)
    for (int j = 0; j < 8; j += 2) mx += o["mass"][i][j].get<double>();
  CHECK(std::abs(mx - 8.0) < 1e-12);
  CHECK(o["critical_time_step"].get<double>() > 0);
  CHECK(o.contains("stress_at_centre") == false);
}

TEST_CASE("sbfdem element: stresses from displacements (patch test) and from forces") {
  // u = (1e-3 x, -2e-3 y + 1e-3 x) at the 8 nodes of quadratic elements: eps = (1e-3, -2e-3,
  // 1e-3); D (E = 10, nu = 0) gives sigma = (1e-2, -2e-2, 5e-3) everywhere.
  const result r = element(std::string("{") + square +
                           R"(, "order": 2, "strategy": "schur", "displacements": [)"
                           "-1e-3,1e-3, 0,2e-3, 1e-3,3e-3, 1e-3,1e-3, 1e-3,-1e-3, 0,-2e-3, -1e-3,-3e-3, -1e-3,-1e-3],"
                           R"( "points": [[0.5, 0.2], [-0.9, 0.9]]})");
  REQUIRE(r.status == 0);
  const json o = json::parse(r.out);
  CHECK(o["strategy"] == "schur");
  const double exact[3] = {1e-2, -2e-2, 5e-3};
  for (int i = 0; i < 3; ++i) {
    CHECK(std::abs(o["stress_at_centre"][i].get<double>() - exact[i]) < 1e-12);
    CHECK(std::abs(o["average_stress"][i].get<double>() - exact[i]) < 1e-12);
    CHECK(std::abs(o["stress_at_points"][0][i].get<double>() - exact[i]) < 1e-12);
    CHECK(std::abs(o["stress_at_points"][1][i].get<double>() - exact[i]) < 1e-12);
  }
  // Forces -+(1, 1)/sqrt2 at the corners (-1,-1) and (1,1), pulling along the diagonal.
  const double s = 1 / std::sqrt(2.0);
  const result f = element(std::string("{") + square + R"(, "forces": [)" + std::to_string(-s) + "," +
                           std::to_string(-s) + ",0,0," + std::to_string(s) + "," + std::to_string(s) + ",0,0]}");
  REQUIRE(f.status == 0);
  const json of = json::parse(f.out);
  CHECK(of["displacements"].size() == 8);
  // Love: sxx = (1/A) sum x fx = (1/4)(-1 * -s + 1 * s) = s/2, syy = s/2, sxy = s/2 (tension along the diagonal).
  for (int i = 0; i < 3; ++i) CHECK(std::abs(of["average_stress"][i].get<double>() - s / 2) < 1e-6);
}

TEST_CASE("sbfdem element: each class of bad input is refused with a one-line message") {
  const std::string sq(square);
  refused("{\"polygon\": [[0,0],[1,0]", "standard input: not valid JSON at byte");
  refused("[1, 2]", "input: must be an object");
  refused(R"({"material": {"E": 1, "nu": 0, "density": 1}})", "polygon: missing");
  refused(R"({"polygon": [[0,0],[1,0],[1,1]]})", "material: missing");
  refused("{" + sq + R"(, "colour": "red"})", "colour: unknown field (known: polygon, material,");
  refused(R"({"polygon": [[0,0],[2,0],[1,0.2],[2,2],[0,2]], "material": {"E": 1, "nu": 0, "density": 1}})",
          "not convex");
  refused(R"({"polygon": [[0,0],[1,0],[1,1]], "material": {"E": 1, "nu": 0.5, "density": 1}})",
          "material.nu: must be in (-1, 0.5), got 0.5");
  refused(R"({"polygon": [[0,0],[1,0],[1,1]], "material": {"E": -1, "nu": 0, "density": 1}})",
          "material.E: must be in [1e-06, 1e+15] [Pa], got -1");
  refused(R"({"polygon": [[0,0],[1,0],[1,1]], "material": {"E": 1, "nu": 0, "density": 1, "plane": "shell"}})",
          "material.plane");
  refused(R"({"polygon": [[0,0],[1,0],["a",1]], "material": {"E": 1, "nu": 0, "density": 1}})",
          "polygon[2][0]: must be a number, got a string");
  refused("{" + sq + R"(, "strategy": "qz"})", "strategy");
  refused("{" + sq + R"(, "order": 11})", "order: must be an integer in [1, 10], got 11");
  refused("{" + sq + R"(, "elements_per_edge": 0})", "elements_per_edge: must be an integer in [1, 64], got 0");
  refused("{" + sq + R"(, "scaling_centre": [5, 5]})", "does not see edge");
  refused("{" + sq + R"(, "displacements": [1, 2, 3]})", "displacements: expected 8 values");
  refused("{" + sq + R"(, "forces": [1, 0, 0, 0, 0, 0, 0, 0]})", "not self-equilibrated");
  refused("{" + sq + R"(, "points": [[0, 0]]})", "stresses need displacements, forces or point_loads");
  refused("{" + sq + R"(, "displacements": [0,0,0,0,0,0,0,0], "points": [[5, 0]]})",
          "points[0]: S-element: the point (5, 0) lies outside the element");
}

// docs/reference-values.md R2: the square of side 2 pressed at the midpoints of two opposite edges.
const char* r2_square = R"("polygon": [[-1,-1],[1,-1],[1,1],[-1,1]],
  "material": {"E": 1, "nu": 0.25, "density": 1, "plane": "stress"})";

TEST_CASE("sbfdem element: point loads, book and breakage discretisations (R2 square, mid-edge loads)") {
  const std::string loads =
      R"(, "point_loads": [{"point": [0, -1], "force": [0, 1]}, {"point": [0, 1], "force": [0, -1]}])";
  const json reference = {0.3151628, -0.9625046, 0.0};
  const auto error = [&](const json& s) {
    double d = 0, n = 0;
    for (int i = 0; i < 3; ++i) {
      d += std::pow(s[i].get<double>() - reference[i].get<double>(), 2);
      n += std::pow(reference[i].get<double>(), 2);
    }
    return std::sqrt(d / n);
  };
  // "breakage": exactly the breakage model's default S-element and load mapping (the resolved
  // layout, breakage/grain_stress.hpp): for the square order 5, two elements per edge split at
  // the mid-edge, and the R2 values within 5e-4 (measured 2.8e-4; benchmarks/RESULTS.md, load mapping).
  const result b = element(std::string("{") + r2_square + loads + R"(, "discretisation": "breakage"})");
  REQUIRE(b.status == 0);
  const json ob = json::parse(b.out);
  CHECK(ob["discretisation"] == "breakage");
  CHECK(ob["edge_division"] == "resolved");
  CHECK(ob["order"] == 5);
  CHECK(ob["elements_per_edge"] == json::array({2, 2, 2, 2}));
  CHECK(error(ob["stress_at_centre"]) < 5e-4);
  // "book" (the default) with one linear element per edge: the forces land on the corners, so
  // sxx = 0 exactly (docs/reference-values.md R2) and the error is about 0.5 (measured 0.55).
  const result k = element(std::string("{") + r2_square + loads + "}");
  REQUIRE(k.status == 0);
  const json ok = json::parse(k.out);
  CHECK(ok["discretisation"] == "book");
  CHECK(ok["order"] == 1);
  CHECK(ok["elements_per_edge"] == 1);
  CHECK(std::abs(ok["stress_at_centre"][0].get<double>()) < 1e-12);
  CHECK(error(ok["stress_at_centre"]) > 0.3);
  // "book" at order 2: the mid-edge node carries the force; measured error 0.12.
  const result k2 = element(std::string("{") + r2_square + loads + R"(, "order": 2})");
  REQUIRE(k2.status == 0);
  CHECK(json::parse(k2.out)["order"] == 2);
  CHECK(error(json::parse(k2.out)["stress_at_centre"]) < 0.25);
}

TEST_CASE("sbfdem element: point loads off the boundary or out of equilibrium are refused") {
  const std::string sq(r2_square);
  refused(
      "{" + sq + R"(, "point_loads": [{"point": [0, -1], "force": [0, 1]}, {"point": [0, 0.9], "force": [0, -1]}]})",
      "point_loads[1].point");
  refused("{" + sq + R"(, "point_loads": [{"point": [0, -1], "force": [0, 1]}, {"point": [0, 1], "force": [0, -2]}]})",
          "net force (0, -1)");
  refused("{" + sq + R"(, "point_loads": [{"point": [-1, -1], "force": [0, 1]}, {"point": [1, 1], "force": [0, -1]}]})",
          "net moment -2");
  refused("{" + sq + R"(, "point_loads": [{"point": [0, -1]}]})", "point_loads[0]: needs \"point\" and \"force\"");
  refused("{" + sq + R"(, "point_loads": [], "discretisation": "fine"})", "discretisation:");
  refused("{" + sq + R"(, "point_loads": [], "discretisation": "breakage", "order": 2})",
          "discretisation: \"breakage\" sets order");
}
