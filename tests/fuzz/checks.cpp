#include "checks.hpp"

#include <exception>
#include <stdexcept>

#include "sbfdem/core/error.hpp"

namespace sbfdem_fuzz {

bool reader_of(std::string_view command, reader& r) {
  if (command == "run")
    r = reader::run;
  else if (command == "element")
    r = reader::element;
  else if (command == "biaxial")
    r = reader::biaxial;
  else if (command == "crush")
    r = reader::crush;
  else
    return false;
  return true;
}

namespace {
void call(reader r, std::string_view text) {
  switch (r) {
    case reader::run:
      read_run(text);
      return;
    case reader::element:
      read_element(text);
      return;
    case reader::biaxial:
      read_biaxial(text);
      return;
    case reader::crush:
      read_crush(text);
      return;
  }
}
}  // namespace

outcome check(reader r, std::string_view text) {
  try {
    call(r, text);
    return {outcome::accepted, {}};
  } catch (const sbfdem::error& e) {
    return {outcome::refused, e.what()};
  } catch (const std::exception& e) {
    return {outcome::escaped, e.what()};
  } catch (...) {
    return {outcome::escaped, "an exception not derived from std::exception"};
  }
}

int fuzz_one(reader r, const std::uint8_t* data, std::size_t size) {
  try {
    call(r, std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const sbfdem::error&) {
    // a refusal: the expected answer to bad input
  }
  return 0;
}

}  // namespace sbfdem_fuzz
