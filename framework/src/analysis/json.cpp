#include "ho2/analysis/json.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ho2 {

const Json& Json::operator[](const std::string& key) const {
  for (const auto& [k, v] : as_object())
    if (k == key) return v;
  throw JsonError("JSON object has no member '" + key + "'");
}

Json& Json::set(const std::string& key, Json value) {
  if (is_null()) value_ = Object{};
  auto* object = std::get_if<Object>(&value_);
  if (!object) throw JsonError("JSON value is not an object");
  object->emplace_back(key, std::move(value));
  return object->back().second;
}

namespace {

void dump_string(std::string& out, const std::string& s) {
  out += '"';
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  out += '"';
}

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  Json document() {
    Json value = parse_value();
    skip_space();
    if (pos_ != text_.size()) fail("text after the JSON value");
    return value;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw JsonError("JSON: " + what + " at offset " + std::to_string(pos_));
  }
  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\n' || text_[pos_] == '\t' || text_[pos_] == '\r'))
      ++pos_;
  }
  bool take(char c) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!take(c)) fail(std::string("expected '") + c + "'");
  }
  bool take_word(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  Json parse_value() {
    skip_space();
    if (pos_ >= text_.size()) fail("unexpected end");
    const char c = text_[pos_];
    if (c == '{') return parse_object();
    if (c == '[') return parse_array();
    if (c == '"') return parse_string();
    if (take_word("null")) return Json();
    if (take_word("true")) return Json(true);
    if (take_word("false")) return Json(false);
    return parse_number();
  }

  Json parse_object() {
    expect('{');
    Json::Object object;
    if (take('}')) return object;
    do {
      skip_space();
      std::string key = parse_string().as_string();
      expect(':');
      object.emplace_back(std::move(key), parse_value());
    } while (take(','));
    expect('}');
    return object;
  }

  Json parse_array() {
    expect('[');
    Json::Array array;
    if (take(']')) return array;
    do array.push_back(parse_value());
    while (take(','));
    expect(']');
    return array;
  }

  Json parse_string() {
    if (pos_ >= text_.size() || text_[pos_] != '"') fail("expected a string");
    ++pos_;
    std::string s;
    while (pos_ < text_.size() && text_[pos_] != '"') {
      char c = text_[pos_++];
      if (c == '\\') {
        if (pos_ >= text_.size()) break;
        const char e = text_[pos_++];
        if (e == 'n') c = '\n';
        else if (e == 't') c = '\t';
        else if (e == 'r') c = '\r';
        else if (e == 'b') c = '\b';
        else if (e == 'f') c = '\f';
        else if (e == 'u') {
          // Only what dump() writes: code points below 0x80.
          if (pos_ + 4 > text_.size()) fail("short \\u escape");
          const long code = std::strtol(std::string(text_.substr(pos_, 4)).c_str(), nullptr, 16);
          if (code >= 0x80) fail("\\u escape beyond ASCII");
          c = static_cast<char>(code);
          pos_ += 4;
        } else c = e;
      }
      s += c;
    }
    if (pos_ >= text_.size()) fail("unterminated string");
    ++pos_;
    return s;
  }

  Json parse_number() {
    const std::string rest(text_.substr(pos_, 64));
    char* end = nullptr;
    const double d = std::strtod(rest.c_str(), &end);
    if (end == rest.c_str()) fail("expected a value");
    pos_ += static_cast<std::size_t>(end - rest.c_str());
    return d;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace

void Json::dump(std::string& out, int indent) const {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' '), close(static_cast<std::size_t>(indent), ' ');
  if (is_null()) {
    out += "null";
  } else if (auto* b = std::get_if<bool>(&value_)) {
    out += *b ? "true" : "false";
  } else if (auto* d = std::get_if<double>(&value_)) {
    if (!std::isfinite(*d)) {
      out += "null";  // JSON has no NaN or infinity
    } else {
      // Counts stay exact integers; other numbers keep 9 significant digits.
      char buf[32];
      if (*d == std::floor(*d) && std::abs(*d) < 9e15) std::snprintf(buf, sizeof buf, "%.0f", *d);
      else std::snprintf(buf, sizeof buf, "%.9g", *d);
      out += buf;
    }
  } else if (auto* s = std::get_if<std::string>(&value_)) {
    dump_string(out, *s);
  } else if (auto* a = std::get_if<Array>(&value_)) {
    // Arrays of plain values stay on one line: point lists remain readable.
    bool flat = true;
    for (const Json& v : *a) flat = flat && !std::holds_alternative<Array>(v.value_) && !std::holds_alternative<Object>(v.value_);
    out += '[';
    for (std::size_t i = 0; i < a->size(); ++i) {
      out += i ? (flat ? ", " : ",\n" + pad) : (flat ? "" : "\n" + pad);
      (*a)[i].dump(out, indent + 2);
    }
    if (!flat && !a->empty()) out += "\n" + close;
    out += ']';
  } else {
    const Object& o = std::get<Object>(value_);
    out += '{';
    for (std::size_t i = 0; i < o.size(); ++i) {
      out += (i ? ",\n" : "\n") + pad;
      dump_string(out, o[i].first);
      out += ": ";
      o[i].second.dump(out, indent + 2);
    }
    if (!o.empty()) out += "\n" + close;
    out += '}';
  }
}

std::string Json::dump() const {
  std::string out;
  dump(out, 0);
  out += '\n';
  return out;
}

Json Json::parse(std::string_view text) { return Parser(text).document(); }

}  // namespace ho2
