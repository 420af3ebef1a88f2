// Bitwise regression: the example scenes, a short biaxial test with breakage (2 splits) and a short
// single-grain crushing run end in the state hashes recorded in tests/regression/state_hashes.json.
// The hash covers every grain's id, position, velocity, angle and angular velocity, every wall and
// the time, so any change of behaviour (a force, an order of summation, a split) changes it.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"
#include "sanitizer.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const fs::path source_root = fs::path(__FILE__).parent_path().parent_path();

json read_json(const fs::path& p) {
  std::ifstream in(p);
  REQUIRE_MESSAGE(in.good(), p.string());
  return json::parse(in);
}

const json& recorded() {
  static const json h = read_json(source_root / "tests" / "regression" / "state_hashes.json");
  return h;
}

// Runs `sbfdem <command> <input> --out <dir>` and returns the state hash of its summary.json.
std::string final_hash(const std::string& command, const fs::path& input, const std::string& name) {
  const scratch_dir tmp("test_cli_regression_" + name);
  const fs::path out = tmp.path() / "out";
  const std::string quiet = command == "run" ? "" : " --quiet";
  const cli_result r = cli(command + " \"" + input.string() + "\" --out \"" + out.string() + "\"" + quiet);
  INFO(r.output);
  REQUIRE(r.status == 0);
  return read_json(out / "summary.json").at("state_hash").get<std::string>();
}

}  // namespace

TEST_CASE("the example scenes end in their recorded state hashes") {
  for (const auto& item : recorded().at("scenes").items()) {
    const std::string scene = item.key();  // not a structured binding: CAPTURE's lambda captures it
    CAPTURE(scene);
    CHECK(final_hash("run", source_root / "examples" / "scenes" / (scene + ".json"), scene) ==
          item.value().get<std::string>());
  }
}

// Under the sanitizers (tests/sanitizer.hpp) this run is skipped: with the resolved S-elements it
// costs 8.6 s of CPU in Release, minutes there; its hash is asserted by the Release build.
TEST_CASE("a short biaxial test with breakage ends in its recorded state hash" *
          doctest::skip(sbfdem_test::sanitized)) {
  CHECK(final_hash("biaxial", source_root / "tests" / "regression" / "biaxial_short.json", "biaxial") ==
        recorded().at("biaxial_short").get<std::string>());
}

// Skipped under the sanitizers too: 270 318 steps with the resolved S-element (1.5 s of CPU in
// Release, about a minute there); the crushing code runs there in cli_crush and cli_checkpoint.
TEST_CASE("a short single-grain crushing run ends in its recorded state hash" * doctest::skip(sbfdem_test::sanitized)) {
  CHECK(final_hash("crush", source_root / "tests" / "regression" / "crush_short.json", "crush") ==
        recorded().at("crush_short").get<std::string>());
}
