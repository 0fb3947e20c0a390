// `ho2 conformance PLUGIN_FILE`: run the conformance suite of each plugin's kind.
#include <iostream>

#include "commands.hpp"
#include "ho2/conformance.hpp"
#include "ho2/errors.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/plugin_loader.hpp"
#include "ho2/inference_engine.hpp"
#include "ho2/optimizer.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/simulator.hpp"

namespace ho2 {
namespace {

ConformanceReport run_suite(const PluginLibrary& lib, const PluginInfo& info, const Settings& settings) {
  switch (info.kind) {
    case PluginKind::Simulator:
      return check_simulator([&] { return lib.create_simulator(info.name, settings); });
    case PluginKind::PolicyHead:
      return check_policy_head([&](std::uint64_t seed) { return lib.create_policy(info.name, settings, policy_conformance_env(), seed); },
                               policy_conformance_env());
    case PluginKind::InferenceEngine:
      return check_inference_engine([&] { return lib.create_inference(info.name, settings); });
    case PluginKind::Optimizer:
      return check_optimizer([&](const OptimizerContext& context) { return lib.create_optimizer(info.name, settings, context); });
  }
  throw Unavailable(std::string("no conformance suite for plugin kind ") + kind_name(info.kind));
}

void print(const ConformanceReport& report) {
  std::cout << report.subject << "\n";
  for (const auto& c : report.checks)
    std::cout << "  [" << (c.passed ? "pass" : "FAIL") << "] " << c.name << (c.detail.empty() ? "" : ": " + c.detail)
              << "\n";
  std::size_t failed = 0;
  for (const auto& c : report.checks) failed += c.passed ? 0 : 1;
  std::cout << (report.checks.size() - failed) << " passed, " << failed << " failed\n";
}

}  // namespace

void add_conformance_command(CLI::App& app, Action& action) {
  struct Options {
    std::string file;
    std::vector<std::string> assignments;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("conformance", "Run the conformance suite of every plugin in a plugin file");
  cmd->add_option("plugin_file", opts->file, "plugin shared library (libho2_<name>.so)")->required();
  cmd->add_option("--set", opts->assignments, "plugin setting for the run: key=value (repeatable)");
  cmd->callback([&action, opts] {
    action = [opts] {
      const auto lib = PluginLibrary::open(opts->file);
      bool all_passed = true;
      for (const PluginInfo& info : lib->plugins()) {
        const Settings settings = resolve_settings(info.settings, kind_name(info.kind), opts->assignments);
        ConformanceReport report = run_suite(*lib, info, settings);
        std::string subject = std::string(kind_name(info.kind)) + " " + info.name;
        for (const auto& a : opts->assignments) subject += " " + a;
        report.subject = subject + ": " + report.subject;
        print(report);
        all_passed = all_passed && report.passed();
      }
      if (lib->plugins().empty()) std::cout << "the library declares no plugins\n";
      return all_passed && !lib->plugins().empty() ? kOk : kFailure;
    };
  });
}

}  // namespace ho2
