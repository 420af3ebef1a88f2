#pragma once
// Runs the `sbfdem` program under test (SBFDEM_CLI_PATH, set by tests/CMakeLists.txt) for the
// test_cli_*.cpp files.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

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
inline cli_result sbfdem(const std::string& args) { return run_sbfdem(args + " 2>&1"); }
