// `sbfdem run`: the README example scenes run and give the documented numbers (checked against
// the analytical results: restitution of a head-on impact, the floor carrying the weight of a
// settled pile), and each class of bad scene is refused, before it starts, with its message.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

fs::path scenes() { return fs::path(__FILE__).parent_path().parent_path() / "examples" / "scenes"; }

json read_json(const fs::path& p) {
  std::ifstream in(p);
  REQUIRE(in.good());
  return json::parse(in);
}

// Output directories live under the working directory (the build tree), never the sources.
fs::path out_dir(const std::string& name) {
  const fs::path d = fs::current_path() / "cli_run_out" / name;
  fs::remove_all(d);
  return d;
}

// Writes `scene` to <out_dir(name)>/scene.json, runs it into <out_dir(name)>/out (status 0
// required) and returns that output directory.
fs::path run_scene(const json& scene, const std::string& name) {
  const fs::path dir = out_dir(name);
  fs::create_directories(dir);
  std::ofstream(dir / "scene.json") << scene.dump(1);
  const cli_result r = cli("run \"" + (dir / "scene.json").string() + "\" --out \"" + (dir / "out").string() + "\"");
  INFO(r.output);
  REQUIRE(r.status == 0);
  return dir / "out";
}

// The rows of a CSV file after its header, as numbers.
std::vector<std::vector<double>> csv_rows(const fs::path& csv, std::string& header) {
  std::ifstream in(csv);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> r;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}

// The rows of the last output time of states.csv, as {id -> columns}.
std::vector<std::vector<double>> last_states(const fs::path& csv) {
  std::string header;
  std::vector<std::vector<double>> rows = csv_rows(csv, header);
  CHECK(header == "step,time,id,x,y,angle,vx,vy,omega,fx,fy,torque,material");
  REQUIRE(!rows.empty());
  const double last = rows.back()[0];
  rows.erase(std::remove_if(rows.begin(), rows.end(), [last](const std::vector<double>& r) { return r[0] != last; }),
             rows.end());
  return rows;
}

double shoelace(const json& vertices) {
  double a = 0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const json& p = vertices[i];
    const json& q = vertices[(i + 1) % vertices.size()];
    a += p[0].get<double>() * q[1].get<double>() - q[0].get<double>() * p[1].get<double>();
  }
  return std::abs(a) / 2;
}

doctest::Approx rel(double expected, double tol) { return doctest::Approx(expected).epsilon(tol).scale(0); }

}  // namespace

