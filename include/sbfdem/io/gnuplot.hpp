#pragma once
// PNG plots of CSV columns through gnuplot: the program writes a script next to the data and runs
// it; without gnuplot the script stays for later and the caller gets a note, not an error.
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "sbfdem/core/error.hpp"

namespace sbfdem::io {

// One curve: columns (1-based, as gnuplot counts) of a CSV file.
struct plot_series {
  std::string csv;  // path relative to the script's directory
  int x_column = 1;
  int y_column = 2;
  std::string title;
};

// One PNG figure.
struct plot {
  std::string png;  // path relative to the script's directory
  std::string title, x_label, y_label;
  std::vector<plot_series> series;
  bool log_x = false;
};

namespace detail {
// A gnuplot single-quoted string (a quote inside is doubled).
inline std::string gp_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

// A POSIX shell single-quoted string.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace detail

// The gnuplot script that draws the figures (pngcairo, reading comma-separated files with headers).
inline std::string gnuplot_script(const std::vector<plot>& plots) {
  std::string s =
      "set datafile separator ','\nset key autotitle columnhead\nset grid\n"
      "set terminal pngcairo size 900,600 noenhanced font ',11'\n";
  for (const plot& p : plots) {
    s += "set output " + detail::gp_quote(p.png) + "\nset title " + detail::gp_quote(p.title) + "\nset xlabel " +
         detail::gp_quote(p.x_label) + "\nset ylabel " + detail::gp_quote(p.y_label) +
         (p.log_x ? "\nset logscale x\n" : "\nunset logscale x\n") + "plot ";
    for (std::size_t i = 0; i < p.series.size(); ++i) {
      const plot_series& c = p.series[i];
      s += (i ? ", \\\n     " : "") + detail::gp_quote(c.csv) + " using " + std::to_string(c.x_column) + ":" +
           std::to_string(c.y_column) + " with lines lw 2 title " + detail::gp_quote(c.title);
    }
    s += "\n";
  }
  return s + "unset output\n";
}

// Whether a gnuplot executable is on PATH.
inline bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

// Writes `script_name` into `dir` and runs gnuplot there. Returns an empty string on success, or
// a note saying why no PNG was made (gnuplot absent or failing); the script is kept either way.
inline std::string run_gnuplot(const std::string& dir, const std::string& script_name, const std::vector<plot>& plots) {
  {
    std::ofstream out(dir + "/" + script_name);
    if (!out) throw io_error("cannot open '" + dir + "/" + script_name + "' for writing");
    out << gnuplot_script(plots);
    out.close();
    if (!out) throw io_error("failed writing '" + dir + "/" + script_name + "' (disk full or file system error)");
  }
  if (!gnuplot_available()) {
    return "gnuplot not found: no PNG plots (install gnuplot-nox and run 'gnuplot " + script_name + "' in " + dir + ")";
  }
  const std::string cmd = "cd " + detail::shell_quote(dir) + " && gnuplot " + detail::shell_quote(script_name);
  if (std::system(cmd.c_str()) != 0) return "gnuplot failed on " + dir + "/" + script_name;
  return {};
}

}  // namespace sbfdem::io
