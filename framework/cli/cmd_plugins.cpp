// `ho2 plugins` and `ho2 describe NAME`.
#include <iomanip>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "ho2/errors.hpp"
#include "ho2/plugin_loader.hpp"
#include "ho2/text.hpp"

namespace ho2 {
namespace {

struct PathOptions {
  std::vector<std::string> paths;
  std::vector<std::filesystem::path> search() const {
    return PluginRegistry::search_path(std::vector<std::filesystem::path>(paths.begin(), paths.end()));
  }
};

std::optional<PluginKind> parse_kind(const std::string& s) {
  for (PluginKind k : {PluginKind::Simulator, PluginKind::PolicyHead, PluginKind::InferenceEngine, PluginKind::Optimizer})
    if (s == kind_name(k)) return k;
  return std::nullopt;
}

}  // namespace

void add_plugins_command(CLI::App& app, Action& action) {
  auto opts = std::make_shared<PathOptions>();
  CLI::App* cmd = app.add_subcommand("plugins", "List every plugin found: kind, name, version, file, description");
  cmd->add_option("--path", opts->paths, "extra plugin folder or file, searched first (repeatable)");
  auto verbose = std::make_shared<bool>(false);
  cmd->add_flag("-v,--verbose", *verbose, "also show the build fingerprint every library must match");
  cmd->callback([&action, opts, verbose] {
    action = [opts, verbose] {
      PluginRegistry registry(opts->search());
      std::cout << "search path:\n";
      for (const auto& p : opts->search()) std::cout << "  " << p.string() << "\n";
      std::cout << "\n" << std::left << std::setw(11) << "KIND" << std::setw(22) << "NAME" << std::setw(9) << "VERSION"
                << "DESCRIPTION\n";
      for (const PluginInfo* p : registry.plugins())
        std::cout << std::setw(10) << kind_name(p->kind) << ' ' << std::setw(21) << p->name << ' ' << std::setw(8)
                  << p->version << ' ' << p->description << "\n"
                  << std::setw(42) << "" << p->file.string() << "\n";
      std::cout << registry.plugins().size() << " plugins\n";
      // A library loads only when its fingerprint equals the framework's.
      if (*verbose) std::cout << "\nbuild fingerprint of libho2.so and every library above:\n  "
                              << describe(framework_fingerprint()) << "\n";
      return kOk;
    };
  });
}

void add_describe_command(CLI::App& app, Action& action) {
  auto opts = std::make_shared<PathOptions>();
  auto name = std::make_shared<std::string>();
  auto kind = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("describe", "Show a plugin's settings with types, defaults, ranges and meanings");
  cmd->add_option("name", *name, "plugin name")->required();
  cmd->add_option("--kind", *kind, "simulator, policy, inference or optimizer (when a name is used by several kinds)")
      ->check(CLI::IsMember({"simulator", "policy", "inference", "optimizer"}));
  cmd->add_option("--path", opts->paths, "extra plugin folder or file, searched first (repeatable)");
  cmd->callback([&action, opts, name, kind] {
    action = [opts, name, kind] {
      PluginRegistry registry(opts->search());
      std::vector<const PluginInfo*> found;
      for (const PluginInfo* p : registry.plugins())
        if (p->name == *name && (kind->empty() || parse_kind(*kind) == p->kind)) found.push_back(p);
      if (found.empty()) {
        std::vector<std::string> names;
        for (const PluginInfo* p : registry.plugins()) names.push_back(p->name);
        throw UnknownPlugin("no " + (kind->empty() ? std::string() : *kind + " ") + "plugin named '" + *name + "'" +
                            did_you_mean(*name, names));
      }
      for (const PluginInfo* p : found) {
        std::cout << kind_name(p->kind) << " '" << p->name << "' " << p->version << ": " << p->description << "\n"
                  << "file: " << p->file.string() << "\n\nsettings:\n";
        for (const SettingInfo& s : p->settings) {
          std::cout << "  " << std::left << std::setw(26) << s.name << std::setw(12) << type_name(s.type)
                    << (s.required ? "(required)" : "= " + s.default_toml) << "\n      " << s.meaning;
          if (s.min < s.max) std::cout << " [range " << s.min << " .. " << s.max << "]";
          if (!s.choices.empty()) {
            std::cout << " [one of:";
            for (const auto& c : s.choices) std::cout << " " << c;
            std::cout << "]";
          }
          std::cout << "\n";
        }
        if (p->settings.empty()) std::cout << "  (none)\n";
        std::cout << "\n";
      }
      return kOk;
    };
  });
}

}  // namespace ho2