TEST_CASE("the README's example scene is examples/scenes/two_squares.json") {
  std::ifstream in(fs::path(__FILE__).parent_path().parent_path() / "README.md");
  REQUIRE(in.good());
  const std::string readme((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t marker = readme.find("<!-- scene: examples/scenes/two_squares.json -->\n```json\n");
  REQUIRE(marker != std::string::npos);
  const std::size_t begin = readme.find('{', marker), end = readme.find("\n```", begin);
  REQUIRE(end != std::string::npos);
  CHECK(json::parse(readme.substr(begin, end - begin)) == read_json(scenes() / "two_squares.json"));
}

TEST_CASE("two_squares.json (README example): restitution 0.5, kinetic energy e^2, momentum kept") {
  const fs::path out = out_dir("two_squares");
  const cli_result r = cli("run \"" + (scenes() / "two_squares.json").string() + "\" --out \"" + out.string() + "\"");
  REQUIRE(r.status == 0);
  const json summary = read_json(out / "summary.json");
  CHECK(json::parse(r.output) == summary);  // the summary printed is the one written
  CHECK(summary["steps"] == 5000);
  CHECK(summary["contacts"]["total"] == 0);  // separated again
  // Equal masses approaching at 1 m/s: e = separation speed / approach speed.
  const std::vector<std::vector<double>> last = last_states(out / "states.csv");
  REQUIRE(last.size() == 2);
  const double e = last[1][6] - last[0][6];
  CHECK(e == rel(0.5, 1e-3));  // README: e = 0.50017
  // Centre of mass at rest, so the final kinetic energy is e^2 x the initial 250 J/m.
  const double k0 = summary["energy_initial"]["kinetic_translational"];
  CHECK(k0 == rel(2 * (1000 * 0.5 * 0.5 / 2), 1e-12));
  CHECK(summary["energy"]["kinetic_translational"].get<double>() == rel(e * e * k0, 1e-9));
  CHECK(summary["energy"]["dissipated_damping"].get<double>() == rel((1 - e * e) * k0, 1e-5));
  CHECK(std::abs(summary["energy_balance"]["relative_error"].get<double>()) < 1e-5);
  CHECK(std::abs(summary["linear_momentum"][0].get<double>()) < 1e-12 * 500);
  // Determinism: the same scene gives the same state hash.
  const fs::path again = out_dir("two_squares_again");
  REQUIRE(cli("run \"" + (scenes() / "two_squares.json").string() + "\" --out \"" + again.string() + "\"").status == 0);
  CHECK(read_json(again / "summary.json")["state_hash"] == summary["state_hash"]);
}

TEST_CASE(
    "settling_box.json: the floor carries the pile's weight, the side walls balance the floor's "
    "friction") {
  const json scene = read_json(scenes() / "settling_box.json");
  double weight = 0;
  for (const json& g : scene["grains"]) weight += shoelace(g["vertices"]) * g["density"].get<double>() * 9.81;
  const fs::path out = out_dir("settling_box");
  const cli_result r = cli("run \"" + (scenes() / "settling_box.json").string() + "\" --out \"" + out.string() + "\"");
  REQUIRE(r.status == 0);
  const json s = read_json(out / "summary.json");
  REQUIRE(s["walls"].size() == 3);
  CHECK(s["walls"][0]["normal_force"].get<double>() == rel(weight, 1e-4));  // README: 60.788 N/m
  double fx = 0;
  for (const json& w : s["walls"]) fx += w["force"][0].get<double>();
  CHECK(std::abs(fx) < 1e-6 * weight);
  CHECK(s["walls"][1]["force"][1].get<double>() == 0.0);  // frictionless side walls
  CHECK(s["energy"]["kinetic_translational"].get<double>() < 1e-12);
}

TEST_CASE(
    "servo_column.json: the servo lid holds its stress; the column compresses as four linear "
    "springs") {
  const fs::path out = out_dir("servo_column");
  const cli_result r = cli("run \"" + (scenes() / "servo_column.json").string() + "\" --out \"" + out.string() + "\"");
  REQUIRE(r.status == 0);
  const json s = read_json(out / "summary.json");
  const double sigma = 1e5, length = 0.01, mg = 2650 * length * length * 9.81;
  const json& lid = s["walls"][1];
  CHECK(lid["normal_force"].get<double>() / length == rel(sigma, 1e-6));
  CHECK(s["walls"][0]["normal_force"].get<double>() == rel(sigma * length + 3 * mg, 1e-6));  // 1007.799 N/m
  // A flat contact of length L is a spring k L^2 (area penalty): the gaps close and the four
  // contacts (lid, two between squares, floor) shorten the 3 cm column by sum F_i / (k L^2).
  double shortening = 0;
  for (int i = 0; i < 4; ++i) shortening += (sigma * length + i * mg) / (1e12 * length * length);
  CHECK(std::abs(lid["a"][1].get<double>() - (0.03 - shortening)) < 1e-3 * shortening);  // 0.02995984
}

TEST_CASE("\"law\": \"munjiza\": a block resting on the floor sinks to the depth of Munjiza's closed form") {
  // A square of half-width h at depth d in a floor: the floor's potential d/h on the square's
  // bottom face gives 2 p d, the square's own potential 1 - xi along the floor's face inside it
  // gives p (2 d - d^2 / h), so the weight W = p (4 d - d^2 / h) (dem/munjiza.hpp, by hand), and
  // d = h (2 - sqrt(4 - W / (p h))). The area penalty would give W / (4 k h^2) instead.
  const double h = 0.05, density = 2000, g = 9.81, p = 1e5;
  const double weight = density * 4 * h * h * g;
  const double depth = h * (2 - std::sqrt(4 - weight / (p * h)));
  const json scene = {
      {"grains", {{{"vertices", {{-h, 0}, {h, 0}, {h, 2 * h}, {-h, 2 * h}}}, {"density", density}}}},
      {"walls", {{{"type", "half_plane"}, {"a", {-1, 0}}, {"b", {1, 0}}}}},
      {"contact", {{"law", "munjiza"}, {"penalty", p}, {"tangential_stiffness", 1e5}, {"friction", 0.5}}},
      {"damping", {{"model", "local"}, {"coefficient", 0.7}}},
      {"gravity", {0, -g}},
      {"time_step", "auto"},
      {"duration", 1.0}};
  const fs::path out = run_scene(scene, "munjiza_block");
  const json s = read_json(out / "summary.json");
  CHECK(s["walls"][0]["normal_force"].get<double>() == rel(weight, 1e-13));  // measured 2.3e-14
  const std::vector<std::vector<double>> last = last_states(out / "states.csv");
  REQUIRE(last.size() == 1);
  MESSAGE("depth " << h - last[0][4] << " (relative error " << (h - last[0][4]) / depth - 1 << "), linear W/(4p) "
                   << weight / (4 * p));
  CHECK(h - last[0][4] == rel(depth, 2e-10));  // measured 9.5e-11 (states.csv has 12 digits)
}

TEST_CASE("a split the guards refuse is counted by reason and warned about in the summary") {
  // brazilian_disc.json with an edge guard no fragment can pass: the criterion asks, every cut
  // (the rule's and its fallbacks) is refused, the disc stays whole.
  json scene = read_json(scenes() / "brazilian_disc.json");
  scene["breakage"]["guards"] = {{"min_edge_length", 10.0}};
  const fs::path out = run_scene(scene, "refused_split");
  const json s = read_json(out / "summary.json");
  const json& b = s["breakage"];
  CHECK(s["grains"] == 1);
  CHECK(b["events"] == 0);
  CHECK(b["criterion_hits"].get<int>() > 0);
  CHECK(b["refusals"] == b["criterion_hits"]);
  CHECK(b["refused"]["short_edge"] == b["criterion_hits"]);
  REQUIRE(s["warnings"].size() == 1);
  CHECK(s["warnings"][0].get<std::string>().find("WARNING") != std::string::npos);
  CHECK(s["time_step_decisions"]["reductions"] == 0);
}

TEST_CASE(
    "brazilian_disc.json: the disc splits once along the loaded diameter at the tensile strength, "
    "logged in breakage.csv") {
  const fs::path out = out_dir("brazilian_disc");
  const cli_result r =
      cli("run \"" + (scenes() / "brazilian_disc.json").string() + "\" --out \"" + out.string() + "\"");
  REQUIRE(r.status == 0);
  const json s = read_json(out / "summary.json");
  const json& b = s["breakage"];
  CHECK(b["events"] == 1);
  CHECK(s["grains"] == 2);
  CHECK(b["elements_built"] == 3);                     // the disc, then each half once it is checked
  CHECK(b["time_step_reductions"] == 1);               // "reduce_time_step": the halves are stiffer
  CHECK(s["time"].get<double>() == rel(0.003, 1e-3));  // the duration, at the lowered step
  // The breakage counts behind the split, and the host's time-step decisions ("time_step": "auto").
  CHECK(b["criterion_hits"] == 1);
  CHECK(b["splits_by_cut"]["split_rule"] == 1);
  CHECK(b["refusals"] == 0);
  CHECK(b["marked_unbreakable"] == 0);
  CHECK(b["summary"].get<std::string>().rfind("breakage: 1 criterion hits, 1 splits", 0) == 0);
  CHECK(s["warnings"].empty());  // nothing refused, no S-element failed, Δt set by the host
  const json& dt = s["time_step_decisions"];
  CHECK(dt["mode"] == "auto");
  CHECK(dt["reductions"] == 1);  // the split lowered the stable step
  CHECK(dt["final"].get<double>() < dt["initial"].get<double>());
  CHECK(dt["final"].get<double>() == rel(dt["safety"].get<double>() * dt["critical"].get<double>(), 1e-12));
  CHECK(dt["limit"].get<double>() == rel(dt["final"].get<double>(), 1e-12));
  CHECK(s["contacts"]["engulfed_evaluations"] == 0);
  CHECK(std::abs(b["area_relative_change"].get<double>()) < 1e-12);
  std::string header;
  const std::vector<std::vector<double>> log = csv_rows(out / "breakage.csv", header);
  CHECK(header.rfind("step,time,parent,child_a,child_b,", 0) == 0);
  REQUIRE(log.size() == 1);
  const std::vector<double>& e = log[0];
  // Columns: sigma1 (14), sigma2 (15), criterion (16), mode (17), cut direction (20, 21).
  CHECK(e[16] >= 1.0);
  CHECK(e[16] < 1.001);                                      // checked every step while loading slowly
  CHECK(e[14] == rel(1e6, 1e-3));                            // sigma_1 = sigma_t
  CHECK(e[15] / e[14] == rel(-3.0, 0.05));                   // Hondros: sigma_y / sigma_x = -3 at a disc's centre
  CHECK(e[17] == 1);                                         // tensile
  CHECK(std::abs(e[20]) < std::sin(std::acos(-1.0) / 180));  // the cut is the loaded diameter (within 1 deg)
  CHECK(e[9] == rel(e[10], 1e-9));                           // mirror halves
  CHECK(e[9] + e[10] == rel(e[8], 1e-12));
}

namespace {

// Writes a variant of two_squares.json changed by `edit`, runs it, and returns the result; the
// run must not have started (no summary).
template <class Edit>
cli_result refused(const std::string& name, Edit edit) {
  json scene = read_json(scenes() / "two_squares.json");
  edit(scene);
  const fs::path dir = out_dir("bad_" + name);
  fs::create_directories(dir);
  const fs::path file = dir / "scene.json";
  std::ofstream(file) << scene.dump(1);
  const cli_result r = cli("run \"" + file.string() + "\" --out \"" + (dir / "out").string() + "\"");
  CHECK(!fs::exists(dir / "out" / "summary.json"));
  return r;
}

void check_refused(const cli_result& r, const std::string& message) {
  CHECK(r.status == 1);
  INFO("output: " << r.output);
  CHECK(r.output.find("sbfdem run: " + message) != std::string::npos);
}

}  // namespace

TEST_CASE("malformed scenes are refused with a message naming the field") {
  check_refused(refused("vertex", [](json& s) { s["grains"][1]["vertices"][2] = {1.0}; }),
                "grains[1].vertices[2]: must be a point [x, y], got an array");
  check_refused(refused("unknown_top",
                        [](json& s) {
                          s["gravty"] = {0, -9.81};
                        }),
                "gravty: unknown field (did you mean 'gravity'?)");
  check_refused(refused("unknown_grain", [](json& s) { s["grains"][0]["colour"] = "red"; }),
                "grains[0].colour: unknown field");
  check_refused(refused("no_density", [](json& s) { s["grains"][0].erase("density"); }), "grains[0].density: missing");
  check_refused(refused("bad_density", [](json& s) { s["grains"][1]["density"] = -1; }),
                "grains[1].density: must be in (0, 1e+08] [kg/m^3], got -1");
  check_refused(refused("velocity", [](json& s) { s["grains"][0]["velocity"] = "fast"; }),
                "grains[0].velocity: must be a point [x, y], got a string");
  check_refused(refused("wall_type",
                        [](json& s) {
                          s["walls"] = {{{"type", "circle"}, {"a", {0, 0}}, {"b", {1, 0}}}};
                        }),
                "walls[0].type: must be one of \"half_plane\", \"segment\", got \"circle\"");
  check_refused(refused("wall_points",
                        [](json& s) {
                          s["walls"] = {{{"type", "segment"}, {"a", {0, -3}}, {"b", {0, -3}}}};
                        }),
                "walls[0].b: must differ from a");
  check_refused(refused("servo",
                        [](json& s) {
                          s["walls"] = {{{"type", "half_plane"},
                                         {"a", {0, -3}},
                                         {"b", {1, -3}},
                                         {"servo", {{"target_stress", 1e5}, {"length", 1}}}}};
                        }),
                "walls[0].servo.gain: missing");
  check_refused(refused("damping",
                        [](json& s) {
                          s["damping"] = {{"model", "rayleigh"}};
                        }),
                "damping.model: must be one of \"none\", \"viscous\", \"local\", got \"rayleigh\"");
  check_refused(refused("restitution", [](json& s) { s["damping"]["restitution"] = 1.5; }),
                "damping.restitution: must be in (0, 1]");
  check_refused(refused("law", [](json& s) { s["contact"]["law"] = "hertz"; }),
                "contact.law: must be one of \"area_penalty\", \"munjiza\", got \"hertz\"");
  check_refused(refused("other_law_field", [](json& s) { s["contact"]["penalty"] = 1e6; }),
                "contact.penalty: unknown field (known: law, area_stiffness, tangential_stiffness");
  check_refused(refused("munjiza_penalty",
                        [](json& s) {
                          s["contact"] = {{"law", "munjiza"}, {"penalty", -1}};
                        }),
                "contact.penalty: must be > 0 [Pa], got -1");
  check_refused(refused("steps_and_duration", [](json& s) { s["steps"] = 10; }),
                "steps: give exactly one of duration (s) and steps");
  check_refused(refused("no_time_step", [](json& s) { s.erase("time_step"); }), "time_step: missing");
  check_refused(refused("no_grains", [](json& s) { s["grains"] = json::array(); }),
                "grains: must hold 1 to 1000000 values, got 0");
}

TEST_CASE("malformed breakage blocks are refused with a message naming the field") {
  const json tensile = {{"type", "tensile"}, {"tensile_strength", 1e6}};
  const auto with = [&](json b) { return [b](json& s) { s["breakage"] = b; }; };
  check_refused(refused("br_not_object", with("rankine")), "breakage: must be an object {...}, got a string");
  check_refused(refused("br_no_criterion", with(json::object())), "breakage.criterion: missing");
  check_refused(
      refused("br_type", with({{"criterion", {{"type", "rankine"}}}})),
      "breakage.criterion.type: must be one of \"tensile\", \"tensile_sampled\", \"mohr_coulomb\", \"hoek_brown\", "
      "\"octahedral_shear\", got \"rankine\"");
  check_refused(refused("br_strength", with({{"criterion", {{"type", "tensile"}}}})),
                "breakage.criterion.tensile_strength: missing");
  check_refused(refused("br_negative", with({{"criterion", {{"type", "octahedral_shear"}, {"shear_strength", -1}}}})),
                "breakage.criterion.shear_strength: must be > 0");
  check_refused(refused("br_foreign_key",
                        with({{"criterion", {{"type", "tensile"}, {"tensile_strength", 1e6}, {"cohesion", 1e6}}}})),
                "breakage.criterion.cohesion: unknown field");
  check_refused(
      refused(
          "br_phi",
          with({{"criterion",
                 {{"type", "mohr_coulomb"}, {"cohesion", 1e6}, {"friction_angle_deg", 95}, {"tensile_cutoff", 1e6}}}})),
      "breakage.criterion.friction_angle_deg: must be in [0, 90) [deg]");
  check_refused(
      refused("br_weibull",
              with({{"criterion", {{"type", "tensile"}, {"tensile_strength", 1e6}, {"weibull", {{"random", true}}}}}})),
      "breakage.criterion.weibull.modulus: missing");
  check_refused(refused("br_rule", with({{"criterion", tensile}, {"split_rule", "zigzag"}})),
                "breakage.split_rule: must be one of \"failure_mode\", \"major_compression\", \"shear_angle\", "
                "\"loaded_contacts\", got \"zigzag\"");
  check_refused(refused("br_fraction", with({{"criterion", tensile}, {"guards", {{"min_area_fraction", 0.7}}}})),
                "breakage.guards.min_area_fraction: must be in [0, 0.5)");
  check_refused(refused("br_interval", with({{"criterion", tensile}, {"check_interval", 0}})),
                "breakage.check_interval: must be an integer in [1, 1e+06], got 0");
  check_refused(refused("br_rule_ts", with({{"criterion", tensile}, {"time_step_rule", "shrink"}})),
                "breakage.time_step_rule: must be one of \"refuse_split\"");
  check_refused(refused("br_plane", with({{"criterion", tensile}, {"material", {{"plane", "3d"}}}})),
                "breakage.material.plane: must be one of \"stress\", \"strain\", got \"3d\"");
  check_refused(refused("br_order", with({{"criterion", tensile}, {"element_order", 11}})),
                "breakage.element_order: must be an integer in [1, 10], got 11");
  check_refused(refused("br_order_resolved", with({{"criterion", tensile}, {"element_order", 2}})),
                "breakage.element_order: not used by discretisation \"resolved\"");
}

TEST_CASE("invalid polygons are refused naming the grain") {
  // A bow tie (self-intersecting) as grain 1, and a non-convex (reflex) quadrilateral as grain 0.
  const cli_result bow = refused("bow_tie", [](json& s) {
    s["grains"][1]["vertices"] = {{0.001, -0.5}, {1.001, 0.5}, {1.001, -0.5}, {0.001, 0.5}};
  });
  check_refused(bow, "grains[1]");
  const cli_result dart = refused("dart", [](json& s) {
    s["grains"][0]["vertices"] = {{-1.0, -0.5}, {-0.5, 0.0}, {-1.0, 0.5}, {-0.1, 0.0}};
  });
  check_refused(dart, "grains[0]");
  CHECK(dart.output.find("vertex") != std::string::npos);  // the validator names the vertex
}

TEST_CASE("a spin whose energy overflows is refused before the run, naming the field") {
  // omega = 1e160 rad/s on grain 1 (I = 1000/6 kg m^2/m): every coordinate finite, the kinetic
  // energy I omega^2 / 2 overflows; beyond the reader's bound of 1e8 rad/s.
  check_refused(refused("spin", [](json& s) { s["grains"][1]["angular_velocity"] = 1e160; }),
                "grains[1].angular_velocity: must be in [-1e+08, 1e+08] [rad/s], got 1e+160");
}

TEST_CASE("a grain or wall faster than 1 % of the smallest grain per step is refused before the run") {
  // two_squares.json: unit squares (equivalent diameter d = 2 / sqrt(pi) = 1.128 m), Δt = 2e-5 s,
  // so the bound max_travel_per_step d / Δt is 0.01 x 1.128 / 2e-5 = 564.2 m/s.
  check_refused(refused("fast_grain",
                        [](json& s) {
                          s["grains"][0]["velocity"] = {1000, 0};
                        }),
                "grains[0].velocity: 1000 m/s travels 0.0177245 of the smallest grain (equivalent diameter 1.12838 m)"
                " per time step (2e-05 s); the bound is 0.01, i.e. at most 564.19 m/s at this time step");
  // The rotation counts: |v| + |ω| r = 0.5 + 1000 x sqrt(0.5) = 707.6 m/s (r: the bounding radius).
  check_refused(refused("fast_spin", [](json& s) { s["grains"][1]["angular_velocity"] = 1000; }),
                "grains[1].velocity: 707.607 m/s travels");
  check_refused(
      refused("fast_wall",
              [](json& s) {
                s["walls"] = {{{"type", "half_plane"}, {"a", {5, 0}}, {"b", {5, 1}}, {"velocity", {-600, 0}}}};
              }),
      "walls[0].velocity: 600 m/s travels");
  // Just below the bound the scene passes the checks (run --check builds it without a step).
  json scene = read_json(scenes() / "two_squares.json");
  scene["grains"][0]["velocity"] = {560, 0};
  const fs::path dir = out_dir("travel_ok");
  fs::create_directories(dir);
  std::ofstream(dir / "scene.json") << scene.dump(1);
  const cli_result ok = cli("run \"" + (dir / "scene.json").string() + "\" --check");
  INFO("output: " << ok.output);
  CHECK(ok.status == 0);
}

TEST_CASE("a run whose state becomes non-finite stops with exit status 1 naming the step, grain and quantity") {
  // No scene the reader accepts overflows, so the state is made to: a unit square flies freely at
  // 0.3125 m/s for 20 steps with a checkpoint at step 10; in the checkpoint its velocity becomes
  // 1e200 m/s (finite, the checksum recomputed), and the resumed run's kinetic energy m v^2 / 2 is
  // infinite at its first output (step 15). The run must stop there, exit 1, write no summary.
  const fs::path dir = out_dir("non_finite");
  fs::create_directories(dir);
  const json scene = {
      {"grains", {{{"vertices", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}}, {"density", 1000}, {"velocity", {0.3125, 0}}}}},
      {"contact", {{"law", "area_penalty"}, {"area_stiffness", 1e6}, {"tangential_stiffness", 1e6}}},
      {"time_step", 1e-3},
      {"steps", 20},
      {"output", {{"every", 5}}}};
  std::ofstream(dir / "scene.json") << scene.dump();
  const std::string run = "run \"" + (dir / "scene.json").string() + "\" --out \"" + (dir / "out").string() + "\"";
  REQUIRE(cli(run + " --checkpoint-every 10").status == 0);
  const fs::path ck = dir / "out" / "checkpoint.sbfck";
  std::string bytes;
  {
    std::ifstream in(ck, std::ios::binary);
    REQUIRE(in.good());
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  REQUIRE(bytes.size() > 8);
  const auto word = [](auto x) {  // little-endian bytes, as io/binary_codec.hpp stores numbers
    std::uint64_t u = 0;
    std::memcpy(&u, &x, 8);
    std::string w(8, '\0');
    for (int k = 0; k < 8; ++k) w[k] = static_cast<char>((u >> (8 * k)) & 0xff);
    return w;
  };
  int replaced = 0;
  for (std::size_t at = bytes.find(word(0.3125)); at != std::string::npos; at = bytes.find(word(0.3125), at + 8)) {
    bytes.replace(at, 8, word(1e200));
    ++replaced;
  }
  REQUIRE(replaced > 0);
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64 of everything before the checksum
  for (std::size_t k = 0; k + 8 < bytes.size(); ++k) h = (h ^ static_cast<unsigned char>(bytes[k])) * 1099511628211ull;
  bytes.replace(bytes.size() - 8, 8, word(h));
  std::ofstream(ck, std::ios::binary) << bytes;
  fs::remove(dir / "out" / "summary.json");
  const cli_result r = cli(run + " --resume \"" + ck.string() + "\"");
  INFO("output: " << r.output);
  CHECK(r.status == 1);
  CHECK(r.output.find("sbfdem run: step 15 (t = 0.015 s): grain 0: kinetic energy is not finite (inf)") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out" / "summary.json"));
}

TEST_CASE("scenes that would blow up are refused before they start") {
  check_refused(refused("time_step", [](json& s) { s["time_step"] = 0.05; }),
                "time_step: time step 0.05 s exceeds the stable limit");
  check_refused(refused("overlap",
                        [](json& s) {
                          s["grains"][1]["vertices"] = {{-0.2, -0.5}, {0.8, -0.5}, {0.8, 0.5}, {-0.2, 0.5}};
                        }),
                "grains[0]: overlaps grains[1] by 19.9 % of the smaller grain's area");
  check_refused(refused("wall_overlap",
                        [](json& s) {
                          s["walls"] = {{{"type", "half_plane"}, {"a", {0, -0.4}}, {"b", {1, -0.4}}}};
                        }),
                "grains[0]: overlaps walls[0] by 10 % of its area");
}

TEST_CASE("files that are not scenes are refused") {
  const fs::path dir = out_dir("not_json");
  fs::create_directories(dir);
  std::ofstream(dir / "scene.json") << "{\"grains\": [";
  check_refused(cli("run \"" + (dir / "scene.json").string() + "\""),
                (dir / "scene.json").string() + ": not valid JSON");
  check_refused(cli("run \"" + (dir / "missing.json").string() + "\""), "cannot read the scene file");
  CHECK(cli("run").status == 2);
  CHECK(cli("run --help").status == 0);
}

TEST_CASE("--threads N: the same state hash on 1 and 2 threads, reported in the summary; bad counts refused") {
  const fs::path scene = scenes() / "settling_box.json";
  std::string hashes[2];
  for (const int n : {1, 2}) {
    const fs::path dir = out_dir("threads_" + std::to_string(n));
    const cli_result r =
        cli("run \"" + scene.string() + "\" --threads " + std::to_string(n) + " --out \"" + dir.string() + "\"");
    INFO(r.output);
    REQUIRE(r.status == 0);
    const json s = read_json(dir / "summary.json");
    const int threads = s.at("threads").get<int>();
    CHECK((threads == n || threads == 1));  // 1: a program built without OpenMP runs on one thread
    hashes[n - 1] = s.at("state_hash").get<std::string>();
  }
  CHECK(hashes[0] == hashes[1]);
  for (const std::string bad : {"0", "-1", "abc", "2x", "99999", ""}) {
    CAPTURE(bad);
    const cli_result r =
        cli("run \"" + scene.string() + "\" --out \"" + out_dir("threads_bad").string() + "\" --threads '" + bad + "'");
    CHECK(r.status != 0);
    CHECK(r.output.find("--threads: expected a positive integer (1..1024), got '" + bad + "'") != std::string::npos);
  }
  const cli_result missing = cli("run \"" + scene.string() + "\" --threads");
  CHECK(missing.status != 0);
  CHECK(missing.output.find("--threads needs a value") != std::string::npos);
}

TEST_CASE("\"body\": \"deformable\": two_squares.json undamped with deformable grains keeps momentum and energy") {
  json scene = read_json(scenes() / "two_squares.json");
  scene["body"] = "deformable";
  // E / (contact stiffness) = 10: the squares ring after the impact; the element's stable step
  // (about 1e-3 s) is far above the scene's 2e-5 s.
  scene["deformable"] = {{"youngs_modulus", 1e7}, {"poisson_ratio", 0.25}};
  // No contact dashpot: it acts on the rigid velocities only (docs/method.md §5.4), and with the
  // scene's restitution 0.5 the balance is off by 2.2 % of the energies (measured).
  scene["damping"] = {{"model", "none"}};
  const json s = read_json(run_scene(scene, "deformable_squares") / "summary.json");
  json rigid_scene = read_json(scenes() / "two_squares.json");
  rigid_scene["damping"] = {{"model", "none"}};
  const json rigid = read_json(run_scene(rigid_scene, "rigid_squares") / "summary.json");
  CHECK(rigid.count("deformation") == 0);  // a rigid scene's summary is as before
  REQUIRE(s.count("deformation") == 1);
  const json& d = s["deformation"];
  const double k0 = s["energy_initial"]["kinetic_translational"];
  // The impact leaves the squares vibrating: part of the kinetic energy stays in the deformation.
  CHECK(d["strain_energy"].get<double>() + d["kinetic_energy"].get<double>() > 1e-4 * k0);
  CHECK(std::abs(d["energy_balance"]["relative_error"].get<double>()) < 1e-7);  // measured 4.3e-8
  // Without the deformation energy the host's own balance misses it (measured 2.3e-4 of the energies).
  CHECK(std::abs(s["energy_balance"]["relative_error"].get<double>()) > 1e-4);
  CHECK(std::abs(s["linear_momentum"][0].get<double>()) < 1e-12 * 500);
  CHECK(s["state_hash"] != rigid["state_hash"]);
  // The deformable parameters are checked, naming the field; a kind that does not exist is refused.
  check_refused(refused("deformable_damping",
                        [](json& x) {
                          x["body"] = "deformable";
                          x["deformable"] = {{"damping_mass", -1}};
                        }),
                "deformable.damping_mass: must be in [0, 1e+12] [1/s], got -1");
  check_refused(refused("deformable_order",
                        [](json& x) {
                          x["deformable"] = {{"element_order", 11}};
                        }),
                "deformable.element_order: must be an integer in [1, 10], got 11");
  check_refused(refused("body_kind", [](json& x) { x["body"] = "elastic"; }),
                "body: must be one of \"rigid\", \"deformable\", got \"elastic\"");
}
