// Replays inputs through the readers of tests/fuzz/checks.hpp, without libFuzzer (built by the
// normal build with any compiler; ctest runs it on the seed corpus as the test fuzz_replay).
//
//   sbfdem_fuzz_replay CORPUS            every CORPUS/<command>/* file, checked against
//                                        CORPUS/expected.tsv
//   sbfdem_fuzz_replay COMMAND PATH...   files or directories through one reader (e.g. a crash
//                                        input libFuzzer wrote), printing each outcome
//
// expected.tsv: one line per file, "<command>/<file>\taccepted" or
// "<command>/<file>\trefused\t<text the message must contain>"; '#' starts a comment. Every
// finding-* file needs a line. Fails (exit 1) when a reader lets a foreign exception escape (bad
// input must be refused with a library error), when an outcome differs from its line, or when a
// line names no file. A crash or a hang fails the test by itself; the address space is limited to
// 2 GB (not under ASan, which reserves far more), so that an unbounded allocation fails as
// std::bad_alloc instead of exhausting the machine.
#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>

#include "checks.hpp"

namespace fs = std::filesystem;
using sbfdem_fuzz::outcome;

namespace {

#if defined(__SANITIZE_ADDRESS__)
#define SBFDEM_REPLAY_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SBFDEM_REPLAY_UNDER_ASAN 1
#endif
#endif

struct expectation {
  bool accepted = false;
  std::string contains;  // for a refusal
  bool seen = false;
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::map<std::string, expectation> read_expectations(const fs::path& tsv) {
  std::map<std::string, expectation> out;
  std::ifstream in(tsv);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cols;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, '\t');) cols.push_back(c);
    expectation e;
    e.accepted = cols.size() >= 2 && cols[1] == "accepted";
    if (cols.size() >= 3) e.contains = cols[2];
    if (cols.size() < 2 || cols.size() > 3 || (e.accepted && cols.size() != 2) ||
        (!e.accepted && (cols[1] != "refused" || e.contains.empty()))) {
      std::cerr << tsv.string() << ": malformed line: " << line << "\n";
      std::exit(1);
    }
    out[cols[0]] = e;
  }
  return out;
}

std::string shown(const std::string& message) {
  return message.size() <= 300 ? message : message.substr(0, 300) + "...";
}

const char* name_of(outcome::kind k) {
  return k == outcome::accepted ? "accepted" : k == outcome::refused ? "refused" : "ESCAPED";
}

// Whether outcome `o` meets `e` (no expectation: anything but an escaped exception).
bool meets(const outcome& o, const expectation* e) {
  if (o.what == outcome::escaped) return false;
  if (!e) return true;
  if (e->accepted) return o.what == outcome::accepted;
  return o.what == outcome::refused && o.message.find(e->contains) != std::string::npos;
}

// One file through one reader; prints the outcome; returns false on a failure.
bool replay_one(sbfdem_fuzz::reader r, const fs::path& file, const std::string& key, expectation* e) {
  const outcome o = sbfdem_fuzz::check(r, read_file(file));
  std::cout << key << ": " << name_of(o.what) << (o.message.empty() ? "" : ": ") << shown(o.message) << std::endl;
  if (e) e->seen = true;
  if (meets(o, e)) return true;
  const std::string wanted = o.what == outcome::escaped ? "an exception that is not a sbfdem::error escaped the reader"
                             : e->accepted              ? "expected to be accepted"
                                                        : "expected a refusal containing \"" + e->contains + "\"";
  std::cout << "  FAIL: " << wanted << std::endl;
  return false;
}

std::vector<fs::path> files_in(const fs::path& p) {
  std::vector<fs::path> out;
  if (fs::is_directory(p)) {
    for (const auto& f : fs::directory_iterator(p))
      if (f.is_regular_file()) out.push_back(f.path());
  } else {
    out.push_back(p);
  }
  std::sort(out.begin(), out.end());
  return out;
}

int replay_corpus(const fs::path& root) {
  std::map<std::string, expectation> expected = read_expectations(root / "expected.tsv");
  int failures = 0, files = 0;
  for (const char* command : {"run", "element", "biaxial", "crush"}) {
    sbfdem_fuzz::reader r{};
    sbfdem_fuzz::reader_of(command, r);
    for (const fs::path& f : files_in(root / command)) {
      const std::string key = std::string(command) + "/" + f.filename().string();
      const auto it = expected.find(key);
      expectation* e = it == expected.end() ? nullptr : &it->second;
      ++files;
      if (!e && f.filename().string().rfind("finding-", 0) == 0) {
        std::cout << key << ": FAIL: a finding without a line in expected.tsv\n";
        ++failures;
        continue;
      }
      failures += !replay_one(r, f, key, e);
    }
  }
  for (const auto& [key, e] : expected) {
    if (!e.seen) {
      std::cout << key << ": FAIL: in expected.tsv but not in the corpus\n";
      ++failures;
    }
  }
  std::cout << files << " inputs, " << failures << " failures\n";
  return failures == 0 ? 0 : 1;
}

// Caps the address space at 2 GB (not under ASan).
void limit_memory() {
#ifndef SBFDEM_REPLAY_UNDER_ASAN
  const rlimit limit{rlim_t(2) << 30, rlim_t(2) << 30};
  setrlimit(RLIMIT_AS, &limit);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  limit_memory();
  if (argc == 2) return replay_corpus(argv[1]);
  sbfdem_fuzz::reader r{};
  if (argc < 3 || !sbfdem_fuzz::reader_of(argv[1], r)) {
    std::cerr << "usage: sbfdem_fuzz_replay CORPUS | sbfdem_fuzz_replay run|element|biaxial|crush PATH...\n";
    return 2;
  }
  int failures = 0;
  for (int i = 2; i < argc; ++i)
    for (const fs::path& f : files_in(argv[i])) failures += !replay_one(r, f, f.string(), nullptr);
  return failures == 0 ? 0 : 1;
}
