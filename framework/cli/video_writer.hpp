#pragma once
// Where `ho2 video` puts its frames: an MP4 through ffmpeg (raw RGB frames piped to
// it) when the output ends in .mp4, else a folder of PNG files (lodepng) with a
// frames.csv beside them naming each frame's task, episode, step and return so far.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <span>
#include <string>

namespace ho2 {

struct FrameInfo {
  std::string task;
  int episode = 0;
  int step = 0;
  double episode_return = 0;
};

class VideoWriter {
 public:
  virtual ~VideoWriter() = default;
  // One frame of the writer's size: height x width x 3 bytes, top row first.
  virtual void write(std::span<const std::uint8_t> rgb, const FrameInfo& info) = 0;
  // Completes the file (ffmpeg's exit status checked); throws WriteError on failure.
  virtual void finish() = 0;
};

// The writer `out` asks for; frames_per_second is the simulator's control rate.
// An .mp4 without ffmpeg on PATH is a std::runtime_error naming the package.
std::unique_ptr<VideoWriter> make_video_writer(const std::filesystem::path& out, int width, int height,
                                               double frames_per_second);

// Whether `program` is an executable file in a folder of PATH.
bool on_path(const std::string& program);

}  // namespace ho2
