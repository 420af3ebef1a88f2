#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"
#include "sanitizer.hpp"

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

TEST_CASE("a platen too fast for the time step is refused before the run, naming the field and the bound") {
  // 300 and 1000 m/s move the platen 12 % and 39 % of the smallest piece (a fragment of size_cut)
  // per time step: a fragment is pressed wholly into the platen within a few steps. Refused by
  // --check with the speed the bound allows; a test at just below that speed runs to its end.
  const scratch_dir tmp("test_cli_crush_fast");
  const fs::path& d = tmp.path();
  double allowed = 0;
  for (const char* speed : {"300", "1000"}) {
    std::ofstream(d / "fast.json") << R"({"crush": {"sides": 8, "vtk_frames": 1, "plots": false, "platen_speed": )"
                                   << speed << "}}";
    const cli_result r = cli("crush " + (d / "fast.json").string() + " --check");
    INFO(r.output);
    CHECK(r.status == 1);
    CHECK(r.output.find(std::string("sbfdem crush: crush.platen_speed: ") + speed + " m/s moves the platen ") !=
          std::string::npos);
    CHECK(r.output.find(" of the smallest piece (d_eq 0.001 m) per time step; the bound is 0.01 (at most ") !=
          std::string::npos);
    const std::size_t at = r.output.find("(at most ");
    REQUIRE(at != std::string::npos);
    allowed = std::stod(r.output.substr(at + 9));
  }
  CHECK(allowed > 1);  // the bound leaves a fast test possible (the default platen: 0.01 m/s)
  // Under the sanitizers to 5 % of the height instead of 30 % (the grain breaks before 4 %).
  std::ofstream(d / "fastest.json") << R"({"crush": {"sides": 8, "vtk_frames": 1, "plots": false, "platen_speed": )"
                                    << 0.99 * allowed << R"(, "target_displacement": )"
                                    << (sbfdem_test::sanitized ? 0.05 : 0.3) << "}}";
  const cli_result ok = cli("crush " + (d / "fastest.json").string() + " --quiet --out " + (d / "out").string());
  INFO(ok.output);
  CHECK(ok.status == 0);
  CHECK(ok.output.find("breakage load = ") != std::string::npos);
  // A platen so slow that the test would take more than 1e9 steps is refused too (a hang otherwise).
  std::ofstream(d / "slow.json") << R"({"crush": {"platen_speed": 1e-300}})";
  const cli_result slow = cli("crush " + (d / "slow.json").string() + " --check");
  CHECK(slow.status == 1);
  CHECK(slow.output.find("crush.platen_speed: 1e-300 m/s takes ") != std::string::npos);
  CHECK(slow.output.find(" time steps to the target displacement; the bound is 1e+09") != std::string::npos);
}
