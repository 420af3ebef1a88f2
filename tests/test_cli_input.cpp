// The input side of the `sbfdem` program: one test per class of input the fuzzer found mishandled
// (each refused before anything runs, with the dotted field and the reason), the parsing limits,
// --check, --print-default-config read back into every field, and the README's tables of fields
// equal to what --print-fields generates from the parameter descriptions.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>

#include "../examples/sbfdem/json_reader.hpp"
#include "cli_runner.hpp"
#include "sbfdem/core/described_values.hpp"
#include "sbfdem/experiments/biaxial_params.hpp"
#include "sbfdem/experiments/crush_params.hpp"

namespace fs = std::filesystem;
namespace ex = sbfdem::experiments;

namespace {

const fs::path source_root = fs::path(__FILE__).parent_path().parent_path();

fs::path scratch() {
  const fs::path d = fs::current_path() / "cli_input_io";
  fs::create_directories(d);
  return d;
}

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return "\"" + p.string() + "\"";
}

// `sbfdem <command> FILE --check` (element: the file on standard input) must fail with exit 1
// and one line containing `message`.
void refused(const std::string& command, const std::string& input, const std::string& message) {
  const std::string file = write(command + "_input.json", input);
  const cli_result r = cli(command == "element" ? "element --check < " + file : command + " " + file + " --check");
  CAPTURE(input.substr(0, 200));
  CAPTURE(r.output);
  CHECK(r.status == 1);
  CHECK(r.output.find(message) != std::string::npos);
  CHECK(r.output.find('\n') == r.output.size() - 1);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  REQUIRE_MESSAGE(in.good(), p.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A valid scene (the README's two squares) with `change` applied.
std::string scene_with(const std::function<void(nlohmann::json&)>& change) {
  nlohmann::json s = nlohmann::json::parse(read_text(source_root / "examples" / "scenes" / "two_squares.json"));
  change(s);
  return s.dump();
}

const std::string triangle = R"("polygon": [[0,0],[1,0],[0,1]])";
const std::string material = R"("material": {"E": 1, "nu": 0.25, "density": 1, "plane": "stress"})";

// Sets every described value to something other than its default (numbers to 7, flags flipped,
// lists emptied, choices to another name), so reading a file back must restore every field.
class scrambler {
 public:
  template <class T>
  void field(const char*, T& value, const sbfdem::field_info&) {
    if constexpr (std::is_same_v<T, bool>) {
      value = !value;
    } else if constexpr (std::is_arithmetic_v<T>) {
      value = T(7);
    } else if constexpr (std::is_same_v<T, sbfdem::vec2>) {
      value = sbfdem::vec2(7, 7);
    } else {
      value.clear();
    }
  }
  template <class E>
  void choice(const char*, E& value, const sbfdem::choice_list<E>& names, const char*) {
    value = names.front().second == value ? names.back().second : names.front().second;
  }
  template <class Sub>
  void object(const char*, Sub& sub) {
    describe(*this, sub);
  }
};

// The `section` of `sbfdem <command> --print-default-config`, read into a scrambled Params.
template <class Params>
Params read_printed_default(const std::string& command, const std::string& section) {
  const cli_result r = cli(command + " --print-default-config");
  REQUIRE(r.status == 0);
  const nlohmann::json printed = nlohmann::json::parse(r.output);
  Params p{};
  scrambler s;
  describe(s, p);
  sbfdem::cli::read_described(printed.at(section).dump(), "printed", p);
  return p;
}

// The README's table between the markers of `command`.
std::string readme_table(const std::string& command) {
  const std::string readme = read_text(source_root / "README.md");
  const std::string begin =
      "<!-- fields of sbfdem " + command + " (generated: sbfdem " + command + " --print-fields) -->\n";
  const std::size_t a = readme.find(begin);
  REQUIRE_MESSAGE(a != std::string::npos, begin);
  const std::size_t b = readme.find("<!-- end of fields -->", a);
  REQUIRE(b != std::string::npos);
  return readme.substr(a + begin.size(), b - a - begin.size());
}

}  // namespace

TEST_CASE("deep nesting where a value is expected is refused at the depth limit, naming the field") {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  refused("element", "{" + triangle + R"(, "material": {"E": )" + deep + R"(, "nu": 0.25, "density": 1}})",
          "sbfdem element: material.E[0]");
  refused("element", "{" + triangle + R"(, "material": {"E": )" + deep + R"(, "nu": 0.25, "density": 1}})",
          "nested deeper than 32 levels of arrays and objects (the input limit)");
  refused("element", R"({"a": )" + deep + R"(, "b": 0})", "a[0][0]");
  refused("run", R"({"grains": )" + deep + "}", "grains[0][0]");
  refused("biaxial", R"({"biaxial": )" + deep + "}", "biaxial[0]");
  refused("crush", R"({"crush": {"vertices": )" + deep + "}}", "crush.vertices[0]");
}

TEST_CASE("integers that do not fit are refused, never wrapped") {
  refused("element", "{" + triangle + ", " + material + R"(, "elements_per_edge": 4294967297})",
          "elements_per_edge: must be an integer in [1, 64], got 4294967297");
  refused("element", "{" + triangle + ", " + material + R"(, "order": 2.5})", "order: must be an integer, got 2.5");
  refused("biaxial", R"({"biaxial": {"specimen": {"max_passes": 4294967297}}})",
          "biaxial.specimen.max_passes: must be an integer in [0, 1000], got 4294967297");
  refused("biaxial", R"({"breakage": {"seed": -1}})",
          "breakage.seed: must be an integer in [0, 18446744073709551615], got -1");
  refused("run", scene_with([](nlohmann::json& s) { s["grains"][0]["material"] = 4294967297ULL; }),
          "grains[0].material: must be an integer in [0, 1e+06], got 4294967297");
  refused("run", scene_with([](nlohmann::json& s) { s.erase("duration"), s["steps"] = 1e5; }),
          "steps: must be an integer in [1, 1e+09], got 100000");
}

TEST_CASE("magnitudes that overflow in a check or the first step are refused with the field") {
  std::string forces = R"("forces": [1e308)";
  for (int i = 1; i < 6; ++i) forces += ", 0";
  refused("element", "{" + triangle + ", " + material + ", " + forces + "]}",
          "forces[0]: must be in [-1e+30, 1e+30] [N/m], got 1e+308");
  refused("run", scene_with([](nlohmann::json& s) { s["grains"][1]["angular_velocity"] = 1e308; }),
          "grains[1].angular_velocity: must be in [-1e+08, 1e+08] [rad/s], got 1e+308");
  refused("run", scene_with([](nlohmann::json& s) {
            s["grains"][0]["velocity"] = {1e308, 0};
          }),
          "grains[0].velocity[0]: must be in [-1e+06, 1e+06] [m/s], got 1e+308");
  refused("crush", R"({"crush": {"contact": {"law": {"area_stiffness": 1e308}}}})",
          "crush.contact.law.area_stiffness: must be <= 1e+20 [N/m^4] (the first step's forces would overflow), got "
          "1e+308");
  refused("element", "{" + triangle + R"(, "material": {"E": 1e400, "nu": 0, "density": 1}})",
          "material.E: the number 1e400 is out of the range of a double");
}

TEST_CASE("unbounded counts are refused before anything runs, with the bound") {
  refused("crush", R"({"crush": {"sides": 2147483647}})",
          "crush.sides: must be an integer in [3, 256], got 2147483647");
  refused("biaxial", R"({"biaxial": {"output": {"sieves": 2147483648}}})",
          "biaxial.output.sieves: must be an integer in [2, 1000], got 2147483648");
  refused("biaxial", R"({"biaxial": {"output": {"vtk_frames": 100000}}})",
          "biaxial.output.vtk_frames: must be an integer in [0, 10000], got 100000");
  refused("element", "{" + triangle + ", " + material + R"(, "elements_per_edge": 64, "order": 10})",
          "elements_per_edge: the element would have 3840 degrees of freedom (2 x 3 edges x 64 elements x order 10); "
          "the bound is 256");
  refused("biaxial", R"({"biaxial": {"specimen": {"width": 900, "height": 900}}})",
          "biaxial.specimen: width x height / d_min^2 = 8.1e+09 grains at most; the bound is 1e6");
}

TEST_CASE("a density that makes a grain's mass or inertia underflow is refused before the run, naming it") {
  refused("biaxial", R"({"biaxial": {"density": 5e-324}})",
          "biaxial.density: with grains of 0.01 m the rotational inertia");
  refused("crush", R"({"crush": {"density": 1e-300}})", "crush.density: with a grain of 0.02 m the rotational inertia");
  refused("run", scene_with([](nlohmann::json& s) { s["grains"][0]["density"] = 1e-300; }),
          "grains[0].density: with this grain's area the mass");
  refused("element", "{" + triangle + R"(, "material": {"E": 1, "nu": 0, "density": 1e-300}})",
          "material.density: the mass density x area = 5e-301 underflows");
}

TEST_CASE("the crushing configuration is validated as the biaxial one is") {
  refused("crush", R"({"crush": {"contact": {"damping": {"coefficient": -5}}}})",
          "crush.contact.damping.coefficient: must be in [0, 1), got -5");
  refused("crush", R"({"crush": {"contact": {"friction": {"friction_coefficient": -1}}}})",
          "crush.contact.friction.friction_coefficient: must be >= 0, got -1");
  refused("crush", R"({"crush": {"contact": {"friction": {"tangential_stiffness": -1}}}})",
          "crush.contact.friction.tangential_stiffness: must be >= 0 [N/m^2], got -1");
}

TEST_CASE("every refusal names the field and the reason") {
  refused("element", "{" + triangle + R"(, "material": {"E": -1, "nu": 0, "density": 1}})",
          "material.E: must be in [1e-06, 1e+15] [Pa], got -1");
  refused("element", "{" + triangle + R"(, "material": {"E": 5e-324, "nu": 0, "density": 1}})",
          "material.E: must be in [1e-06, 1e+15] [Pa], got 4.94066e-324");
  refused("element",
          "{" + triangle + ", " + material + R"(, "displacements": [0,0,0,0,0,0], "points": [[0.2,0.2],[5,5]]})",
          "points[1]: S-element: the point (5, 5) lies outside the element");
}

TEST_CASE("unknown fields are refused with the nearest known name, ranges with the dotted name") {
  refused("biaxial", R"({"biaxial": {"confining_stres": 1e5}})",
          "biaxial.confining_stres: unknown field (did you mean 'confining_stress'?)");
  refused("crush", R"({"crush": {"zzz": 1}})", "crush.zzz: unknown field (known: sides, diameter, vertices,");
  refused("biaxial", R"({"breakage": {"tensile_strength": -1}})",
          "breakage.tensile_strength: must be in (0, 1e+12] [Pa], got -1");
  refused("crush", R"({"breakage": {"poisson_ratio": 0.5}})", "breakage.poisson_ratio: must be in (-1, 0.5), got 0.5");
  refused("element", "{" + triangle + R"(, "material": {"E": 1, "nu": 0, "density": 1, "plane": "shell"}})",
          "material.plane: must be one of \"stress\", \"strain\", got \"shell\"");
}

TEST_CASE("duplicate keys and input that is not strict JSON are refused") {
  refused("crush", R"({"crush": {"sides": 5, "sides": 6}})", "crush.sides: duplicate key");
  refused("element", "{" + triangle + ", " + material + ", " + material + "}", "material: duplicate key");
  refused("run", scene_with([](nlohmann::json&) {}).insert(1, R"("time_step": 1, )"), "time_step: duplicate key");
  refused("crush", R"({"crush": {"sides": 5,}})", "not valid JSON at byte");
  refused("crush", R"({"crush": {"sides": 5 /* five */}})", "not valid JSON at byte");
  refused("crush", R"({"crush": {"sides": NaN}})", "not valid JSON at byte");
}

TEST_CASE("an input larger than the limit is refused without being parsed") {
  refused("crush", "[" + std::string(17 << 20, ' ') + "]", "more than the input limit of 16777216 bytes");
  // The element's input on standard input: read no further than the limit.
  refused("element", "[" + std::string(17 << 20, ' ') + "]",
          "standard input: more than the input limit of 16777216 bytes");
}

TEST_CASE("--check reads and checks the whole input, prints ok and runs nothing") {
  for (const char* scene : {"two_squares", "settling_box", "servo_column", "brazilian_disc"}) {
    CAPTURE(scene);
    const cli_result r =
        cli("run \"" + (source_root / "examples" / "scenes" / (std::string(scene) + ".json")).string() + "\" --check");
    CHECK(r.status == 0);
    CHECK(r.output == "ok\n");
  }
  for (const char* command : {"biaxial", "crush"}) {
    CAPTURE(command);
    const cli_result r = cli(std::string(command) + " --check");
    CHECK(r.status == 0);
    CHECK(r.output == "ok\n");
  }
  CHECK(cli("element --check < " + write("element_ok.json", "{" + triangle + ", " + material + "}")).output == "ok\n");
  // A scene whose time step the geometry makes unstable is refused by --check (the library's
  // critical step), before the first step.
  refused("run", scene_with([](nlohmann::json& s) { s["time_step"] = 1.0; }), "time_step");
}

TEST_CASE("--print-default-config prints every field: read back, it gives the library's defaults") {
  // biaxial_params{} is the test `sbfdem biaxial` runs: every field of the printed default, read
  // into a struct whose every value differs, gives biaxial_params{} again.
  CHECK(sbfdem::described_values(read_printed_default<ex::biaxial_params>("biaxial", "biaxial")) ==
        sbfdem::described_values(ex::biaxial_params{}));
  CHECK(sbfdem::described_values(read_printed_default<ex::crush_params>("crush", "crush")) ==
        sbfdem::described_values(ex::crush_params{}));
  ex::biaxial_params p = ex::biaxial_params{};
  CHECK(p.specimen.width == 0.25);
  CHECK(p.specimen.height == 0.5);
  CHECK(p.specimen.initial_porosity == 0.3);
  CHECK(p.consolidation.max_wall_speed == 1.0);
  // And each printed default passes its own check.
  for (const char* command : {"run", "biaxial", "crush", "element"}) {
    CAPTURE(command);
    const std::string file =
        write(std::string(command) + "_default.json", cli(std::string(command) + " --print-default-config").output);
    const cli_result r = cli(std::string(command) == "element" ? "element --check < " + file
                                                               : std::string(command) + " " + file + " --check");
    CHECK(r.output == "ok\n");
  }
}

TEST_CASE("the README's tables of fields are those --print-fields generates") {
  for (const char* command : {"run", "biaxial", "crush", "element"}) {
    CAPTURE(command);
    const cli_result r = run_sbfdem(std::string(command) + " --print-fields");
    REQUIRE(r.status == 0);
    CHECK(readme_table(command) == r.output);
  }
}

TEST_CASE("a bad polygon is reported as the root cause, before what its size does to the mass") {
  // A polygon of size 1e-300 with a density of 1e-300: its area underflows, and so would
  // density x area; the polygon is the cause, so the polygon's diagnosis comes first.
  refused("element", R"({"polygon": [[0,0],[1e-300,0],[0,1e-300]], "material": {"E": 1, "nu": 0, "density": 1e-300}})",
          "polygon: the polygon is too small");
  refused("run", scene_with([](nlohmann::json& s) {
            s["grains"][0]["vertices"] = {{0, 0}, {1e-300, 0}, {0, 1e-300}};
            s["grains"][0]["density"] = 1e-300;
          }),
          "grains[0]: the polygon is too small");
}

TEST_CASE("the rules between a scene's fields are checked before anything runs") {
  refused("run", scene_with([](nlohmann::json& s) { s["duration"] = 1e300; }),
          "duration: 1e+300 s at the time step 2e-05 s is 5e+304 steps; the bound is 1e+09");
  refused("run", scene_with([](nlohmann::json& s) { s["damping"]["coefficient"] = 0.5; }),
          "damping.coefficient: only used by model \"local\"");
  refused("run", scene_with([](nlohmann::json& s) {
            s["damping"] = {{"model", "local"}};
          }),
          "damping.coefficient: missing (model \"local\" needs alpha in [0, 1))");
  refused("run", scene_with([](nlohmann::json& s) { s["output"]["interval"] = 0.01; }),
          "output.interval: give either every (steps) or interval (s), not both");
  refused("run", scene_with([](nlohmann::json& s) {
            s["walls"] = {{{"type", "segment"},
                           {"a", {0, -3}},
                           {"b", {1, -3}},
                           {"velocity", {0, 1}},
                           {"servo", {{"target_stress", 1e5}, {"gain", 1e-7}, {"length", 1}}}}};
          }),
          "walls[0].servo: a wall has either velocity or servo, not both");
  refused("run", scene_with([](nlohmann::json& s) {
            s["breakage"] = {{"criterion", {{"type", "tensile"}, {"tensile_strength", 1e6}}},
                             {"discretisation", "corner_graded"},
                             {"elements_per_edge", 4}};
          }),
          "breakage.elements_per_edge: only used by discretisation \"uniform\"");
  refused("run", scene_with([](nlohmann::json& s) { s["time_step"] = "fast"; }),
          "time_step: must be a number [s] or \"auto\", got \"fast\"");
}

TEST_CASE("a scene's magnitudes that would overflow in the first step are refused with the field") {
  refused("run", scene_with([](nlohmann::json& s) { s["contact"]["area_stiffness"] = 1e300; }),
          "contact.area_stiffness: must be <= 1e+20 [N/m^4] (the first step's forces would overflow), got 1e+300");
  refused("run", scene_with([](nlohmann::json& s) { s["grains"][0]["density"] = 1e300; }),
          "grains[0].density: must be in (0, 1e+08] [kg/m^3], got 1e+300");
  refused("run", scene_with([](nlohmann::json& s) {
            s["walls"] = {{{"type", "half_plane"}, {"a", {-1e300, -3}}, {"b", {1, -3}}}};
          }),
          "walls[0].a[0]: must be in [-1e+10, 1e+10] [m], got -1e+300");
  refused("run", scene_with([](nlohmann::json& s) {
            s["gravity"] = {0, -1e300};
          }),
          "gravity[1]: must be in [-1e+06, 1e+06] [m/s^2], got -1e+300");
}

TEST_CASE("a refused input leaves nothing behind: no output directory is made") {
  for (const char* command : {"run", "biaxial", "crush"}) {
    CAPTURE(command);
    const std::string input = std::string(command) == "run"
                                  ? scene_with([](nlohmann::json& s) { s["duration"] = 1e300; })
                                  : std::string(R"({")") + command + R"(": {"density": -1}})";
    const std::string file = write(std::string(command) + "_refused.json", input);
    const fs::path out = scratch() / (std::string(command) + "_refused_out");
    fs::remove_all(out);
    const cli_result r = cli(std::string(command) + " " + file + " --out \"" + out.string() + "\"");
    CAPTURE(r.output);
    CHECK(r.status == 1);
    CHECK(!fs::exists(out));
  }
}

TEST_CASE("a parametric study whose two tests would share an output directory is refused before it runs") {
  // Both 100 kPa and 100.04 kPa would write into sigma3_100kPa/: the second would overwrite the first.
  refused("biaxial", R"({"confining_stresses": [1e5, 1.0004e5]})",
          "confining_stresses[1]: 100040 Pa would write into sigma3_100kPa/ as confining_stresses[0] does");
}
