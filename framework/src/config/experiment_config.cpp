// Reading and validating experiment files with toml++ (every node carries its
// file, line and column, which every diagnostic reports).
#include "ho2/experiment_config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <sstream>
#include <string_view>

#include "ho2/text.hpp"

namespace ho2 {
namespace fs = std::filesystem;

namespace {

constexpr const char* kPluginSections[] = {"simulator", "policy", "inference", "optimizer"};
constexpr PluginKind kPluginKinds[] = {PluginKind::Simulator, PluginKind::PolicyHead, PluginKind::InferenceEngine,
                                       PluginKind::Optimizer};

// Collects diagnostics; knows which keys came from --set so it can say so.
class Diagnostics {
 public:
  explicit Diagnostics(std::string file) : file_(std::move(file)) {}

  void add(const toml::node* node, const std::string& key, const std::string& message) {
    add(node ? &node->source() : nullptr, key, message);
  }
  // At a source region (a key's, for unknown keys: that is where the typo is).
  void add(const toml::source_region* where, const std::string& key, const std::string& message) {
    list_.push_back(at(where, key, message));
  }
  // Remembers where `key` was written, for checks after loading (ExperimentConfig::places).
  void note_place(const toml::node& node, const std::string& key) { places_[key] = at(&node.source(), key, ""); }
  // A problem without a place in the file (a missing file, a plugin's own default).
  void add_unplaced(const std::string& key, const std::string& message) {
    add(static_cast<const toml::source_region*>(nullptr), key, message);
  }
  void mark_override(const std::string& key, const std::string& text) { overrides_[key] = text; }
  bool empty() const { return list_.empty(); }
  [[noreturn]] void raise() { throw ConfigError(std::move(list_)); }
  void raise_if_any() {
    if (!list_.empty()) raise();
  }
  std::map<std::string, ConfigDiagnostic> take_places() { return std::move(places_); }

 private:
  ConfigDiagnostic at(const toml::source_region* where, const std::string& key, const std::string& message) const {
    ConfigDiagnostic d;
    d.key = key;
    d.message = message;
    auto o = overrides_.find(key);
    if (o != overrides_.end()) {
      d.file = "--set " + o->second;
    } else {
      d.file = file_;
      if (where != nullptr && where->begin) {
        d.line = static_cast<int>(where->begin.line);
        d.column = static_cast<int>(where->begin.column);
      }
    }
    return d;
  }

  std::string file_;
  std::map<std::string, std::string> overrides_;
  std::vector<ConfigDiagnostic> list_;
  std::map<std::string, ConfigDiagnostic> places_;
};

std::string toml_type(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "bool";
    default: return "date/time";
  }
}

bool bounded(const SettingInfo& s) { return s.min < s.max; }

std::string range_text(const SettingInfo& s) {
  std::ostringstream os;
  os << "[" << s.min << ", " << s.max << "]";
  return os.str();
}

std::string choices_text(const SettingInfo& s) {
  std::string out;
  for (const auto& c : s.choices) out += (out.empty() ? "" : ", ") + ("'" + c + "'");
  return out;
}

// Converts TOML nodes to one declared setting's type, reporting every problem (a
// list reports each bad element).
class SettingConverter {
 public:
  SettingConverter(const SettingInfo& s, const std::string& key, Diagnostics& diag) : s_(s), key_(key), diag_(diag) {}

  bool convert(const toml::node& node, SettingValue& out) const {
    switch (s_.type) {
      case SettingType::Bool:
        if (!node.is_boolean()) return wrong_type(node);
        out = node.as_boolean()->get();
        return true;
      case SettingType::Int: return scalar<std::int64_t>(node, out, &SettingConverter::integer);
      case SettingType::Float: return scalar<double>(node, out, &SettingConverter::number);
      case SettingType::String: return scalar<std::string>(node, out, &SettingConverter::string);
      case SettingType::IntList: return list<std::int64_t>(node, out, &SettingConverter::integer);
      case SettingType::FloatList: return list<double>(node, out, &SettingConverter::number);
      case SettingType::StringList: return list<std::string>(node, out, &SettingConverter::string);
    }
    return false;
  }

 private:
  template <class E>
  using Element = bool (SettingConverter::*)(const toml::node&, E&) const;

