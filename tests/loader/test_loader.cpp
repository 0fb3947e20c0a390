// Every loader error class, each triggered by a small deliberately broken plugin.
#include <doctest/doctest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "ho2/ad/eigen_core.hpp"  // EIGEN_*_VERSION
#include "ho2/errors.hpp"
#include "ho2/plugin_loader.hpp"
#include "ho2/simulator.hpp"

namespace fs = std::filesystem;
using namespace ho2;

namespace {
fs::path plugin(const std::string& name) {
  return fs::path(HO2_TEST_PLUGIN_DIR) / name / ("libho2_" + name + ".so");
}
Settings tiny_settings() {
  Settings s("simulator");
  s.set("steps", std::int64_t{5});
  return s;
}
template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  FAIL("expected exception not thrown");
  return "";
}
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST_CASE("a valid plugin loads, describes itself and creates working objects") {
  auto lib = PluginLibrary::open(plugin("good_sim"));
  REQUIRE(lib->plugins().size() == 1);
  const PluginInfo& info = lib->plugins()[0];
  CHECK(info.kind == PluginKind::Simulator);
  CHECK(info.name == "tiny");
  CHECK(info.version == "1.2.3");
  CHECK(info.settings.size() == 5);
  CHECK(info.settings[4].required);
  CHECK(info.settings[1].choices == std::vector<std::string>{"fast", "slow"});
  auto sim = lib->create_simulator("tiny", tiny_settings());
  CHECK(sim->spec().max_episode_steps == 5);
  float obs[1];
  sim->reset(3, 0, obs);
  CHECK(obs[0] == doctest::Approx(0.3f));
}

TEST_CASE("objects keep their library loaded after every other handle is gone") {
  PluginPtr<Simulator> sim;
  {
    auto lib = PluginLibrary::open(plugin("good_sim"));
    sim = lib->create_simulator("tiny", tiny_settings());
  }
  // The library handle is gone; calling into the plugin's code must still work.
  float obs[1], rew[1];
  const float action[1] = {1.f};
  sim->reset(0, 0, obs);
  sim->step(action, obs, rew);
  CHECK(obs[0] == doctest::Approx(0.1f));
  sim.reset();  // the destructor runs inside the still-mapped library
}

TEST_CASE("a missing file is PluginFileMissing") {
  const auto msg = message_of<PluginFileMissing>([] { PluginLibrary::open("/nonexistent/libho2_x.so"); });
  CHECK(contains(msg, "/nonexistent/libho2_x.so"));
  CHECK(contains(msg, "does not exist"));
}

TEST_CASE("a file that is not a shared library is NotASharedLibrary") {
  const fs::path fake = fs::temp_directory_path() / "libho2_not_a_library.so";
  std::ofstream(fake) << "this is a text file, not ELF\n";
  const auto msg = message_of<NotASharedLibrary>([&] { PluginLibrary::open(fake); });
  CHECK(contains(msg, "not a shared library"));
  fs::remove(fake);
}

TEST_CASE("a shared library without a manifest is NotAnHo2Plugin") {
  const auto msg = message_of<NotAnHo2Plugin>([] { PluginLibrary::open(plugin("no_manifest")); });
  CHECK(contains(msg, "not an ho2 plugin"));
}

TEST_CASE("a declared plugin without factory is NotAnHo2Plugin naming the symbol") {
  const auto msg = message_of<NotAnHo2Plugin>([] { PluginLibrary::open(plugin("missing_factory")); });
  CHECK(contains(msg, "ho2_factory_simulator_ghost"));
}

TEST_CASE("an ABI mismatch names both versions") {
  const auto msg = message_of<AbiMismatch>([] { PluginLibrary::open(plugin("abi_mismatch")); });
  CHECK(contains(msg, "ABI " + std::to_string(kAbiVersion + 41)));
  CHECK(contains(msg, "has ABI " + std::to_string(kAbiVersion)));
  CHECK(contains(msg, "9.0.0"));
}

TEST_CASE("a plugin from before the build fingerprint is refused by its ABI version") {
  const auto msg = message_of<AbiMismatch>([] { PluginLibrary::open(plugin("old_abi")); });
  CHECK(contains(msg, "ABI 4"));
  CHECK(contains(msg, "has ABI " + std::to_string(kAbiVersion)));
}

TEST_CASE("a plugin built with another EIGEN_MAX_ALIGN_BYTES is AbiMismatch naming the field and both values") {
  const std::uint32_t ours = framework_fingerprint().eigen_max_align_bytes;
  if (ours == 16) {  // a build without AVX: 16 is the framework's own alignment
    MESSAGE("the framework itself has EIGEN_MAX_ALIGN_BYTES = 16; nothing to refuse");
    CHECK(PluginLibrary::open(plugin("align16_sim"))->plugins().size() == 1);
    return;
  }
  const auto msg = message_of<AbiMismatch>([] { PluginLibrary::open(plugin("align16_sim")); });
  CHECK(contains(msg, plugin("align16_sim").string()));
  CHECK(contains(msg, "EIGEN_MAX_ALIGN_BYTES = 16, this framework with " + std::to_string(ours)));
  CHECK(contains(msg, "rebuild the plugin with the framework's compile flags"));
}

