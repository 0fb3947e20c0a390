#pragma once
// What a simulator task looks like from the outside: observation groups (floats
// and camera images), action bounds and the tasks whose rewards every step reports.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ho2 {

// The network input of camera pixels: each byte v becomes v / 255.
inline void pixels_to_input(std::span<const std::uint8_t> pixels, float* input) {
  constexpr float kScale = 1.f / 255.f;
  for (std::size_t i = 0; i < pixels.size(); ++i) input[i] = kScale * static_cast<float>(pixels[i]);
}

// A named block of the flat observation vector, columns [offset, offset + size).
struct ObservationGroup {
  std::string name;  // e.g. "proprio", "targets", "task"
  int offset = 0;
  int size = 0;
};

// A camera image of the observation: height x width x channels bytes (R, G, B
// values 0..255), the top row first, channels last, at bytes [offset, offset +
// bytes()) of the step's pixel buffer. Images stay uint8 from the simulator through
// the replay; a network sees them as the input columns [input_offset(),
// input_offset() + bytes()), each value / 255 (EnvSpec::input_size).
struct ImageGroup {
  std::string name;  // e.g. "front"; unique among float and image groups
  int height = 0;
  int width = 0;
  int channels = 3;
  int offset = 0;        // bytes into the pixel buffer
  int input_offset = 0;  // columns into a network's input row

  int bytes() const { return height * width * channels; }
};

struct EnvSpec {
  std::vector<ObservationGroup> groups;  // contiguous, in order, covering the observation
  int observation_size = 0;
  std::vector<ImageGroup> images;  // contiguous, in order, covering the pixel buffer
  int image_bytes = 0;
  int action_size = 0;
  std::vector<float> action_low;   // action_size entries
  std::vector<float> action_high;  // action_size entries
  std::vector<std::string> task_names;  // one reward per task is reported each step
  int max_episode_steps = 0;            // time limit: reaching it truncates
  double control_dt = 0.0;              // seconds of simulated time per step

  int num_tasks() const { return static_cast<int>(task_names.size()); }
  // Columns of a network's input row: the float observation, then every image's
  // values scaled to [0, 1].
  int input_size() const { return observation_size + image_bytes; }
  // Appends image group `name` after the existing ones and sets its offsets.
  void add_image(const std::string& name, int height, int width, int channels = 3) {
    images.push_back({name, height, width, channels, image_bytes, observation_size + image_bytes});
    image_bytes += images.back().bytes();
  }
  // Returns nullptr when no group has that name.
  const ObservationGroup* group(const std::string& name) const {
    for (const auto& g : groups)
      if (g.name == name) return &g;
    return nullptr;
  }
  const ImageGroup* image(const std::string& name) const {
    for (const auto& g : images)
      if (g.name == name) return &g;
    return nullptr;
  }
};

// Camera images stacked channel-wise into one image, as a conv torso reads them:
// the input-row columns of pixel (i, j) are those of every camera's channels at
// (i, j), camera after camera (so the columns run pixel, then camera, then channel).
struct StackedImages {
  int height = 0, width = 0, channels = 0;
  std::vector<int> columns;  // height * width * channels columns of the input row
  bool empty() const { return columns.empty(); }
};

// The image groups among `names` (all of them when `names` is empty), stacked.
// Empty when none is selected; throws std::invalid_argument when the selected
// images differ in height or width.
StackedImages stacked_images(const EnvSpec& env, const std::vector<std::string>& names);

}  // namespace ho2
