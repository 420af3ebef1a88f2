#pragma once
// Bounded, strict JSON parsing for the sbfdem program: the text of an input from a stranger becomes
// a DOM only within limits (its size, its nesting depth), every object key once, every number
// finite. The parser is nlohmann's SAX parser (iterative: no recursion over the input) feeding the
// builder below, which knows the dotted path of what it builds, so a refusal names the place
// ("material.E: nested deeper than 32 levels").
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <ios>
#include <istream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"

namespace sbfdem::cli {

using input_json = nlohmann::json;  // keys sorted: lookups and duplicate checks in log time

// What an input may be at most.
struct input_limits {
  std::size_t max_bytes = std::size_t(16) << 20;  // 16 MiB of text
  std::size_t max_depth = 32;                     // nested arrays and objects
};

namespace parsing {

// Builds the DOM from the SAX events; throws config_error at the first violation of the limits.
class bounded_builder {
 public:
  bounded_builder(std::string source, const input_limits& limits) : source_(std::move(source)), limits_(limits) {}

  bool null() { return put(nullptr); }
  bool boolean(bool b) { return put(b); }
  bool number_integer(std::int64_t x) { return put(x); }
  bool number_unsigned(std::uint64_t x) { return put(x); }
  bool number_float(double x, const std::string&) { return put(x); }
  bool string(std::string& s) { return put(std::move(s)); }
  bool binary(input_json::binary_t& b) { return put(std::move(b)); }
  bool start_object(std::size_t) { return open(input_json::object()); }
  bool start_array(std::size_t) { return open(input_json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(std::string& k) {
    frame& f = frames_.back();
    f.key = k;
    if (f.value->contains(k)) throw config_error(path() + ": duplicate key (each key at most once per object)");
    return true;
  }

  template <class Exception>
  bool parse_error(std::size_t position, const std::string& token, const Exception& e) {
    if (e.id == 406)  // a number beyond the range of a double (1e400)
      throw config_error(where() + ": the number " + token + " is out of the range of a double");
    std::string what = e.what();
    const std::size_t cut = what.find("] ");  // drop nlohmann's "[json.exception.parse_error.101] "
    if (cut != std::string::npos) what = what.substr(cut + 2);
    throw config_error(source_ + ": not valid JSON at byte " + std::to_string(position) + ": " + what);
  }

  input_json take() { return std::move(root_); }

 private:
  struct frame {
    input_json* value;
    std::string key;  // objects: the key being read
  };

  // The dotted path of the value being read now: "material.E", "grains[3].vertices[0]".
  std::string path() const {
    std::string p;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const input_json& v = *frames_[i].value;
      if (v.is_object()) {
        p += (p.empty() ? "" : ".") + frames_[i].key;
      } else {
        const std::size_t index = i + 1 < frames_.size() ? v.size() - 1 : v.size();
        p += "[" + std::to_string(index) + "]";
      }
    }
    return p;
  }
  std::string where() const {
    const std::string p = path();
    return p.empty() ? source_ : p;
  }

  input_json& put_value(input_json&& v) {
    if (frames_.empty()) {
      root_ = std::move(v);
      return root_;
    }
    input_json& top = *frames_.back().value;
    if (top.is_array()) {
      top.push_back(std::move(v));
      return top.back();
    }
    return top[frames_.back().key] = std::move(v);
  }
  bool put(input_json&& v) {
    put_value(std::move(v));
    return true;
  }
  bool open(input_json&& v) {
    if (frames_.size() >= limits_.max_depth)
      throw config_error(where() + ": nested deeper than " + std::to_string(limits_.max_depth) +
                         " levels of arrays and objects (the input limit)");
    input_json& child = put_value(std::move(v));
    frames_.push_back({&child, {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }

  std::string source_;
  input_limits limits_;
  input_json root_;
  std::vector<frame> frames_;
};

}  // namespace parsing

// Parses `text` (named `source` in messages) within `limits`: strict JSON, no comments, no
// duplicate keys, finite numbers.
inline input_json parse_input(std::string_view text, const std::string& source, const input_limits& limits = {}) {
  if (text.size() > limits.max_bytes)
    throw config_error(source + ": " + std::to_string(text.size()) + " bytes, more than the input limit of " +
                       std::to_string(limits.max_bytes) + " bytes");
  parsing::bounded_builder builder(source, limits);
  input_json::sax_parse(text.begin(), text.end(), &builder);
  return builder.take();
}

// The text of stream `in` (named `source` in messages), refused when larger than the input limit:
// at most one byte beyond it is read.
inline std::string read_text_stream(std::istream& in, const std::string& source, const input_limits& limits = {}) {
  std::string text(limits.max_bytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > limits.max_bytes)
    throw config_error(source + ": more than the input limit of " + std::to_string(limits.max_bytes) + " bytes");
  return text;
}

// The text of the file at `path` (`what` it is, for a message), refused when larger than the
// input limit.
inline std::string read_text_file(const std::string& path, const std::string& what, const input_limits& limits = {}) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw config_error("cannot read the " + what + " '" + path + "'");
  return read_text_stream(in, path, limits);
}

}  // namespace sbfdem::cli
