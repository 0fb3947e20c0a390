// A broken optimizer for test_training: it declares a metric named like one of the
// runtime's own metrics.csv columns, which the trainer must reject before it writes
// anything. Built into the test's own folder, never into build/plugins/.
#include <array>
#include <istream>
#include <ostream>
#include <vector>

#include "ho2/optimizer.hpp"
#include "ho2/register.hpp"
#include "ho2/settings.hpp"

namespace {

class ClashingOptimizer final : public ho2::Optimizer {
 public:
  ClashingOptimizer(const ho2::Settings&, const ho2::OptimizerContext&) {}
  std::vector<ho2::MetricInfo> metric_info() const override {
    return {{"loss", "a made-up loss"}, {"eval_return_mean", "clashes with the runtime's column"}};
  }
  ho2::Metrics step(const ho2::SegmentBatch&) override { return {{"loss", 0.0}, {"eval_return_mean", 0.0}}; }
  void save(std::ostream&) const override {}
  void load(std::istream&) override {}
};

constexpr std::array<ho2::SettingSpec, 0> kNoSettings{};

}  // namespace

HO2_REGISTER_OPTIMIZER(clashing_optimizer, ClashingOptimizer, "1.0.0", "Test: declares a runtime column as a metric",
                       kNoSettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(optimizer, clashing_optimizer))
