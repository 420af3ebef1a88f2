#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"

namespace fs = std::filesystem;

TEST_CASE("sbfdem crush breaks one grain and reports its breakage load and fragments") {
  const scratch_dir tmp("test_cli_crush");
  const fs::path& d = tmp.path();
  std::ofstream(d / "c.json") << R"({"crush": {"target_displacement": 0.12, "plots": false, "vtk_frames": 2}})";
  const cli_result o = cli("crush " + (d / "c.json").string() + " --out " + (d / "out").string());
  INFO(o.output);
  REQUIRE(o.status == 0);
  CHECK(o.output.find("breakage load = ") != std::string::npos);
  CHECK(o.output.find("the grain did not break") == std::string::npos);
  for (const char* f : {"force_displacement.csv", "fragment_psd.csv", "crush.pvd", "summary.json"}) {
    CHECK_MESSAGE(fs::exists(d / "out" / f), f);
  }
  // The breakage counts: every criterion hit split (none refused), one more piece per split.
  std::ifstream in(d / "out" / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& b = j.at("breakage");
  CHECK(b.at("splits").get<int>() == j.at("breakage_events").get<int>());
  CHECK(b.at("criterion_hits").get<int>() == b.at("splits").get<int>() + b.at("refused").get<int>());
  CHECK(b.at("refused").get<int>() == 0);
  CHECK(b.at("elements_not_built").get<int>() == 0);
  CHECK(j.at("fragments").get<int>() == b.at("splits").get<int>() + 1);
  CHECK(o.output.find("criterion hits") != std::string::npos);
  std::ofstream(d / "bad.json") << R"({"crush": {"vertices": [[0, 0], [1]]}})";
  const cli_result bad = cli("crush " + (d / "bad.json").string() + " --out " + (d / "never").string());
  CHECK(bad.status == 1);
  CHECK(bad.output.find("crush.vertices[1]: must be a point [x, y], got an array") != std::string::npos);
  std::ofstream(d / "bad2.json") << R"({"crush": {"platen_speed": 0}})";
  CHECK(
      cli("crush " + (d / "bad2.json").string()).output.find("crush.platen_speed: must be in (0, 1000] [m/s], got 0") !=
      std::string::npos);
}
