#pragma once
// metrics.csv: one header row, then one row per log interval. Columns are fixed
// when the run starts (docs/experiments.md, "metrics.csv columns"); a value a row lacks (an
// evaluation that did not run, a metric before learning starts) is an empty cell.
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ho2 {

class MetricsLog {
 public:
  // `keep_rows_until`: on resume, rows with env_steps beyond it (written after the
  // checkpoint the run resumes from) are dropped so the file continues cleanly.
  MetricsLog(const std::filesystem::path& file, std::vector<std::string> columns, bool resume,
             double keep_rows_until = 0);
  void write(const std::map<std::string, double>& row);
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::vector<std::string> columns_;
  std::ofstream out_;
};

// metrics.csv read back: its columns and, per row, every column's value (NaN where
// the cell is empty).
struct MetricsTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  // The index of `column` in `columns`, or none.
  std::optional<std::size_t> find(const std::string& column) const;
};
// Throws std::runtime_error when the file cannot be read or a cell is no number.
MetricsTable read_metrics(const std::filesystem::path& file);

// The one-line progress display: rewritten in place on a terminal, plain lines
// otherwise (logs, CI).
class ProgressLine {
 public:
  ProgressLine();
  void show(const std::string& text);
  void finish();

 private:
  bool tty_;
  std::size_t last_width_ = 0;
};

// "1h02m", "4m05s", "12s".
std::string format_duration(double seconds);

}  // namespace ho2
