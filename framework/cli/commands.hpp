#pragma once
// The subcommands of the `ho2` program. Each registers its options on the CLI11 app
// and returns the exit code its callback produced through `run`.
#include <CLI/CLI.hpp>

#include <functional>

namespace ho2 {

// Exit codes of the program.
inline constexpr int kOk = 0;
inline constexpr int kFailure = 1;       // run-time failure (a plugin, a simulator, I/O)
inline constexpr int kUsageError = 2;    // bad arguments or a bad experiment file

using Action = std::function<int()>;

// Each adds its subcommand and stores the action to run when it is chosen.
void add_plugins_command(CLI::App& app, Action& action);
void add_describe_command(CLI::App& app, Action& action);
void add_check_command(CLI::App& app, Action& action);
void add_conformance_command(CLI::App& app, Action& action);
void add_train_command(CLI::App& app, Action& action);
void add_eval_command(CLI::App& app, Action& action);
void add_analyze_command(CLI::App& app, Action& action);
void add_plot_command(CLI::App& app, Action& action);
void add_video_command(CLI::App& app, Action& action);

}  // namespace ho2
