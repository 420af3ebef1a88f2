#pragma once
// Comma-separated tables: a header line of column names, then one row of numbers per line, written
// with 12 significant digits (enough for plots and post-processing, short enough to read).
#include <cstddef>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"

namespace sbfdem::io {

// Writes a CSV file row by row (a time series grows while the run goes on).
class csv_writer {
 public:
  csv_writer(const std::string& path, std::vector<std::string> columns)
      : path_(path), columns_(std::move(columns)), out_(path) {
    if (!out_) throw error("cannot open '" + path + "' for writing");
    out_.precision(12);
    for (std::size_t i = 0; i < columns_.size(); ++i) out_ << (i ? "," : "") << columns_[i];
    out_ << '\n';
  }

  // One row; it must have one value per column.
  void row(const std::vector<double>& values) {
    if (values.size() != columns_.size()) {
      throw invalid_parameter("csv row for '" + path_ + "' has " + std::to_string(values.size()) +
                              " values for " + std::to_string(columns_.size()) + " columns");
    }
    for (std::size_t i = 0; i < values.size(); ++i) out_ << (i ? "," : "") << values[i];
    out_ << '\n';
  }

  void flush() { out_.flush(); }
  const std::string& path() const noexcept { return path_; }
  const std::vector<std::string>& columns() const noexcept { return columns_; }

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::ofstream out_;
};

// A whole table at once.
inline void write_csv(const std::string& path, const std::vector<std::string>& columns,
                      const std::vector<std::vector<double>>& rows) {
  csv_writer w(path, columns);
  for (const std::vector<double>& r : rows) w.row(r);
}

}  // namespace sbfdem::io
