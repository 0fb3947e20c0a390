#include "video_writer.hpp"

#include <lodepng.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "ho2/errors.hpp"

namespace ho2 {
namespace {

namespace fs = std::filesystem;

class PngFolder final : public VideoWriter {
 public:
  PngFolder(const fs::path& folder, int width, int height) : folder_(folder), width_(width), height_(height) {
    fs::create_directories(folder_);
    index_.open(folder_ / "frames.csv");
    if (!index_) throw WriteError("cannot write " + (folder_ / "frames.csv").string());
    index_ << "frame,task,episode,step,episode_return\n";
  }
  void write(std::span<const std::uint8_t> rgb, const FrameInfo& info) override {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%06d.png", frames_);
    const fs::path file = folder_ / name;
    if (const unsigned error = lodepng_encode24_file(file.c_str(), rgb.data(), static_cast<unsigned>(width_),
                                                     static_cast<unsigned>(height_)))
      throw WriteError("cannot write " + file.string() + ": " + lodepng_error_text(error));
    index_ << name << ',' << info.task << ',' << info.episode << ',' << info.step << ',' << info.episode_return << '\n';
    ++frames_;
  }
  void finish() override {
    index_.close();
    if (!index_) throw WriteError("cannot write " + (folder_ / "frames.csv").string());
  }

 private:
  fs::path folder_;
  int width_, height_;
  int frames_ = 0;
  std::ofstream index_;
};

// ffmpeg (started without a shell) reads raw RGB frames from its standard input;
// yuv420p, what players expect, needs even sizes, so odd ones are padded by a pixel.
class FfmpegPipe final : public VideoWriter {
 public:
  FfmpegPipe(const fs::path& file, int width, int height, double fps) : file_(file) {
    std::signal(SIGPIPE, SIG_IGN);  // an ffmpeg that dies makes a write fail, not the program
    const std::vector<std::string> args = {"ffmpeg", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24",
                                           "-s", std::to_string(width) + "x" + std::to_string(height), "-r",
                                           std::to_string(fps), "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                           "-pix_fmt", "yuv420p", file.string()};
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    int fds[2];
    if (pipe(fds) != 0) throw WriteError("cannot make a pipe to ffmpeg for " + file.string());
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    posix_spawn_file_actions_addclose(&actions, fds[1]);
    const int spawned = posix_spawnp(&pid_, "ffmpeg", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(fds[0]);
    if (spawned != 0) {
      close(fds[1]);
      throw WriteError("cannot start ffmpeg for " + file.string());
    }
    pipe_ = fdopen(fds[1], "w");
  }
  ~FfmpegPipe() override {
    if (pipe_ != nullptr) finish_quietly();
  }
  void write(std::span<const std::uint8_t> rgb, const FrameInfo&) override {
    if (std::fwrite(rgb.data(), 1, rgb.size(), pipe_) != rgb.size())
      throw WriteError("ffmpeg stopped reading frames for " + file_.string());
  }
  void finish() override {
    if (const int status = finish_quietly(); status != 0)
      throw WriteError("ffmpeg failed to write " + file_.string() + " (exit status " + std::to_string(status) + ")");
  }

 private:
  // Closes the pipe and waits for ffmpeg; its exit status (-1 when it did not exit).
  int finish_quietly() {
    std::fclose(pipe_);
    pipe_ = nullptr;
    int status = 0;
    if (waitpid(pid_, &status, 0) != pid_ || !WIFEXITED(status)) return -1;
    return WEXITSTATUS(status);
  }

  fs::path file_;
  pid_t pid_ = 0;
  FILE* pipe_ = nullptr;
};

}  // namespace

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::stringstream folders(path);
  for (std::string folder; std::getline(folders, folder, ':');)
    if (!folder.empty() && access((fs::path(folder) / program).c_str(), X_OK) == 0) return true;
  return false;
}

std::unique_ptr<VideoWriter> make_video_writer(const fs::path& out, int width, int height, double frames_per_second) {
  if (out.extension() != ".mp4") return std::make_unique<PngFolder>(out, width, height);
  if (!on_path("ffmpeg"))
    throw std::runtime_error("writing " + out.string() + " needs ffmpeg (apt-get install ffmpeg); " +
                             "give --out a folder for PNG frames instead");
  return std::make_unique<FfmpegPipe>(out, width, height, frames_per_second);
}

}  // namespace ho2
