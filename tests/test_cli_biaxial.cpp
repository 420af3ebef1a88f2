#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"
#include "sanitizer.hpp"

namespace fs = std::filesystem;

namespace {

std::string write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}
}  // namespace

TEST_CASE("sbfdem biaxial runs a tiny configuration and lists what it wrote") {
  const scratch_dir tmp("test_cli_biaxial_run");
  const fs::path& d = tmp.path();
  // Under the sanitizer (tests/sanitizer.hpp) one linear element per edge: the resolved default
  // made this file take 48 s there; the output, not the stress, is under test.
  const std::string elements = sbfdem_test::sanitized ? R"(, "discretisation": "uniform")" : "";
  const std::string cfg = write(d / "tiny.json", R"({
    "biaxial": {"specimen": {"width": 0.12, "height": 0.12, "seed": 2},
                "strain_rate": 4.0, "target_axial_strain": 0.02,
                "output": {"vtk_frames": 2, "plots": false, "psd_strains": [0.0, 0.02]}},
    "breakage": {"check_interval": 50)" + elements + R"(}
  })");
  const cli_result o = cli("biaxial " + cfg + " --out " + (d / "out").string());
  INFO(o.output);
  REQUIRE(o.status == 0);
  CHECK(o.output.find("peak q = ") != std::string::npos);
  CHECK(o.output.find("breakage events = ") != std::string::npos);
  CHECK(o.output.find("wrote:") != std::string::npos);
  for (const char* f :
       {"series.csv", "psd.csv", "biaxial.pvd", "frames/frame_0000.vtp", "config.json", "summary.json"}) {
    CHECK_MESSAGE(fs::exists(d / "out" / f), f);
  }
  // The breakage counts: splits are the breakage events, hits = splits + refusals.
  std::ifstream in(d / "out" / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& b = j.at("breakage");
  CHECK(b.at("splits").get<int>() == j.at("breakage_events").get<int>());
  CHECK(b.at("criterion_hits").get<int>() == b.at("splits").get<int>() + b.at("refused").get<int>());
  CHECK(j.at("grains_final").get<int>() == j.at("grains_initial").get<int>() + b.at("splits").get<int>());
  for (const char* k :
       {"below_comminution_limit", "misses", "sliver", "sharp_angle", "short_edge", "no_cut", "time_step"}) {
    CHECK_MESSAGE(b.at("refused_by_reason").contains(k), k);
  }
  CHECK(o.output.find("criterion hits") != std::string::npos);
}

TEST_CASE("sbfdem biaxial --print-default-config prints the embedded defaults") {
  const cli_result o = cli("biaxial --print-default-config");
  CHECK(o.status == 0);
  CHECK(o.output.rfind("{", 0) == 0);
  for (const char* k :
       {"\"specimen\"", "\"biaxial\"", "\"breakage\"", "\"confining_stress\": 500000.0", "\"width\": 0.25"}) {
    CHECK_MESSAGE(o.output.find(k) != std::string::npos, k);
  }
}

TEST_CASE("each class of bad biaxial configuration is refused with its message") {
  const scratch_dir tmp("test_cli_biaxial_bad");
  const fs::path& d = tmp.path();
  const struct {
    const char* json;
    const char* message;
  } cases[] = {
      {R"({"biaxial": {"strain_rat": 1}})", "biaxial.strain_rat: unknown field (did you mean 'strain_rate'?)"},
      {R"({"biaxial": {"strain_rate": "fast"}})", "biaxial.strain_rate: must be a number, got a string"},
      {R"({"biaxial": {"strain_rate": -1}})", "biaxial.strain_rate: must be in (0, 1000] [1/s], got -1"},
      {R"({"biaxial": {"specimen": {"tessellation": "hex"}}})",
       "biaxial.specimen.tessellation: must be one of \"laguerre\", \"voronoi\", got \"hex\""},
      {R"({"biaxial": {"specimen": {"target": {"sizes": [0.02, 0.01]}}}})", "specimen.target point 1"},
      {R"({"breakage": {"cohesion": 0}})", "breakage.cohesion: must be in (0, 1e+12] [Pa], got 0"},
      {R"({"biaxial": {"output": {"vtk_frames": -2}}})",
       "biaxial.output.vtk_frames: must be an integer in [0, 10000], got -2"},
      {R"({"biaxial": )", "not valid JSON at byte 13"},
      // Walls too fast for the time step of the smallest piece, a shearing too slow to end.
      {R"({"biaxial": {"strain_rate": 1000}})",
       "biaxial.strain_rate: 1000 /s lets the side walls move at 12500 m/s (25 x strain_rate x height), "},
      {R"({"biaxial": {"consolidation": {"max_wall_speed": 1000}}})",
       "biaxial.consolidation.max_wall_speed: 1000 m/s moves a wall "},
      {R"({"biaxial": {"strain_rate": 1e-300}})", "biaxial.strain_rate: 1e-300 /s takes at least "},
      // The body model and the deformable grains' parameters.
      {R"({"biaxial": {"body": "elastic"}})",
       "biaxial.body: must be one of \"rigid\", \"deformable\", got \"elastic\""},
      {R"({"biaxial": {"body": "deformable", "deformable": {"damping_stiffness": -1}}})",
       "biaxial.deformable.damping_stiffness: must be in [0, 1] [s], got -1"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const std::string cfg = write(d / ("bad" + std::to_string(k++) + ".json"), c.json);
    const cli_result o = cli("biaxial " + cfg + " --out " + (d / "never").string());
    INFO(c.json, " -> ", o.output);
    CHECK(o.status == 1);
    CHECK(o.output.find(c.message) != std::string::npos);
  }
  CHECK(cli("biaxial " + (d / "missing.json").string()).output.find("cannot read the configuration file") !=
        std::string::npos);
  CHECK(cli("biaxial --bogus").status == 1);
  CHECK_FALSE(fs::exists(d / "never"));  // nothing is written for a refused configuration
}

// The configurations shipped with the benchmarks are inputs users copy: each must pass the program's
// own checks (two of them were refused by the travel bound for a session before anyone ran them).
TEST_CASE("every biaxial configuration shipped in benchmarks/ passes --check") {
  const fs::path benchmarks = fs::path(__FILE__).parent_path().parent_path() / "benchmarks";
  int checked = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(benchmarks)) {
    if (e.path().extension() != ".json") continue;
    std::ifstream in(e.path());
    if (!nlohmann::json::parse(in).contains("biaxial")) continue;
    const cli_result o = cli("biaxial " + e.path().string() + " --check");
    INFO(e.path().filename().string() << ": " << o.output);
    CHECK(o.status == 0);
    ++checked;
  }
  CHECK(checked >= 5);
}
