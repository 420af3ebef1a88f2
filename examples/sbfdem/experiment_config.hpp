// JSON configuration of the experiment subcommands: one description of the fields (visit) serves
// both to print the embedded defaults and to read a file strictly (an unknown field, a wrong type
// or a missing file is refused with the field's dotted name). Shared by cmd_biaxial and cmd_crush.
#pragma once
#include <nlohmann/json.hpp>

#include <cstdint>
#include <ctime>
#include <fstream>
#include <iterator>
#include <string_view>
#include <functional>
#include <iostream>
#include <memory>
#include <set>
#include <type_traits>
#include <string>
#include <utility>
#include <vector>

#include "finite_json.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/io/progress.hpp"

namespace sbfdem::cli {

using json = nlohmann::json;

// Writes every visited field into a JSON object.
class json_writer {
 public:
  explicit json_writer(json& j) : j_(j) { j_ = json::object(); }
  template <class T>
  void field(const char* key, T& value) { j_[key] = value; }
  template <class E>
  void choice(const char* key, E& value, const std::vector<std::pair<const char*, E>>& names) {
    for (const auto& [n, e] : names) {
      if (e == value) j_[key] = n;
    }
  }
  template <class F>
  void object(const char* key, F f) {
    json_writer sub(j_[key]);
    f(sub);
  }

 private:
  json& j_;
};

// Reads the visited fields that are present (absent ones keep their defaults); done() refuses any
// field that was not visited.
class json_reader {
 public:
  json_reader(const json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j_.is_object()) throw config_error("'" + path_ + "' must be a JSON object");
  }
  template <class T>
  void field(const char* key, T& value) {
    const json* v = find(key);
    if (!v) return;
    try {
      check_type(*v, value, name(key));
      value = v->get<T>();
    } catch (const json::exception&) {
      throw config_error("field '" + name(key) + "' has the wrong type (" + v->type_name() + ")");
    }
  }
  template <class E>
  void choice(const char* key, E& value, const std::vector<std::pair<const char*, E>>& names) {
    const json* v = find(key);
    if (!v) return;
    std::string all;
    for (const auto& [n, e] : names) {
      if (v->is_string() && v->get<std::string>() == n) {
        value = e;
        return;
      }
      all += std::string(all.empty() ? "" : ", ") + "\"" + n + "\"";
    }
    throw config_error("field '" + name(key) + "' must be one of " + all);
  }
  template <class F>
  void object(const char* key, F f) {
    const json* v = find(key);
    if (!v) return;
    json_reader sub(*v, name(key));
    f(sub);
    sub.done();
  }
  void done() const {
    for (const auto& [k, v] : j_.items()) {
      if (!used_.count(k)) throw config_error("unknown field '" + name(k.c_str()) + "'");
    }
  }

 private:
  const json* find(const char* key) {
    used_.insert(key);
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  std::string name(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

  static void check_type(const json& v, const double&, const std::string& n) {
    if (!v.is_number()) throw config_error("field '" + n + "' must be a number");
  }
  static void check_type(const json& v, const bool&, const std::string& n) {
    if (!v.is_boolean()) throw config_error("field '" + n + "' must be true or false");
  }
  static void check_type(const json& v, const std::string&, const std::string& n) {
    if (!v.is_string()) throw config_error("field '" + n + "' must be a string");
  }
  template <class U, std::enable_if_t<std::is_integral_v<U> && !std::is_same_v<U, bool>, int> = 0>
  static void check_type(const json& v, const U&, const std::string& n) {
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0)) {
      throw config_error("field '" + n + "' must be a non-negative integer");
    }
  }
  template <class U>
  static void check_type(const json& v, const std::vector<U>&, const std::string& n) {
    if (!v.is_array()) throw config_error("field '" + n + "' must be an array");
    for (std::size_t i = 0; i < v.size(); ++i) check_type(v[i], U{}, n + "[" + std::to_string(i) + "]");
  }

  const json& j_;
  std::string path_;
  std::set<std::string> used_;
};

// Options shared by the experiment subcommands.
struct experiment_options {
  std::string config_file;  // empty: the embedded default
  std::string out_dir;      // empty: ./sbfdem-out/<experiment>-<timestamp>
  bool print_default = false;
  bool check = false;  // read and check the configuration, print "ok", run nothing
  bool quiet = false;
};

inline experiment_options parse_options(int argc, char** argv, const char* experiment) {
  experiment_options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--print-default-config") o.print_default = true;
    else if (a == "--quiet") o.quiet = true;
    else if (a == "--check") o.check = true;
    else if (a == "--out" && i + 1 < argc) o.out_dir = argv[++i];
    else if (!a.empty() && a[0] == '-') throw config_error("unknown option '" + a + "' (usage: sbfdem " + experiment +
                                                         " [CONFIG.json] [--out DIR] [--print-default-config] [--check] [--quiet])");
    else if (o.config_file.empty()) o.config_file = a;
    else throw config_error("more than one configuration file given ('" + a + "')");
  }
  if (o.out_dir.empty()) {
    char stamp[32];
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    localtime_r(&t, &tm);
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
    o.out_dir = std::string("sbfdem-out/") + experiment + "-" + stamp;
  }
  return o;
}

// Reads `Config` from JSON text through visit(visitor, config); `source` names it in messages.
template <class Config>
Config read_config_text(std::string_view text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw config_error("'" + source + "' is not valid JSON: " + e.what());
  }
  Config c;
  json_reader r(j, "");
  visit(r, c);
  r.done();
  return c;
}

// Reads `Config` from the options' file (or keeps the defaults).
template <class Config>
Config load_config(const experiment_options& o) {
  if (o.config_file.empty()) return Config{};
  std::ifstream in(o.config_file);
  if (!in) throw config_error("cannot read the configuration file '" + o.config_file + "'");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return read_config_text<Config>(text, o.config_file);
}

template <class Config>
json to_json(Config c) {
  json j;
  json_writer w(j);
  visit(w, c);
  return j;
}

inline void write_json(const std::string& path, const json& j) {
  require_finite_numbers(j, path);  // a summary never holds NaN (written as null)
  std::ofstream out(path);
  if (!out) throw error("cannot open '" + path + "' for writing");
  out << j.dump(2) << "\n";
}

// A progress callback drawing on stdout when it is a terminal (and not --quiet).
inline std::function<void(double, const std::string&)> progress_for(const experiment_options& o,
                                                                      std::shared_ptr<io::progress_bar>& bar) {
  bar = std::make_shared<io::progress_bar>(std::cout, !o.quiet && io::stdout_is_terminal());
  return [b = bar](double f, const std::string& s) { b->update(f, s); };
}

}  // namespace sbfdem::cli
