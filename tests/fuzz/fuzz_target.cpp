// A libFuzzer target for the reader named by SBFDEM_FUZZ_READER (tests/fuzz/CMakeLists.txt builds
// one per subcommand: fuzz_run, fuzz_element, fuzz_biaxial, fuzz_crush).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const sbfdem_fuzz::reader which = [] {
    sbfdem_fuzz::reader r{};
    if (!sbfdem_fuzz::reader_of(SBFDEM_FUZZ_READER, r)) std::abort();
    return r;
  }();
  return sbfdem_fuzz::fuzz_one(which, data, size);
}
