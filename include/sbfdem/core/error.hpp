#pragma once
// The library's exception types. Every message says what is wrong and where (which grain, which
// vertex, which parameter), so that bad input never turns into a silent NaN, a hang or a crash.
#include <stdexcept>
#include <string>

namespace sbfdem {

// Base of every exception sbfdem throws on purpose.
class error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A polygon that cannot be a grain or an S-element (too few vertices, self-intersecting, ...).
class invalid_polygon : public error {
 public:
  using error::error;
};

// A material, time step, tolerance or other run-time parameter out of its valid range.
class invalid_parameter : public error {
 public:
  using error::error;
};

// A computation that cannot give a trustworthy answer (ill-conditioned, unstable, diverging).
class numerical_error : public error {
 public:
  using error::error;
};

// A malformed scene or configuration file (the message names the field).
class config_error : public error {
 public:
  using error::error;
};

// A file that cannot be opened, written, flushed or read (a full disk, a missing directory); the
// message names the file.
class io_error : public error {
 public:
  using error::error;
};

// A checkpoint that is refused: truncated, corrupted (checksum), of another format version or
// written by another build (scalar type, traits); the message says which, and nothing is loaded.
class checkpoint_error : public error {
 public:
  using error::error;
};

}  // namespace sbfdem
