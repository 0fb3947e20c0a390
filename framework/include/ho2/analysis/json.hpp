#pragma once
// The little JSON that analysis.json needs, written and read back by `ho2 analyze
// --compare`: null, booleans, numbers, strings, arrays and objects (keys kept in
// order). A hand-written reader of a page is less than a new dependency.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace ho2 {

class JsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Json {
 public:
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;  // in insertion order

  Json() = default;  // null
  Json(std::nullptr_t) {}
  Json(bool b) : value_(b) {}
  Json(double d) : value_(d) {}
  Json(int i) : value_(static_cast<double>(i)) {}
  Json(std::int64_t i) : value_(static_cast<double>(i)) {}
  Json(const char* s) : value_(std::string(s)) {}
  Json(std::string s) : value_(std::move(s)) {}
  Json(Array a) : value_(std::move(a)) {}
  Json(Object o) : value_(std::move(o)) {}

  bool is_null() const { return std::holds_alternative<std::monostate>(value_); }
  bool as_bool() const { return get<bool>("a boolean"); }
  double as_number() const { return get<double>("a number"); }
  const std::string& as_string() const { return get<std::string>("a string"); }
  const Array& as_array() const { return get<Array>("an array"); }
  const Object& as_object() const { return get<Object>("an object"); }

  // The member `key` of an object (JsonError when absent).
  const Json& operator[](const std::string& key) const;
  // Adds a member to an object (a null value becomes an empty object).
  Json& set(const std::string& key, Json value);

  // Two-space indented text; integral numbers exact, others with 9 significant digits.
  std::string dump() const;
  // Throws JsonError naming the offset of the first problem.
  static Json parse(std::string_view text);

 private:
  template <class T>
  const T& get(const char* what) const {
    if (auto* v = std::get_if<T>(&value_)) return *v;
    throw JsonError(std::string("JSON value is not ") + what);
  }
  void dump(std::string& out, int indent) const;

  std::variant<std::monostate, bool, double, std::string, Array, Object> value_;
};

}  // namespace ho2