  template <class E>
  bool scalar(const toml::node& node, SettingValue& out, Element<E> element) const {
    E value{};
    if (!(this->*element)(node, value)) return false;
    out = std::move(value);
    return true;
  }
  template <class E>
  bool list(const toml::node& node, SettingValue& out, Element<E> element) const {
    if (!node.is_array()) return wrong_type(node);
    bool ok = true;
    std::vector<E> values;
    for (const toml::node& e : *node.as_array()) {
      E value{};
      ok = (this->*element)(e, value) && ok;
      values.push_back(std::move(value));
    }
    out = std::move(values);
    return ok;
  }

  bool integer(const toml::node& n, std::int64_t& v) const {
    if (!n.is_integer()) return wrong_type(n);
    v = n.as_integer()->get();
    return in_range(static_cast<double>(v), n);
  }
  bool number(const toml::node& n, double& v) const {
    if (!n.is_number()) return wrong_type(n);
    v = n.is_integer() ? static_cast<double>(n.as_integer()->get()) : n.as_floating_point()->get();
    return in_range(v, n);
  }
  bool string(const toml::node& n, std::string& v) const {
    if (!n.is_string()) return wrong_type(n);
    v = n.as_string()->get();
    if (s_.choices.empty() || std::find(s_.choices.begin(), s_.choices.end(), v) != s_.choices.end()) return true;
    diag_.add(&n, key_, "'" + v + "' is not one of " + choices_text(s_) + did_you_mean(v, s_.choices));
    return false;
  }
  bool in_range(double v, const toml::node& at) const {
    if (!std::isfinite(v)) {
      diag_.add(&at, key_, "value must be finite");
      return false;
    }
    if (bounded(s_) && (v < s_.min || v > s_.max)) {
      std::ostringstream os;
      os << "value " << v << " is out of range " << range_text(s_);
      diag_.add(&at, key_, os.str());
      return false;
    }
    return true;
  }
  bool wrong_type(const toml::node& at) const {
    diag_.add(&at, key_, std::string("expected ") + type_name(s_.type) + ", got " + toml_type(at));
    return false;
  }

  const SettingInfo& s_;
  const std::string& key_;
  Diagnostics& diag_;
};

// toml++ recurses once per level of a dotted key or table header, parsing it and
// destroying it, without the bound it keeps for nested arrays and inline tables
// (TOML_MAX_NESTED_VALUES = 256): some 20,000 levels overflow the stack. An
// experiment file's key paths have one part, so more than 17 parts are refused
// before parsing; with the nesting bound that keeps any tree under 5,000 levels.
constexpr std::size_t kMaxKeyDots = 16;

// The index of the last character of the string that opens at `open` (a basic or
// literal string, single- or multi-line). A single-line string ends at the latest
// at its line's end, as it does for toml++ (an error there).
std::size_t string_end(std::string_view text, std::size_t open) {
  const char quote = text[open];
  const bool multi_line = text.substr(open, 3) == std::string(3, quote);
  const std::string_view closer = text.substr(open, multi_line ? 3 : 1);
  for (std::size_t i = open + closer.size(); i < text.size(); ++i) {
    if (quote == '"' && text[i] == '\\') ++i;  // an escape: the next character is content
    else if (text.substr(i, closer.size()) == closer) return i + closer.size() - 1;
    else if (!multi_line && text[i] == '\n') return i - 1;
  }
  return text.size() - 1;
}

// The most '.' between two characters that end a key or a value ([ ] { } , = or a
// line's end), outside strings and comments: the longest key path less one (a
// float or a time has one '.').
std::size_t longest_dotted_run(std::string_view text) {
  std::size_t longest = 0, dots = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"' || c == '\'') {
      i = string_end(text, i);
    } else if (c == '#') {
      i = std::min(text.find('\n', i), text.size()) - 1;  // the line's end resets the count next
    } else if (c == '.') {
      longest = std::max(longest, ++dots);
    } else if (std::string_view("[]{},=\n").find(c) != std::string_view::npos) {
      dots = 0;
    }
  }
  return longest;
}

toml::table parse_toml(std::string_view text, std::string_view source = {}) {
  if (longest_dotted_run(text) > kMaxKeyDots) {
    const std::string what =
        "a key path of more than " + std::to_string(kMaxKeyDots + 1) + " parts: no experiment file nests this deep";
    throw toml::parse_error(what.c_str(), toml::source_position{1, 1});
  }
  return toml::parse(text, source);
}

