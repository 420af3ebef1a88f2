#pragma once
// The readers under fuzzing: one per subcommand of `sbfdem`, each the in-process input check of
// examples/sbfdem/input_check.hpp (what the subcommand reads and checks before its first step).
// Compiled once (checks.cpp, and read_<command>.cpp: one translation unit per reader, so that a
// build compiles them in parallel), shared by the libFuzzer targets and the corpus replay.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace sbfdem_fuzz {

enum class reader { run, element, biaxial, crush };

// The reader of a subcommand name ("run", "element", "biaxial", "crush"); false if none.
bool reader_of(std::string_view command, reader& r);

// The readers themselves (read_<command>.cpp): sbfdem_cli::check_<command>_input.
void read_run(std::string_view text);
void read_element(std::string_view text);
void read_biaxial(std::string_view text);
void read_crush(std::string_view text);

// How a reader took one input.
struct outcome {
  enum kind { accepted, refused, escaped } what = accepted;
  std::string message;  // refused: the sbfdem::error's text; escaped: the foreign exception's
};

// Runs the reader on `text`. A sbfdem::error is a refusal; any other exception is caught as
// `escaped` (bad input must be refused with a library error naming the field, never anything else).
outcome check(reader r, std::string_view text);

// The libFuzzer body: refusals are fine, anything else (a foreign exception included, rethrown so
// that libFuzzer reports it as a crash) is a finding.
int fuzz_one(reader r, const std::uint8_t* data, std::size_t size);

}  // namespace sbfdem_fuzz
