// `ho2`: the command-line front end of the framework.
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "ho2/ad/gemm.hpp"
#include "ho2/errors.hpp"
#include "ho2/version.hpp"

namespace {

// One write: under mpirun the ranks' and the launcher's messages share a terminal,
// and a line written in pieces can be split by another process's output.
void report_error(const char* what) { std::cerr << (std::string("error: ") + what + "\n") << std::flush; }

}  // namespace

int main(int argc, char** argv) {
  // Actor threads share the cores with the learner's OpenMP team: idle OpenMP
  // threads must sleep rather than spin, or they starve the actors.
  setenv("OMP_WAIT_POLICY", "PASSIVE", 0);
  // A bad HO2_KERNELS fails every command at once, not at a run's first product.
  try {
    ho2::detail::gemm_kernels();
  } catch (const std::runtime_error& e) {
    report_error(e.what());
    return ho2::kUsageError;
  }
  CLI::App app{"ho2 " HO2_VERSION_STRING ": hierarchical off-policy option learning (HO2, RHPO, MPO)"};
  app.set_version_flag("--version", [] {
    const char* forced = std::getenv("HO2_KERNELS");
    return std::string("ho2 ") + HO2_VERSION_STRING + "\nkernels: " + ho2::detail::gemm_kernels() +
           (forced != nullptr && *forced != '\0' ? " (HO2_KERNELS)" : " (the best this CPU has)");
  });
  app.require_subcommand(1);
  ho2::Action action;
  ho2::add_train_command(app, action);
  ho2::add_eval_command(app, action);
  ho2::add_check_command(app, action);
  ho2::add_plugins_command(app, action);
  ho2::add_describe_command(app, action);
  ho2::add_analyze_command(app, action);
  ho2::add_plot_command(app, action);
  ho2::add_video_command(app, action);
  ho2::add_conformance_command(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? ho2::kOk : ho2::kUsageError;
  }
  try {
    return action();
  } catch (const ho2::ConfigError& e) {
    std::cerr << e.what() << "\n";
    std::cerr << e.diagnostics().size() << (e.diagnostics().size() == 1 ? " error" : " errors") << "\n";
    return ho2::kUsageError;
  } catch (const ho2::UnknownPlugin& e) {
    report_error(e.what());
    return ho2::kUsageError;
  } catch (const std::exception& e) {
    report_error(e.what());
    return ho2::kFailure;
  }
}