// Parses a TOML value literal ("256", "[1, 2]", "\"x\"").
toml::table parse_literal(const std::string& text) { return parse_toml("v = " + text); }

// Well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing past U+10FFFF).
bool is_utf8(std::string_view s) {
  static constexpr std::uint32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};  // by sequence length
  for (std::size_t i = 0; i < s.size();) {
    const auto lead = static_cast<unsigned char>(s[i]);
    const std::size_t length = lead < 0x80            ? 1
                               : (lead >> 5) == 0x6   ? 2
                               : (lead >> 4) == 0xE   ? 3
                               : (lead >> 3) == 0x1E  ? 4
                                                      : 0;  // a continuation byte or 0xF8..0xFF
    if (length == 0 || length > s.size() - i) return false;
    std::uint32_t code = length == 1 ? lead : lead & (0x7Fu >> length);
    for (std::size_t k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(s[i + k]);
      if ((next >> 6) != 0x2) return false;
      code = (code << 6) | (next & 0x3Fu);
    }
    if (code < kSmallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    i += length;
  }
  return true;
}

// An override's value: a TOML value literal, or else the text as a string, so
// `--set simulator.task=hopper` works unquoted; nullopt when it is neither (a TOML
// string holds UTF-8 only, and the run's config.toml must read back).
std::optional<toml::table> parse_override_value(const std::string& text) {
  try {
    return parse_literal(text);
  } catch (const toml::parse_error&) {
    if (!is_utf8(text)) return std::nullopt;
    toml::table t;
    t.insert("v", text);
    return t;
  }
}

// The plugins (other than the section's own) whose schema declares a key: a
// setting left over from swapping plugins with --set names where it belongs.
using KeyOwners = std::function<std::vector<std::string>(const std::string& key)>;

// Validates one section against its schema; unknown keys are errors.
Settings resolve_table(const toml::table* table, const SettingSchema& schema, const std::string& section,
                       const std::vector<std::string>& ignored_keys, Diagnostics& diag,
                       const KeyOwners& owners = {}) {
  Settings settings(section);
  std::vector<std::string> names;
  for (const auto& s : schema) names.push_back(s.name);
  std::vector<std::string> suggestions = names;
  suggestions.insert(suggestions.end(), ignored_keys.begin(), ignored_keys.end());
  if (table != nullptr) {
    for (const auto& [k, v] : *table) {
      const std::string key(k.str());
      if (std::find(ignored_keys.begin(), ignored_keys.end(), key) != ignored_keys.end()) continue;
      if (std::find(names.begin(), names.end(), key) != names.end()) continue;
      const std::vector<std::string> others = owners ? owners(key) : std::vector<std::string>{};
      if (others.empty()) {
        diag.add(&k.source(), section + "." + key, "unknown setting" + did_you_mean(key, suggestions));
      } else {
        std::string list;
        for (const auto& o : others) list += (list.empty() ? "'" : ", '") + o + "'";
        const toml::node* own = table->get("plugin");
        const std::string mine = own != nullptr && own->is_string() ? own->as_string()->get() : section;
        diag.add(&k.source(), section + "." + key, "belongs to " + list + ", not '" + mine + "'");
      }
    }
  }
  for (const auto& s : schema) {
    const std::string key = section + "." + s.name;
    const toml::node* node = table ? table->get(s.name) : nullptr;
    SettingValue value;
    if (node != nullptr) {
      diag.note_place(*node, key);
      if (SettingConverter(s, key, diag).convert(*node, value)) settings.set(s.name, std::move(value));
    } else if (s.required) {
      diag.add(table, key, std::string("missing required setting (") + type_name(s.type) + ": " + s.meaning + ")");
    } else {
      // A default that does not satisfy its own schema is a bug of the plugin; say so.
      try {
        const toml::table t = parse_literal(s.default_toml);
        Diagnostics local("default of " + key);
        if (SettingConverter(s, key, local).convert(*t.get("v"), value)) settings.set(s.name, std::move(value));
        else diag.add_unplaced(key, "the plugin's default '" + s.default_toml + "' does not fit its own schema");
      } catch (const toml::parse_error&) {
        diag.add_unplaced(key, "the plugin's default '" + s.default_toml + "' is not a TOML value");
      }
    }
  }
  return settings;
}

