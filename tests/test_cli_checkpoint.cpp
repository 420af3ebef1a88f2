// Checkpoints from the command line: `sbfdem run` and `sbfdem biaxial` with --checkpoint-every
// and --resume continue a run bit for bit (the same final state hash and the same output files as
// a run never stopped: a killed run's rows after its checkpoint are cut off, none is duplicated);
// SIGTERM ends a run after its step with a checkpoint and says how to resume; an output that
// cannot be written (/dev/full) ends the run with status 1 naming the file.
#include <doctest/doctest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.hpp"
#include "sanitizer.hpp"

extern char** environ;

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

fs::path source_root() { return fs::path(__FILE__).parent_path().parent_path(); }

std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  REQUIRE(in.good());
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
json json_of(const fs::path& p) { return json::parse(text_of(p)); }
std::string q(const fs::path& p) { return "\"" + p.string() + "\""; }

// Starts `sbfdem <arguments>` in the background (output to `log`); returns its pid.
pid_t start_sbfdem(const std::string& arguments, const fs::path& log) {
  const std::string cmd = std::string("exec \"") + SBFDEM_CLI_PATH + "\" " + arguments + " > " + q(log) + " 2>&1";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = -1;
  REQUIRE(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) == 0);
  return pid;
}
// Waits for `pid`; its exit status, or 128 + the signal that ended it.
int wait_status(pid_t pid) {
  int s = 0;
  REQUIRE(waitpid(pid, &s, 0) == pid);
  return WIFEXITED(s) ? WEXITSTATUS(s) : 128 + WTERMSIG(s);
}
// Waits (at most a minute) until `file` exists (true) or `pid` has ended (false, and reaped).
bool wait_for_file(const fs::path& file, pid_t pid) {
  for (int i = 0; i < 6000; ++i) {
    if (fs::exists(file)) return true;
    int s = 0;
    if (waitpid(pid, &s, WNOHANG) == pid) return false;  // ended (and reaped) without the file
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return fs::exists(file);
}

// tests/regression/biaxial_short.json sheared to 1.5 %, with one linear element per edge (the
// checkpoint is under test, not the stress; the resolved default costs 25x the CPU here).
json short_biaxial() {
  json c = json_of(source_root() / "tests" / "regression" / "biaxial_short.json");
  c["biaxial"]["target_axial_strain"] = 0.015;
  c["breakage"]["discretisation"] = "uniform";
  return c;
}

}  // namespace

TEST_CASE("run --resume: a run continued from its last checkpoint ends in the same files and state") {
  const scratch_dir dir("cli_checkpoint");  // cli_runner.hpp
  for (const char* name : {"servo_column.json", "brazilian_disc.json"}) {
    CAPTURE(name);
    const fs::path scene = source_root() / "examples" / "scenes" / name;
    const fs::path whole = dir.path() / (std::string(name) + ".whole"),
                   stopped = dir.path() / (std::string(name) + ".b");
    cli_result r = cli("run " + q(scene) + " --out " + q(whole));
    REQUIRE(r.status == 0);
    // A run that checkpoints every 150 steps, then "crashes" after its last checkpoint: its files
    // hold rows past the checkpoint, which the resumed run cuts off before appending.
    r = cli("run " + q(scene) + " --out " + q(stopped) + " --checkpoint-every 150");
    INFO(r.output);
    REQUIRE(r.status == 0);
    REQUIRE(fs::exists(stopped / "checkpoint.sbfck"));
    fs::remove(stopped / "summary.json");
    r = cli("run " + q(scene) + " --out " + q(stopped) + " --resume " + q(stopped / "checkpoint.sbfck"));
    INFO(r.output);
    REQUIRE(r.status == 0);
    const json a = json_of(whole / "summary.json"), b = json_of(stopped / "summary.json");
    CHECK(a.at("state_hash") == b.at("state_hash"));
    CHECK(a.at("steps") == b.at("steps"));
    CHECK(a.at("energy") == b.at("energy"));
    CHECK(a.at("energy_balance") == b.at("energy_balance"));
    for (const char* f : {"states.csv", "walls.csv"}) {
      CAPTURE(f);
      CHECK(text_of(whole / f) == text_of(stopped / f));
    }
    if (fs::exists(whole / "breakage.csv")) CHECK(text_of(whole / "breakage.csv") == text_of(stopped / "breakage.csv"));
  }
}

