#include "ho2/env_spec.hpp"

#include <algorithm>
#include <stdexcept>

namespace ho2 {

StackedImages stacked_images(const EnvSpec& env, const std::vector<std::string>& names) {
  std::vector<const ImageGroup*> selected;
  for (const ImageGroup& g : env.images)
    if (names.empty() || std::find(names.begin(), names.end(), g.name) != names.end()) selected.push_back(&g);
  StackedImages out;
  if (selected.empty()) return out;
  out.height = selected.front()->height;
  out.width = selected.front()->width;
  for (const ImageGroup* g : selected) {
    if (g->height != out.height || g->width != out.width)
      throw std::invalid_argument("images '" + selected.front()->name + "' (" + std::to_string(out.height) + "x" +
                                  std::to_string(out.width) + ") and '" + g->name + "' (" + std::to_string(g->height) +
                                  "x" + std::to_string(g->width) + ") cannot be stacked into one conv torso input");
    out.channels += g->channels;
  }
  out.columns.reserve(static_cast<std::size_t>(out.height * out.width * out.channels));
  for (int pixel = 0; pixel < out.height * out.width; ++pixel)
    for (const ImageGroup* g : selected)
      for (int c = 0; c < g->channels; ++c) out.columns.push_back(g->input_offset + pixel * g->channels + c);
  return out;
}

}  // namespace ho2
