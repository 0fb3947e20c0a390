#include "ho2/errors.hpp"

#include <sstream>

namespace ho2 {

// Built with a stream: GCC 12 warns falsely (-Wrestrict) on chains of string +.
std::string ConfigDiagnostic::format() const {
  std::ostringstream out;
  out << file;
  if (line > 0) out << ':' << line << ':' << column;
  out << ": ";
  if (!key.empty()) out << key << ": ";
  out << message;
  return out.str();
}

namespace {
std::string join(const std::vector<ConfigDiagnostic>& ds) {
  std::ostringstream out;
  for (std::size_t i = 0; i < ds.size(); ++i) out << (i ? "\n" : "") << ds[i].format();
  return out.str();
}
}  // namespace

ConfigError::ConfigError(std::vector<ConfigDiagnostic> diagnostics)
    : Error(join(diagnostics)), diagnostics_(std::move(diagnostics)) {}

}  // namespace ho2