// Applies "section.key=value" overrides onto the parsed file.
void apply_overrides(toml::table& root, const std::vector<std::string>& overrides, Diagnostics& diag) {
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    const auto dot = o.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq) {
      diag.add_unplaced("", "'--set " + o + "' must look like section.key=value");
      continue;
    }
    const std::string section = o.substr(0, dot), key = o.substr(dot + 1, eq - dot - 1), text = o.substr(eq + 1);
    diag.mark_override(section + "." + key, o);
    std::optional<toml::table> value = parse_override_value(text);
    if (!value) {
      diag.add_unplaced(section + "." + key, "the value is neither TOML nor UTF-8 text");
      continue;
    }
    if (!root.contains(section)) root.insert(section, toml::table{});
    toml::table* t = root.get(section)->as_table();
    if (t == nullptr) {
      diag.add(root.get(section), section, "is not a table");
      continue;
    }
    t->insert_or_assign(key, std::move(*value->get("v")));
  }
}

void write_section(std::ostringstream& out, const std::string& section, const std::string& plugin,
                   const Settings& settings) {
  out << "[" << section << "]\n";
  if (!plugin.empty()) out << "plugin = \"" << plugin << "\"\n";
  for (const auto& [k, v] : settings.values()) out << k << " = " << to_toml_literal(v) << "\n";
  out << "\n";
}

}  // namespace

namespace {

toml::table parse_or_raise(const fs::path& file, const std::string& text) {
  try {
    return parse_toml(text, file.string());
  } catch (const toml::parse_error& e) {
    ConfigDiagnostic d;
    d.file = file.string();
    d.line = static_cast<int>(e.source().begin.line);
    d.column = static_cast<int>(e.source().begin.column);
    d.message = "TOML syntax error: " + std::string(e.description());
    throw ConfigError({d});
  }
}

ExperimentConfig load_parsed(toml::table root, const fs::path& file, const std::vector<std::string>& overrides);

}  // namespace

ExperimentConfig load_experiment(const fs::path& file, const std::vector<std::string>& overrides) {
  if (!fs::exists(file)) throw ConfigError({{file.string(), 0, 0, "", "experiment file does not exist"}});
  std::ifstream in(file, std::ios::binary);
  if (!in || fs::is_directory(file)) throw ConfigError({{file.string(), 0, 0, "", "experiment file cannot be read"}});
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return load_parsed(parse_or_raise(file, text), file, overrides);
}

ExperimentConfig load_experiment_text(const std::string& text, const fs::path& source,
                                      const std::vector<std::string>& overrides) {
  return load_parsed(parse_or_raise(source, text), source, overrides);
}