TEST_CASE("run: SIGTERM ends the run after its step with a checkpoint and says how to resume") {
  const scratch_dir dir("cli_checkpoint");  // cli_runner.hpp
  json scene = json_of(source_root() / "examples" / "scenes" / "servo_column.json");
  scene["duration"] = 1000.0;  // far longer than the test waits
  scene["output"] = {{"interval", 0.05}};
  std::ofstream(dir.path() / "long.json") << scene.dump(1);
  const fs::path out = dir.path() / "out";
  const pid_t pid =
      start_sbfdem("run " + q(dir.path() / "long.json") + " --out " + q(out) + " --checkpoint-interval 1000",
                   dir.path() / "log.txt");
  REQUIRE(wait_for_file(out / "walls.csv", pid));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGTERM);
  CHECK(wait_status(pid) == 128 + SIGTERM);
  const std::string log = text_of(dir.path() / "log.txt");
  INFO(log);
  CHECK(log.find("stopped by SIGTERM after step") != std::string::npos);
  CHECK(log.find("resume with: sbfdem run") != std::string::npos);
  CHECK(fs::exists(out / "checkpoint.sbfck"));
  CHECK(!fs::exists(out / "checkpoint.sbfck.tmp"));
  CHECK(!fs::exists(out / "summary.json"));
  const std::string walls = text_of(out / "walls.csv");
  CHECK(!walls.empty());
  CHECK(walls.back() == '\n');  // flushed whole rows
}

TEST_CASE("biaxial --resume: stopped by SIGTERM, continued to the same series, frames and state hash") {
  const scratch_dir dir("cli_checkpoint");  // cli_runner.hpp
  std::ofstream(dir.path() / "short.json") << short_biaxial().dump(1);
  const fs::path whole = dir.path() / "whole", stopped = dir.path() / "stopped";
  cli_result r = cli("biaxial " + q(dir.path() / "short.json") + " --out " + q(whole) + " --quiet");
  INFO(r.output);
  REQUIRE(r.status == 0);
  const pid_t pid = start_sbfdem(
      "biaxial " + q(dir.path() / "short.json") + " --out " + q(stopped) + " --quiet --checkpoint-every 300",
      dir.path() / "log.txt");
  const bool checkpointed = wait_for_file(stopped / "checkpoint.sbfck", pid);
  if (checkpointed) {
    kill(pid, SIGTERM);
    const int status = wait_status(pid);
    const std::string log = text_of(dir.path() / "log.txt");
    INFO(log);
    if (status != 0) {  // stopped before its end (else it had finished: still resumable from the checkpoint)
      CHECK(status == 128 + SIGTERM);
      CHECK(log.find("resume with: sbfdem biaxial --resume") != std::string::npos);
      MESSAGE(log.substr(log.find("stopped by")));
    }
  }
  REQUIRE(fs::exists(stopped / "checkpoint.sbfck"));
  r = cli("biaxial --resume " + q(stopped) + " --quiet");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(json_of(whole / "summary.json").at("state_hash") == json_of(stopped / "summary.json").at("state_hash"));
  for (const char* f : {"series.csv", "psd.csv", "biaxial.pvd"}) {
    CAPTURE(f);
    CHECK(text_of(whole / f) == text_of(stopped / f));
  }
  // A configuration together with --resume, or a parametric study with checkpoints, is refused.
  r = cli("biaxial " + q(dir.path() / "short.json") + " --resume " + q(stopped));
  CHECK(r.status == 1);
  CHECK(r.output.find("give no CONFIG.json") != std::string::npos);
  r = cli("biaxial " + q(dir.path() / "short.json") + " --checkpoint-every 0");
  CHECK(r.status == 1);
  CHECK(r.output.find("--checkpoint-every: expected a whole number of steps >= 1, got '0'") != std::string::npos);
}

