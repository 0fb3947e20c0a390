#include "model_cache.hpp"

#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>

namespace ho2::mujoco {

std::string resolve_model_path(const Settings& settings, const std::string& file) {
  const std::string& override_dir = settings.get_string("model_dir");
  if (!override_dir.empty()) {
    const auto path = std::filesystem::path(override_dir) / file;
    if (!std::filesystem::exists(path))
      throw std::runtime_error("mujoco: model file '" + path.string() + "' does not exist (model_dir)");
    return path.string();
  }
  for (const char* dir : {HO2_MUJOCO_SOURCE_MODEL_DIR, HO2_MUJOCO_INSTALL_MODEL_DIR}) {
    const auto path = std::filesystem::path(dir) / file;
    if (std::filesystem::exists(path)) return path.string();
  }
  throw std::runtime_error(std::string("mujoco: model file '") + file + "' found neither in " +
                           HO2_MUJOCO_SOURCE_MODEL_DIR + " nor in " + HO2_MUJOCO_INSTALL_MODEL_DIR +
                           " (set model_dir)");
}

std::shared_ptr<const mjModel> shared_model(const std::string& path) {
  // Function-local statics: the plugin has no dynamically-initialised globals.
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const mjModel>> cache;

  // The XML parser is not re-entrant, so loading happens under the lock too.
  std::lock_guard<std::mutex> lock(mutex);
  if (auto model = cache[path].lock()) return model;
  char error[1024] = "";
  mjModel* raw = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (raw == nullptr) throw std::runtime_error("mujoco: cannot load '" + path + "': " + error);
  std::shared_ptr<const mjModel> model(raw, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); });
  cache[path] = model;
  return model;
}

}  // namespace ho2::mujoco
