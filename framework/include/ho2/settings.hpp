#pragma once
// Resolved, validated settings handed to a plugin factory. Every key the plugin
// declared in its SettingSpec table is present (defaults filled in) and has the
// declared type, so getters only fail on a programming error in the plugin.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "ho2/abi.hpp"

namespace ho2 {

using SettingValue = std::variant<bool, std::int64_t, double, std::string, std::vector<std::int64_t>,
                                  std::vector<double>, std::vector<std::string>>;

// Thrown when a plugin asks for a key it never declared or with the wrong type.
class SettingsError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

class Settings {
 public:
  Settings() = default;
  explicit Settings(std::string section) : section_(std::move(section)) {}

  void set(const std::string& key, SettingValue value) { values_[key] = std::move(value); }
  bool has(const std::string& key) const { return values_.count(key) != 0; }

  bool get_bool(const std::string& key) const { return get<bool>(key); }
  std::int64_t get_int(const std::string& key) const { return get<std::int64_t>(key); }
  double get_float(const std::string& key) const { return get<double>(key); }
  const std::string& get_string(const std::string& key) const { return get<std::string>(key); }
  const std::vector<std::int64_t>& get_int_list(const std::string& key) const {
    return get<std::vector<std::int64_t>>(key);
  }
  const std::vector<double>& get_float_list(const std::string& key) const { return get<std::vector<double>>(key); }
  const std::vector<std::string>& get_string_list(const std::string& key) const {
    return get<std::vector<std::string>>(key);
  }

  const std::map<std::string, SettingValue>& values() const { return values_; }
  const std::string& section() const { return section_; }

 private:
  template <class V>
  const V& get(const std::string& key) const {
    auto it = values_.find(key);
    if (it == values_.end()) throw SettingsError("setting '" + section_ + "." + key + "' was not declared");
    if (auto* v = std::get_if<V>(&it->second)) return *v;
    throw SettingsError("setting '" + section_ + "." + key + "' read with the wrong type");
  }

  std::string section_;
  std::map<std::string, SettingValue> values_;
};

// Renders a value as a TOML literal (used for the resolved config and `describe`).
std::string to_toml_literal(const SettingValue& value);

}  // namespace ho2