TEST_CASE("a plugin built like the framework carries the framework's fingerprint") {
  auto lib = PluginLibrary::open(plugin("good_sim"));
  CHECK(fingerprint_mismatches(lib->fingerprint(), framework_fingerprint()).empty());
  CHECK(contains(describe(lib->fingerprint()), "EIGEN_MAX_ALIGN_BYTES = "));
}

TEST_CASE("the fingerprint comparison names each differing field with both values") {
  const BuildFingerprint base = framework_fingerprint();
  CHECK(fingerprint_mismatches(base, base).empty());
  const std::pair<std::uint32_t BuildFingerprint::*, const char*> fields[] = {
      {&BuildFingerprint::compiler_major, "compiler major version"},
      {&BuildFingerprint::glibcxx_use_cxx11_abi, "_GLIBCXX_USE_CXX11_ABI"},
      {&BuildFingerprint::eigen_version, "Eigen version"},
      {&BuildFingerprint::eigen_max_align_bytes, "EIGEN_MAX_ALIGN_BYTES"},
      {&BuildFingerprint::eigen_max_static_align_bytes, "EIGEN_MAX_STATIC_ALIGN_BYTES"},
      {&BuildFingerprint::eigen_malloc_already_aligned, "EIGEN_MALLOC_ALREADY_ALIGNED"},
      {&BuildFingerprint::eigen_index_size, "sizeof(Eigen::Index)"},
      {&BuildFingerprint::eigen_default_to_row_major, "EIGEN_DEFAULT_TO_ROW_MAJOR"},
      {&BuildFingerprint::scalar_size, "sizeof(ho2::Matrix::Scalar)"},
      {&BuildFingerprint::scalar_is_float, "ho2::Matrix::Scalar is float"},
      {&BuildFingerprint::sizeof_string, "sizeof(std::string)"},
      {&BuildFingerprint::sizeof_vector, "sizeof(std::vector<int>)"},
  };
  for (const auto& [member, name] : fields) {
    CAPTURE(name);
    BuildFingerprint other = base;
    other.*member = base.*member == 1 ? 0 : 1;
    const auto diff = fingerprint_mismatches(other, base);
    REQUIRE(diff.size() == 1);
    CHECK(diff[0].rfind(std::string(name) + " = ", 0) == 0);
    CHECK(contains(diff[0], ", this framework with "));
  }
  BuildFingerprint other = base;
  other.compiler_family = base.compiler_family == CompilerFamily::Clang ? CompilerFamily::Gcc : CompilerFamily::Clang;
  other.std_library = base.std_library == StdLibrary::Libcxx ? StdLibrary::Libstdcxx : StdLibrary::Libcxx;
  const auto diff = fingerprint_mismatches(other, base);
  REQUIRE(diff.size() == 2);  // in the fixed order
  CHECK(diff[0].rfind("compiler = ", 0) == 0);
  CHECK(diff[1].rfind("C++ standard library = ", 0) == 0);
  other = base;
  other.eigen_version = 30302;
  // A value the framework does not have (a portable build has 16 itself).
  other.eigen_max_align_bytes = base.eigen_max_align_bytes == 16 ? 64 : 16;
  CHECK(fingerprint_mismatches(other, base) ==
        std::vector<std::string>{"Eigen version = 3.3.2, this framework with " + std::to_string(EIGEN_WORLD_VERSION) +
                                     "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                                     std::to_string(EIGEN_MINOR_VERSION),
                                 "EIGEN_MAX_ALIGN_BYTES = " + std::to_string(other.eigen_max_align_bytes) +
                                     ", this framework with " + std::to_string(base.eigen_max_align_bytes)});
}

TEST_CASE("a factory that throws is FactoryError carrying the cause") {
  auto lib = PluginLibrary::open(plugin("throwing_factory"));
  const auto msg = message_of<FactoryError>([&] { lib->create_simulator("throwing", tiny_settings()); });
  CHECK(contains(msg, "sphere.xml not found"));
  CHECK(contains(msg, "throwing"));
}

TEST_CASE("an unknown plugin name suggests the nearest") {
  PluginRegistry registry({plugin("good_sim")});
  const auto msg = message_of<UnknownPlugin>([&] { registry.library(PluginKind::Simulator, "tinny"); });
  CHECK(contains(msg, "did you mean 'tiny'"));
  // Kinds are separate name spaces.
  CHECK_THROWS_AS(registry.library(PluginKind::PolicyHead, "tiny"), UnknownPlugin);
}

TEST_CASE("two plugins with the same kind and name are an error naming both files") {
  const auto msg = message_of<DuplicatePlugin>([] { PluginRegistry({plugin("good_sim"), plugin("duplicate_sim")}); });
  CHECK(contains(msg, plugin("good_sim").string()));
  CHECK(contains(msg, plugin("duplicate_sim").string()));
}

TEST_CASE("a folder on the search path contributes its libho2_*.so files, once") {
  const fs::path dir = plugin("good_sim").parent_path();
  PluginRegistry registry({dir, dir});
  CHECK(registry.plugins().size() == 1);
}

TEST_CASE("HO2_PLUGIN_PATH entries follow the config paths") {
  setenv("HO2_PLUGIN_PATH", "/opt/a:/opt/b", 1);
  const auto path = PluginRegistry::search_path({"/first"});
  REQUIRE(path.size() >= 3);
  CHECK(path[0] == "/first");
  CHECK(path[1] == "/opt/a");
  CHECK(path[2] == "/opt/b");
  unsetenv("HO2_PLUGIN_PATH");
}
