// Experiment files: every error names file, line, column and key, with "did you
// mean"; all errors of a file come at once; --set overrides; resolved output.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ho2/errors.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/text.hpp"

namespace fs = std::filesystem;
using namespace ho2;

namespace {

const std::string kPluginDir = std::string(HO2_TEST_PLUGIN_DIR) + "/good_sim";

// Writes an experiment whose simulator section is `sim` (the tiny test plugin).
fs::path write_experiment(const std::string& name, const std::string& experiment, const std::string& sim) {
  const fs::path file = fs::temp_directory_path() / ("ho2_test_" + name + ".toml");
  std::ofstream out(file);
  out << "[experiment]\n" << experiment << "\n\n[plugins]\npaths = [\"" << kPluginDir << "\"]\n\n[simulator]\n" << sim << "\n";
  return file;
}

std::vector<ConfigDiagnostic> diagnostics_of(const fs::path& file, const std::vector<std::string>& overrides = {}) {
  try {
    load_experiment(file, overrides);
  } catch (const ConfigError& e) {
    return e.diagnostics();
  }
  return {};
}

const ConfigDiagnostic* find(const std::vector<ConfigDiagnostic>& ds, const std::string& key) {
  for (const auto& d : ds)
    if (d.key == key) return &d;
  return nullptr;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("did-you-mean finds close names only") {
  CHECK(edit_distance("kitten", "sitting") == 3);
  CHECK(closest_matches("sed", {"seed", "name", "output"}) == std::vector<std::string>{"seed"});
  CHECK(closest_matches("xyz", {"seed", "name"}).empty());
  CHECK(did_you_mean("torsoo", {"torso", "head"}) == " (did you mean 'torso'?)");
}

TEST_CASE("a misspelled key names line, column, key path and the suggestion") {
  const auto file = write_experiment("misspelled", "name = \"t\"\nsed = 3", "plugin = \"tiny\"\ntarget = 1.0");
  const auto ds = diagnostics_of(file);
  const ConfigDiagnostic* d = find(ds, "experiment.sed");
  REQUIRE(d != nullptr);
  CHECK(d->file == file.string());
  CHECK(d->line == 3);
  CHECK(d->column == 1);
  CHECK(contains(d->message, "unknown setting"));
  CHECK(contains(d->message, "did you mean 'seed'"));
  CHECK(contains(d->format(), file.string() + ":3:1: experiment.sed: unknown setting"));
}

TEST_CASE("every error of a file is reported at once") {
  const auto file = write_experiment("many",
                                     "name = \"t\"\nseed = \"three\"",  // wrong type
                                     "plugin = \"tiny\"\n"
                                     "steps = 5000\n"         // out of range
                                     "mode = \"fsat\"\n"      // not a choice
                                     "sizes = [4, 100]\n"     // list element out of range
                                     "gian = 0.1\n");         // unknown, and target missing
  const auto ds = diagnostics_of(file);
  REQUIRE(find(ds, "experiment.seed") != nullptr);
  CHECK(contains(find(ds, "experiment.seed")->message, "expected int, got string"));
  REQUIRE(find(ds, "simulator.steps") != nullptr);
  CHECK(contains(find(ds, "simulator.steps")->message, "out of range [1, 1000]"));
  CHECK(find(ds, "simulator.steps")->line == 10);
  REQUIRE(find(ds, "simulator.mode") != nullptr);
  CHECK(contains(find(ds, "simulator.mode")->message, "did you mean 'fast'"));
  REQUIRE(find(ds, "simulator.sizes") != nullptr);
  CHECK(find(ds, "simulator.sizes")->column == 13);  // the offending element
  REQUIRE(find(ds, "simulator.gian") != nullptr);
  CHECK(contains(find(ds, "simulator.gian")->message, "did you mean 'gain'"));
  REQUIRE(find(ds, "simulator.target") != nullptr);
  CHECK(contains(find(ds, "simulator.target")->message, "missing required setting"));
}

TEST_CASE("unknown sections and plugin names are reported with suggestions") {
  const auto file = write_experiment("sections", "name = \"t\"\n\n[runer]\nmode = \"sync\"", "plugin = \"tinyy\"");
  const auto ds = diagnostics_of(file);
  REQUIRE(find(ds, "runer") != nullptr);
  CHECK(contains(find(ds, "runer")->message, "did you mean 'runner'"));
  REQUIRE(find(ds, "simulator.plugin") != nullptr);
  CHECK(contains(find(ds, "simulator.plugin")->message, "did you mean 'tiny'"));
  // The policy, inference and optimizer sections are missing.
  CHECK(find(ds, "policy.plugin") != nullptr);
  CHECK(find(ds, "optimizer.plugin") != nullptr);
}

TEST_CASE("a TOML syntax error has its position") {
  const fs::path file = fs::temp_directory_path() / "ho2_test_syntax.toml";
  std::ofstream(file) << "[experiment]\nname = \"t\nseed = 1\n";
  const auto ds = diagnostics_of(file);
  REQUIRE(ds.size() == 1);
  CHECK(ds[0].line == 2);
  CHECK(contains(ds[0].message, "TOML syntax error"));
}

TEST_CASE("--set overrides are validated and named as the source") {
  const auto file = write_experiment("override", "name = \"t\"", "plugin = \"tiny\"\ntarget = 1.0");
  const auto ds = diagnostics_of(file, {"simulator.steps=0", "simulator.mode=slow", "runner.actorz=2"});
  REQUIRE(find(ds, "simulator.steps") != nullptr);
  CHECK(find(ds, "simulator.steps")->file == "--set simulator.steps=0");
  CHECK(find(ds, "simulator.mode") == nullptr);  // a bare word is a string, and valid
  REQUIRE(find(ds, "runner.actorz") != nullptr);
  CHECK(contains(find(ds, "runner.actorz")->message, "did you mean 'actors'"));
}

TEST_CASE("resolve_settings fills defaults and applies key=value") {
  constexpr SettingSpec specs[] = {
      {"steps", SettingType::Int, "10", 1, 100, "episode length", nullptr},
      {"torso", SettingType::IntList, "[256, 256]", 1, 4096, "layer sizes", nullptr},
      {"groups", SettingType::StringList, "[]", 0, 0, "observation groups", nullptr},
  };
  const SettingSchema schema = make_schema(specs, 3);
  const Settings s = resolve_settings(schema, "policy", {"steps=20", "groups=[\"proprio\"]"});
  CHECK(s.get_int("steps") == 20);
  CHECK(s.get_int_list("torso") == std::vector<std::int64_t>{256, 256});
  CHECK(s.get_string_list("groups") == std::vector<std::string>{"proprio"});
  CHECK_THROWS_AS(resolve_settings(schema, "policy", {"step=3"}), ConfigError);
  CHECK_THROWS_AS(resolve_settings(schema, "policy", {"torso=[0]"}), ConfigError);
}

TEST_CASE("a valid simulator and experiment section raise no diagnostics of their own") {
  // Only the framework sections and the simulator are checked here; the other
  // sections' plugins come from the build and are exercised by the config tests of
  // configs/.
  const auto file = write_experiment("valid", "name = \"t\"\nseed = 7", "plugin = \"tiny\"\ntarget = 0.25");
  const auto ds = diagnostics_of(file);
  for (const auto& d : ds) {
    CHECK(d.key.rfind("simulator.", 0) != 0);
    CHECK(d.key.rfind("experiment.", 0) != 0);
  }
}

TEST_CASE("a setting of another plugin of the same kind names the plugin it belongs to") {
  const fs::path file = fs::path(HO2_CONFIG_DIR) / "pointmass.toml";  // an options policy with num_options
  const auto ds = diagnostics_of(file, {"policy.plugin=gaussian"});
  const ConfigDiagnostic* d = find(ds, "policy.num_options");
  REQUIRE(d != nullptr);
  CHECK(contains(d->message, "belongs to"));
  CHECK(contains(d->message, "'options'"));
  CHECK(contains(d->message, "not 'gaussian'"));
  CHECK(d->line > 0);
  // A key no plugin of the kind declares stays an unknown setting.
  const auto typo = diagnostics_of(file, {"policy.num_optionz=3"});
  const ConfigDiagnostic* t = find(typo, "policy.num_optionz");
  REQUIRE(t != nullptr);
  CHECK(contains(t->message, "unknown setting"));
}