namespace {

ExperimentConfig load_parsed(toml::table root, const fs::path& file, const std::vector<std::string>& overrides) {
  Diagnostics diag(file.string());
  apply_overrides(root, overrides, diag);

  ExperimentConfig config;
  config.file = file;
  std::vector<std::string> sections = {"experiment", "plugins", "runner", "transfer"};
  sections.insert(sections.end(), std::begin(kPluginSections), std::end(kPluginSections));
  for (const auto& [k, v] : root) {
    const std::string key(k.str());
    if (std::find(sections.begin(), sections.end(), key) == sections.end())
      diag.add(&k.source(), key, "unknown section" + did_you_mean(key, sections));
    else if (!v.is_table())
      diag.add(&v, key, "must be a table ([" + key + "])");
  }

  config.experiment = resolve_table(root["experiment"].as_table(), experiment_schema(), "experiment", {}, diag);
  config.runner = resolve_table(root["runner"].as_table(), runner_schema(), "runner", {}, diag);
  config.transfer = resolve_table(root["transfer"].as_table(), transfer_schema(), "transfer", {}, diag);

  // [plugins] paths are relative to the experiment file.
  if (const toml::table* plugins = root["plugins"].as_table()) {
    for (const auto& [k, v] : *plugins) {
      const std::string key(k.str());
      if (key != "paths") {
        diag.add(&k.source(), "plugins." + key, "unknown setting" + did_you_mean(key, {"paths"}));
        continue;
      }
      const toml::array* paths = v.as_array();
      if (paths == nullptr) {
        diag.add(&v, "plugins.paths", "expected a list of strings, got " + toml_type(v));
        continue;
      }
      for (const toml::node& p : *paths) {
        if (!p.is_string()) {
          diag.add(&p, "plugins.paths", "expected a string, got " + toml_type(p));
          continue;
        }
        fs::path path(p.as_string()->get());
        config.plugin_paths.push_back(path.is_absolute() ? path : file.parent_path() / path);
      }
    }
  }

  config.registry = std::make_shared<PluginRegistry>(PluginRegistry::search_path(config.plugin_paths));

  PluginSection* targets[] = {&config.simulator, &config.policy, &config.inference, &config.optimizer};
  for (std::size_t i = 0; i < std::size(kPluginSections); ++i) {
    const std::string section = kPluginSections[i];
    const toml::table* table = root[section].as_table();
    const toml::node* plugin = table ? table->get("plugin") : nullptr;
    if (plugin == nullptr) {
      diag.add(table, section + ".plugin", std::string("missing: name the ") + kind_name(kPluginKinds[i]) + " plugin");
      continue;
    }
    if (!plugin->is_string()) {
      diag.add(plugin, section + ".plugin", "expected string, got " + toml_type(*plugin));
      continue;
    }
    const std::string name = plugin->as_string()->get();
    try {
      const PluginInfo& info = config.registry->info(kPluginKinds[i], name);
      targets[i]->plugin = name;
      const KeyOwners owners = [&, kind = kPluginKinds[i]](const std::string& key) {
        std::vector<std::string> found;
        for (const PluginInfo* other : config.registry->plugins(kind))
          if (other->name != name && std::any_of(other->settings.begin(), other->settings.end(),
                                                 [&](const auto& spec) { return spec.name == key; }))
            found.push_back(other->name);
        return found;
      };
      targets[i]->settings = resolve_table(table, info.settings, section, {"plugin"}, diag, owners);
    } catch (const UnknownPlugin& e) {
      diag.add(plugin, section + ".plugin", e.what());
    }
  }
  diag.raise_if_any();
  config.places = diag.take_places();
  return config;
}

}  // namespace

Settings resolve_settings(const SettingSchema& schema, const std::string& section,
                          const std::vector<std::string>& assignments) {
  Diagnostics diag("--set");
  toml::table table;
  for (const auto& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) {
      diag.add_unplaced(a, "must look like key=value");
      continue;
    }
    const std::string key = a.substr(0, eq);
    diag.mark_override(section + "." + key, a);
    std::optional<toml::table> value = parse_override_value(a.substr(eq + 1));
    if (!value) {
      diag.add_unplaced(section + "." + key, "the value is neither TOML nor UTF-8 text");
      continue;
    }
    table.insert_or_assign(key, std::move(*value->get("v")));
  }
  Settings settings = resolve_table(&table, schema, section, {}, diag);
  diag.raise_if_any();
  return settings;
}

ConfigDiagnostic ExperimentConfig::diagnostic(const std::string& key, std::string message) const {
  const auto at = places.find(key);
  ConfigDiagnostic d = at != places.end() ? at->second : ConfigDiagnostic{file.string(), 0, 0, key, ""};
  d.message = std::move(message);
  return d;
}

std::string ExperimentConfig::resolved_toml() const {
  std::ostringstream out;
  out << "# Resolved experiment: every setting with its value (defaults filled in).\n";
  out << "# Source: " << file.string() << "\n\n";
  write_section(out, "experiment", "", experiment);
  if (!plugin_paths.empty()) {
    out << "[plugins]\npaths = [";
    for (std::size_t i = 0; i < plugin_paths.size(); ++i)
      out << (i ? ", " : "") << to_toml_literal(fs::absolute(plugin_paths[i]).string());
    out << "]\n\n";
  }
  write_section(out, "simulator", simulator.plugin, simulator.settings);
  write_section(out, "policy", policy.plugin, policy.settings);
  write_section(out, "inference", inference.plugin, inference.settings);
  write_section(out, "optimizer", optimizer.plugin, optimizer.settings);
  write_section(out, "runner", "", runner);
  write_section(out, "transfer", "", transfer);
  return out.str();
}

}  // namespace ho2
