#pragma once
// Runs the `sbfdem` program under test (SBFDEM_CLI_PATH, set by tests/CMakeLists.txt) for the
// test_cli_*.cpp files, and gives each test a temporary directory of its own.
#include <doctest/doctest.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

struct cli_result {
  int status = -1;     // exit status; -1 when the program did not exit normally
  std::string output;  // what it wrote to stdout (and stderr where `arguments` merges it)
};

// Runs `sbfdem <arguments>` through the shell: `arguments` may carry redirections
// ("... 2>&1", "element < in.json 2> err.txt").
inline cli_result run_sbfdem(const std::string& arguments) {
  const std::string cmd = std::string("\"") + SBFDEM_CLI_PATH + "\" " + arguments;
  cli_result r;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;) r.output.append(buf.data(), n);
  const int s = pclose(p);
  r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return r;
}

// Runs `sbfdem <args>` with stderr merged into stdout.
inline cli_result cli(const std::string& args) { return run_sbfdem(args + " 2>&1"); }

// A new, empty directory under the system's temporary directory, sbfdem_<name>_XXXXXX (mkdtemp),
// removed with everything in it when the scratch_dir goes: two checkouts, or two tests run at
// once, never share one.
class scratch_dir {
 public:
  explicit scratch_dir(const std::string& name) {
    std::string pattern = (std::filesystem::temp_directory_path() / ("sbfdem_" + name + "_XXXXXX")).string();
    REQUIRE_MESSAGE(mkdtemp(pattern.data()) != nullptr, pattern);
    path_ = pattern;
  }
  scratch_dir(const scratch_dir&) = delete;
  scratch_dir& operator=(const scratch_dir&) = delete;
  ~scratch_dir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};
