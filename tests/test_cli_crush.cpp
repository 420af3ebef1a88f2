#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {
struct outcome {
  int code = -1;
  std::string out;
};

outcome sbfdem(const std::string& args) {
  outcome o;
  FILE* f = popen((std::string(SBFDEM_CLI_PATH) + " " + args + " 2>&1").c_str(), "r");
  REQUIRE(f);
  char buf[512];
  while (std::fgets(buf, sizeof buf, f)) o.out += buf;
  const int st = pclose(f);
  o.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return o;
}
}  // namespace

TEST_CASE("sbfdem crush breaks one grain and reports its breakage load and fragments") {
  const fs::path d = fs::temp_directory_path() / "sbfdem_test_cli_crush";
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "c.json") << R"({"crush": {"target_displacement": 0.12, "plots": false, "vtk_frames": 2}})";
  const outcome o = sbfdem("crush " + (d / "c.json").string() + " --out " + (d / "out").string());
  INFO(o.out);
  REQUIRE(o.code == 0);
  CHECK(o.out.find("breakage load = ") != std::string::npos);
  CHECK(o.out.find("the grain did not break") == std::string::npos);
  for (const char* f : {"force_displacement.csv", "fragment_psd.csv", "crush.pvd", "summary.json"}) {
    CHECK_MESSAGE(fs::exists(d / "out" / f), f);
  }
  std::ofstream(d / "bad.json") << R"({"crush": {"vertices": [[0, 0], [1]]}})";
  const outcome bad = sbfdem("crush " + (d / "bad.json").string() + " --out " + (d / "never").string());
  CHECK(bad.code == 1);
  CHECK(bad.out.find("field 'crush.vertices[1]' must be [x, y]") != std::string::npos);
  std::ofstream(d / "bad2.json") << R"({"crush": {"platen_speed": 0}})";
  CHECK(sbfdem("crush " + (d / "bad2.json").string()).out.find("crush.platen_speed: must be > 0") != std::string::npos);
}
