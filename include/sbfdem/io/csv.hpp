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

// Writes a CSV file row by row (a time series grows while the run goes on). Every write is
// checked: a file that cannot be opened or written (a full disk) throws io_error naming it, so no
// output is lost silently. Call close() at the end to see the error of the last buffered rows.
class csv_writer {
 public:
  // A new file with its header line (mode create), or the rows appended to an existing file that
  // has its header already (mode append: a resumed run).
  enum class mode { create, append };

  csv_writer(const std::string& path, std::vector<std::string> columns, mode m = mode::create)
      : path_(path),
        columns_(std::move(columns)),
        out_(path, m == mode::append ? std::ios::out | std::ios::app : std::ios::out | std::ios::trunc) {
    if (!out_) throw io_error("cannot open '" + path + "' for writing");
    out_.precision(12);
    if (m == mode::create) {
      for (std::size_t i = 0; i < columns_.size(); ++i) out_ << (i ? "," : "") << columns_[i];
      out_ << '\n';
    }
    check();
  }

  // One row; it must have one value per column.
  void row(const std::vector<double>& values) {
    if (values.size() != columns_.size()) {
      throw invalid_parameter("csv row for '" + path_ + "' has " + std::to_string(values.size()) + " values for " +
                              std::to_string(columns_.size()) + " columns");
    }
    for (std::size_t i = 0; i < values.size(); ++i) out_ << (i ? "," : "") << values[i];
    out_ << '\n';
    check();
  }

  // Everything written so far reaches the file (throws io_error when it cannot).
  void flush() {
    out_.flush();
    check();
  }
  // Flushes and closes the file (throws io_error when the last rows cannot be written).
  void close() {
    if (!out_.is_open()) return;
    out_.flush();
    check();
    out_.close();
    check();
  }
  const std::string& path() const noexcept { return path_; }
  const std::vector<std::string>& columns() const noexcept { return columns_; }

 private:
  void check() {
    if (!out_) throw io_error("failed writing '" + path_ + "' (disk full or file system error)");
  }

  std::string path_;
  std::vector<std::string> columns_;
  std::ofstream out_;
};

// A whole table at once.
inline void write_csv(const std::string& path, const std::vector<std::string>& columns,
                      const std::vector<std::vector<double>>& rows) {
  csv_writer w(path, columns);
  for (const std::vector<double>& r : rows) w.row(r);
  w.close();
}

}  // namespace sbfdem::io
