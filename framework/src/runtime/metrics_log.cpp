#include "ho2/runtime/metrics_log.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace ho2 {

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  return out;
}

}  // namespace

MetricsLog::MetricsLog(const std::filesystem::path& file, std::vector<std::string> columns, bool resume,
                       double keep_rows_until)
    : columns_(std::move(columns)) {
  std::vector<std::string> kept;
  if (resume && std::filesystem::exists(file)) {
    std::ifstream in(file);
    std::string header;
    std::getline(in, header);
    if (split_csv(header) != columns_)
      throw std::runtime_error(file.string() + " has other columns than this run writes");
    for (std::string line; std::getline(in, line);) {
      const auto cells = split_csv(line);
      if (!cells.empty() && !cells[0].empty() && std::stod(cells[0]) <= keep_rows_until) kept.push_back(line);
    }
  }
  out_.open(file, std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + file.string());
  for (std::size_t i = 0; i < columns_.size(); ++i) out_ << (i ? "," : "") << columns_[i];
  out_ << "\n";
  for (const auto& line : kept) out_ << line << "\n";
  out_.flush();
}

void MetricsLog::write(const std::map<std::string, double>& row) {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i) out_ << ',';
    auto it = row.find(columns_[i]);
    if (it != row.end() && std::isfinite(it->second)) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.9g", it->second);
      out_ << buf;
    }
  }
  out_ << "\n";
  out_.flush();  // a killed run keeps every row written so far
}

std::optional<std::size_t> MetricsTable::find(const std::string& column) const {
  const auto it = std::find(columns.begin(), columns.end(), column);
  if (it == columns.end()) return std::nullopt;
  return static_cast<std::size_t>(it - columns.begin());
}

MetricsTable read_metrics(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  MetricsTable table;
  std::string line;
  if (std::getline(in, line)) table.columns = split_csv(line);
  for (std::size_t row = 2; std::getline(in, line); ++row) {
    const std::vector<std::string> cells = split_csv(line);
    if (cells.size() > table.columns.size())
      throw std::runtime_error(file.string() + ":" + std::to_string(row) + ": more cells than columns");
    // Trailing empty cells leave no trace in split_csv: they stay NaN.
    std::vector<double>& values = table.rows.emplace_back(table.columns.size(), std::nan(""));
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (cells[i].empty()) continue;
      char* end = nullptr;
      values[i] = std::strtod(cells[i].c_str(), &end);
      if (*end != '\0')
        throw std::runtime_error(file.string() + ":" + std::to_string(row) + ": " + table.columns[i] + " is no number: " +
                                 cells[i]);
    }
  }
  return table;
}

ProgressLine::ProgressLine() : tty_(isatty(STDOUT_FILENO) == 1) {}

void ProgressLine::show(const std::string& text) {
  if (tty_) {
    std::cout << '\r' << text;
    if (text.size() < last_width_) std::cout << std::string(last_width_ - text.size(), ' ');
    last_width_ = text.size();
  } else {
    std::cout << text << '\n';
  }
  std::cout.flush();
}

void ProgressLine::finish() {
  if (tty_ && last_width_ > 0) std::cout << '\n';
  last_width_ = 0;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

}  // namespace ho2
