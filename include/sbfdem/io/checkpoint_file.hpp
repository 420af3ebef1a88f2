#pragma once
// The checkpoint file: a versioned container of named binary sections with a checksum, written
// so that a crash never leaves a half-written file in its place.
//
//   offset  bytes  field
//   0       8      magic "SBFDEMCK"
//   8       4      format version (checkpoint_format_version), little-endian
//   12      8      payload size P [bytes]
//   20      P      payload: the build text (scalar size, traits), the section count, then each
//                  section as its name and its length-prefixed bytes (binary_codec.hpp)
//   20 + P  8      FNV-1a 64 of bytes [0, 20 + P)
//
// Reading refuses, with checkpoint_error naming the file and saying which: a file that is not a
// checkpoint (magic), another format version, a truncated file (fewer bytes than the header
// announces), a corrupted one (checksum, or bytes after the checksum) and one written by another
// build (the build text differs). Writing goes to PATH.tmp in the same directory, checked after
// the flush and the close, then renamed over PATH (std::filesystem::rename, atomic on POSIX): a
// process killed while writing leaves the previous PATH as it was.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/io/binary_codec.hpp"

namespace sbfdem::io {

inline constexpr std::uint32_t checkpoint_format_version = 1;
inline constexpr char checkpoint_magic[8] = {'S', 'B', 'F', 'D', 'E', 'M', 'C', 'K'};

// Named sections of bytes, in the order added.
class checkpoint_sections {
 public:
  using bytes = std::vector<unsigned char>;
  void add(std::string name, bytes b) { items_.emplace_back(std::move(name), std::move(b)); }
  // The section `name`, or nullptr.
  const bytes* find(const std::string& name) const {
    for (const auto& [n, b] : items_)
      if (n == name) return &b;
    return nullptr;
  }
  const std::vector<std::pair<std::string, bytes>>& items() const noexcept { return items_; }

 private:
  std::vector<std::pair<std::string, bytes>> items_;
};

// The whole file for `build` (a text naming the build: scalar size, traits) and `sections`.
inline std::vector<unsigned char> encode_checkpoint(const std::string& build, const checkpoint_sections& sections) {
  byte_writer payload;
  payload.text(build);
  payload.u64(sections.items().size());
  for (const auto& [name, b] : sections.items()) {
    payload.text(name);
    payload.u64(b.size());
    payload.raw(b);
  }
  byte_writer file;
  for (char c : checkpoint_magic) file.u8(static_cast<std::uint8_t>(c));
  file.u32(checkpoint_format_version);
  file.u64(payload.bytes().size());
  file.raw(payload.bytes());
  file.u64(fnv1a_64(file.bytes().data(), file.bytes().size()));
  return file.take();
}

// The sections of a whole file's bytes, after every check (see the file comment). `source` names
// the file in messages; `build` is the reader's build text.
inline checkpoint_sections decode_checkpoint(const std::vector<unsigned char>& file, const std::string& build,
                                             const std::string& source) {
  const auto refuse = [&](const std::string& why) { throw checkpoint_error("checkpoint '" + source + "': " + why); };
  constexpr std::size_t header = 20, trailer = 8;
  if (file.size() < sizeof checkpoint_magic ||
      !std::equal(std::begin(checkpoint_magic), std::end(checkpoint_magic), file.begin(),
                  [](char c, unsigned char b) { return static_cast<unsigned char>(c) == b; }))
    refuse(file.size() < sizeof checkpoint_magic ? "truncated: " + std::to_string(file.size()) + " bytes, no header"
                                                 : "not an sbfdem checkpoint (no SBFDEMCK magic)");
  if (file.size() < header) refuse("truncated: " + std::to_string(file.size()) + " bytes, the header needs 20");
  byte_reader head(file.data() + 8, 12, "checkpoint '" + source + "' header");
  const std::uint32_t version = head.u32();
  if (version != checkpoint_format_version)
    refuse("format version " + std::to_string(version) + "; this build reads version " +
           std::to_string(checkpoint_format_version));
  const std::uint64_t payload = head.u64();
  if (payload > file.size() - header || file.size() - header - payload < trailer)
    refuse("truncated: " + std::to_string(file.size()) + " bytes, the header announces " +
           (payload > (std::uint64_t(1) << 62) ? std::string("more than 2^62")
                                               : std::to_string(header + payload + trailer)));
  const std::size_t end = header + static_cast<std::size_t>(payload);
  if (file.size() != end + trailer)
    refuse("corrupted: " + std::to_string(file.size() - end - trailer) + " bytes after the checksum");
  byte_reader sum(file.data() + end, trailer, "checkpoint '" + source + "' checksum");
  if (sum.u64() != fnv1a_64(file.data(), end)) refuse("corrupted: checksum mismatch (FNV-1a 64)");
  byte_reader r(file.data() + header, static_cast<std::size_t>(payload), "checkpoint '" + source + "'");
  const std::string written_by = r.text();
  if (written_by != build) refuse("written by another build (" + written_by + "); this program is " + build);
  checkpoint_sections out;
  const std::size_t n = r.count(16);
  for (std::size_t i = 0; i < n; ++i) {
    std::string name = r.text();
    const std::size_t size = r.count(1);
    out.add(std::move(name), r.raw(size));
  }
  r.expect_end();
  return out;
}

// Writes `bytes` to `path` through `path`.tmp and a rename; throws io_error naming the file when
// the temporary file cannot be written or renamed (it is removed then; `path` is untouched).
inline void write_file_atomically(const std::string& path, const std::vector<unsigned char>& bytes) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw io_error("cannot open '" + tmp + "' for writing");
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    const bool written = static_cast<bool>(out);
    out.close();
    if (!written || !out) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw io_error("failed writing '" + tmp + "' (disk full?); '" + path + "' was left as it was");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw io_error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
  }
}

// Every byte of `path`; throws io_error naming it when it cannot be read.
inline std::vector<unsigned char> read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io_error("cannot open '" + path + "' for reading");
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw io_error("failed reading '" + path + "'");
  return b;
}

}  // namespace sbfdem::io