TEST_CASE("a full disk (/dev/full) ends the run with status 1 naming the file") {
  if (!fs::exists("/dev/full")) return;
  const scratch_dir dir("cli_checkpoint");  // cli_runner.hpp
  const fs::path scene = source_root() / "examples" / "scenes" / "servo_column.json";
  const fs::path out = dir.path() / "run";
  fs::create_directories(out);
  fs::create_symlink("/dev/full", out / "walls.csv");
  cli_result r = cli("run " + q(scene) + " --out " + q(out));
  CHECK(r.status == 1);
  CHECK(r.output.find("failed writing '" + (out / "walls.csv").string() + "'") != std::string::npos);

  std::ofstream(dir.path() / "short.json") << short_biaxial().dump(1);
  const fs::path bx = dir.path() / "biaxial";
  fs::create_directories(bx);
  fs::create_symlink("/dev/full", bx / "series.csv");
  r = cli("biaxial " + q(dir.path() / "short.json") + " --out " + q(bx) + " --quiet");
  CHECK(r.status == 1);
  CHECK(r.output.find("failed writing '" + (bx / "series.csv").string() + "'") != std::string::npos);
}

TEST_CASE("crush --resume: continued from its last checkpoint to the same curve, fragments and state hash") {
  const scratch_dir dir("cli_checkpoint");  // cli_runner.hpp
  fs::path config = source_root() / "tests" / "regression" / "crush_short.json";
  // Checkpoints every 100 000 steps of the 270 318; the run ends, and is then resumed from its last
  // checkpoint (step 200 000, after the splits near steps 7 700 and 74 600: ten fragments are
  // restored) as if it had been killed after it: the rows written since are cut off and written
  // again. Under the sanitizer (tests/sanitizer.hpp) the platen moves ten times faster with one
  // linear element per edge: 16 122 steps and 7 splits, the last three after the checkpoint at step
  // 15 000, so that case resumes before splits (the full case took 100 s of the sanitizer job).
  std::string every = "100000";
  if (sbfdem_test::sanitized) {
    json c = json_of(config);
    c["crush"]["platen_speed"] = 0.1;
    c["breakage"]["discretisation"] = "uniform";
    config = dir.path() / "fast.json";
    std::ofstream(config) << c.dump();
    every = "15000";
  }
  const fs::path whole = dir.path() / "whole", stopped = dir.path() / "stopped";
  cli_result r = cli("crush " + q(config) + " --out " + q(whole) + " --quiet");
  INFO(r.output);
  REQUIRE(r.status == 0);
  r = cli("crush " + q(config) + " --out " + q(stopped) + " --quiet --checkpoint-every " + every);
  REQUIRE(r.status == 0);
  REQUIRE(fs::exists(stopped / "checkpoint.sbfck"));
  r = cli("crush --resume " + q(stopped) + " --quiet");
  INFO(r.output);
  REQUIRE(r.status == 0);
  const json a = json_of(whole / "summary.json"), b = json_of(stopped / "summary.json");
  CHECK(a.at("state_hash") == b.at("state_hash"));
  CHECK(a.at("steps") == b.at("steps"));
  CHECK(a.at("breakage_load_N_per_m") == b.at("breakage_load_N_per_m"));
  CHECK(a.at("fragments") == b.at("fragments"));
  for (const char* f : {"force_displacement.csv", "fragment_psd.csv", "crush.pvd"}) {
    CAPTURE(f);
    CHECK(text_of(whole / f) == text_of(stopped / f));
  }
}
