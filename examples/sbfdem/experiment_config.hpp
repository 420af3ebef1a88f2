// Options and configuration files of the experiment subcommands (cmd_biaxial, cmd_crush): the
// configuration is a described struct read by json_reader.hpp, so one description serves reading,
// --print-default-config and --print-fields.
#pragma once
#include "field_table.hpp"
#include "json_reader.hpp"

#include <cstdint>
#include <ctime>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "checkpoint_options.hpp"
#include "finite_json.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/io/progress.hpp"

namespace sbfdem::cli {

using json = nlohmann::json;

// Options shared by the experiment subcommands.
struct experiment_options {
  std::string config_file;  // empty: the embedded default
  std::string out_dir;      // empty: ./sbfdem-out/<experiment>-<timestamp>
  bool print_default = false;
  bool print_fields = false;  // the Markdown table of the configuration's fields
  bool check = false;         // read and check the configuration, print "ok", run nothing
  bool quiet = false;
  checkpoint_options checkpoint;  // --checkpoint-every, --checkpoint-interval, --resume DIR
};

inline experiment_options parse_options(int argc, char** argv, const char* experiment) {
  experiment_options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (parse_checkpoint_option(argc, argv, i, o.checkpoint)) continue;
    if (a == "--print-default-config")
      o.print_default = true;
    else if (a == "--print-fields")
      o.print_fields = true;
    else if (a == "--quiet")
      o.quiet = true;
    else if (a == "--check")
      o.check = true;
    else if (a == "--out" && i + 1 < argc)
      o.out_dir = argv[++i];
    else if (!a.empty() && a[0] == '-')
      throw config_error("unknown option '" + a + "' (usage: sbfdem " + experiment +
                         " [CONFIG.json] [--out DIR] [--print-default-config] [--print-fields] [--check] [--quiet] " +
                         checkpoint_usage_dir + ")");
    else if (o.config_file.empty())
      o.config_file = a;
    else
      throw config_error("more than one configuration file given ('" + a + "')");
  }
  if (!o.checkpoint.resume.empty()) {  // the stopped run's directory and effective configuration
    if (!o.config_file.empty())
      throw config_error("--resume DIR continues with DIR/config.json: give no CONFIG.json (got '" + o.config_file +
                         "')");
    if (!o.out_dir.empty() && o.out_dir != o.checkpoint.resume)
      throw config_error("--resume DIR writes into DIR: give no other --out");
    o.out_dir = o.checkpoint.resume;
    o.config_file = o.out_dir + "/config.json";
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

// Reads `Config` (a described struct) from JSON text; `source` names it in messages.
template <class Config>
Config read_config_text(std::string_view text, const std::string& source) {
  Config c;
  read_described(text, source, c);
  return c;
}

// Reads `Config` from the options' file (or keeps the defaults).
template <class Config>
Config load_config(const experiment_options& o) {
  if (o.config_file.empty()) return Config{};
  return read_config_text<Config>(read_text_file(o.config_file, "configuration file"), o.config_file);
}

template <class Config>
output_json to_json(const Config& c) {
  return to_json_described(c);
}

// Writes the configuration a run used (readable as its input) to `path`.
template <class Config>
void write_config(const std::string& path, const Config& c) {
  std::ofstream out(path);
  if (!out) throw io_error("cannot open '" + path + "' for writing");
  out << to_json(c).dump(2) << "\n";
  out.close();
  if (!out) throw io_error("failed writing '" + path + "' (disk full or file system error)");
}

inline void write_json(const std::string& path, const json& j) {
  require_finite_numbers(j, path);  // a summary never holds NaN (written as null)
  std::ofstream out(path);
  if (!out) throw io_error("cannot open '" + path + "' for writing");
  out << j.dump(2) << "\n";
  out.close();
  if (!out) throw io_error("failed writing '" + path + "' (disk full or file system error)");
}

// A progress callback drawing on stdout when it is a terminal (and not --quiet).
inline std::function<void(double, const std::string&)> progress_for(const experiment_options& o,
                                                                    std::shared_ptr<io::progress_bar>& bar) {
  bar = std::make_shared<io::progress_bar>(std::cout, !o.quiet && io::stdout_is_terminal());
  return [b = bar](double f, const std::string& s) { b->update(f, s); };
}

}  // namespace sbfdem::cli
