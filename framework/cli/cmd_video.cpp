// `ho2 video`: evaluation episodes of a checkpoint rendered from one of the
// simulator's cameras, written by video_writer.hpp.
#include <algorithm>
#include <iostream>
#include <optional>
#include <regex>

#include "commands.hpp"
#include "ho2/errors.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/runtime/checkpoint.hpp"
#include "ho2/runtime/experiment.hpp"
#include "ho2/runtime/trainer.hpp"
#include "video_writer.hpp"

namespace ho2 {
namespace {

namespace fs = std::filesystem;

struct VideoOptions {
  std::string checkpoint;
  std::string task;  // empty: every task
  int episodes = 1;
  std::string camera;  // empty: the simulator's first
  std::string size = "320x240";
  std::string out;
};

// A usage error: printed and exit 2 (a bad camera, task or size).
[[noreturn]] void usage_error(const std::string& message) {
  throw ConfigError({{"ho2 video", 0, 0, "", message}});
}

std::pair<int, int> parse_size(const std::string& size) {
  std::smatch m;
  if (!std::regex_match(size, m, std::regex("([0-9]{1,4})x([0-9]{1,4})")) || std::stoi(m[1]) < 1 || std::stoi(m[2]) < 1)
    usage_error("--size must be WIDTHxHEIGHT, e.g. 320x240 (got '" + size + "')");
  return {std::stoi(m[1]), std::stoi(m[2])};
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

int record(const VideoOptions& o) {
  const auto [width, height] = parse_size(o.size);
  const auto file = latest_checkpoint(o.checkpoint);
  if (!file) throw CheckpointError(o.checkpoint + " is no checkpoint and holds none");
  const CheckpointState state = read_checkpoint(*file);
  const fs::path run = file->parent_path().parent_path();
  const ExperimentConfig config = load_experiment_text(state.config_toml, run / "config.toml");
  const Experiment experiment(config);
  const std::vector<std::string>& tasks = experiment.env().task_names;
  if (!o.task.empty() && std::find(tasks.begin(), tasks.end(), o.task) == tasks.end())
    usage_error("--task: no task '" + o.task + "' (the run's tasks: " + joined(tasks) + ")");
  const std::vector<std::string> cameras = experiment.make_simulator()->cameras();
  if (cameras.empty())
    usage_error("simulator plugin '" + config.simulator.plugin + "' cannot render: it has no cameras");
  const std::string camera = o.camera.empty() ? cameras.front() : o.camera;
  if (std::find(cameras.begin(), cameras.end(), camera) == cameras.end())
    usage_error("--camera: no camera '" + camera + "' (simulator plugin '" + config.simulator.plugin +
                "' has: " + joined(cameras) + ")");
  const fs::path out = !o.out.empty() ? fs::path(o.out) : run / "video";
  auto writer = make_video_writer(out, width, height, 1.0 / experiment.env().control_dt);
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  int frames = 0;
  evaluate_checkpoint(state, run / "config.toml", o.episodes, [&](const EvalStep& s) {
    const std::string& task = tasks[static_cast<std::size_t>(s.task)];
    if (!o.task.empty() && task != o.task) return;
    s.simulator->render(camera, width, height, rgb);
    writer->write(rgb, {task, s.episode, s.step, s.episode_return});
    ++frames;
  });
  writer->finish();
  std::cout << "video: " << frames << " frames of " << width << "x" << height << " from camera '" << camera << "' of "
            << file->string() << " -> " << out.string() << "\n";
  return kOk;
}

}  // namespace

void add_video_command(CLI::App& app, Action& action) {
  auto opts = std::make_shared<VideoOptions>();
  CLI::App* cmd = app.add_subcommand("video", "Render evaluation episodes of a checkpoint: MP4 (ffmpeg) or PNG frames");
  cmd->add_option("checkpoint", opts->checkpoint, "checkpoint file, or a run folder (its newest checkpoint)")->required();
  cmd->add_option("--task", opts->task, "only this task's episodes (default: every task)");
  cmd->add_option("--episodes", opts->episodes, "episodes per task")->check(CLI::PositiveNumber);
  cmd->add_option("--camera", opts->camera, "camera name (default: the simulator's first, e.g. mujoco's 'free')");
  cmd->add_option("--size", opts->size, "frame size WIDTHxHEIGHT (default 320x240)");
  cmd->add_option("--out", opts->out,
                  "FILE.mp4 (needs ffmpeg) or a folder for PNG frames and frames.csv (default <run>/video)");
  cmd->callback([&action, opts] { action = [opts] { return record(*opts); }; });
}

}  // namespace ho2
