// The inference conformance suite passes a correct engine and fails deliberately
// broken local engines.
#include <doctest/doctest.h>

#include <limits>

#include "ho2/ad/ops.hpp"
#include "ho2/conformance.hpp"
#include "ho2/options/option_sampling.hpp"
#include "ho2/options/segment_filter.hpp"

namespace ho2 {
namespace {

enum class Flaw { None, Unnormalised, WrongShape, NanPosterior, ActIgnoresState, ActOutOfRange, Nondeterministic };

class FlawedEngine final : public InferenceEngine {
 public:
  explicit FlawedEngine(Flaw flaw) : flaw_(flaw) {}
  Var log_posterior(Tape& tape, const SegmentInput& input) override {
    Var post = option_filter(tape, segment_filter_input(tape, input, true, -1));
    switch (flaw_) {
      case Flaw::Unnormalised:
        return post + 0.1f;
      case Flaw::WrongShape:
        return slice_rows(post, 0, input.batch);
      case Flaw::NanPosterior:
        return post * std::numeric_limits<float>::quiet_NaN();
      case Flaw::Nondeterministic:
        return post + static_cast<float>(++calls_) * 1e-3f;  // depends on the call count
      default:
        return post;
    }
  }
  int act(OptionState& state, std::span<const float> c, std::span<const float> t, Rng& rng) override {
    if (flaw_ == Flaw::ActIgnoresState) state.option = -1;
    const int o = draw_option(state, c, t, rng);
    return flaw_ == Flaw::ActOutOfRange ? o + static_cast<int>(c.size()) : o;
  }

 private:
  Flaw flaw_;
  int calls_ = 0;
};

ConformanceReport suite(Flaw flaw) {
  return check_inference_engine([flaw] { return make_local<InferenceEngine>(new FlawedEngine(flaw)); });
}

bool any_failed(const ConformanceReport& r, const std::string& suffix) {
  for (const auto& c : r.checks)
    if (c.name.size() >= suffix.size() && c.name.compare(c.name.size() - suffix.size(), suffix.size(), suffix) == 0 &&
        !c.passed)
      return true;
  return false;
}

}  // namespace

TEST_CASE("inference conformance passes a correct engine") {
  const ConformanceReport r = suite(Flaw::None);
  for (const auto& c : r.checks) {
    INFO(c.name << ": " << c.detail);
    CHECK(c.passed);
  }
  CHECK(r.checks.size() == 9);
}

TEST_CASE("inference conformance catches broken engines") {
  CHECK(any_failed(suite(Flaw::Unnormalised), ".posterior"));
  CHECK(any_failed(suite(Flaw::WrongShape), ".posterior"));
  CHECK(any_failed(suite(Flaw::NanPosterior), ".posterior"));
  CHECK(any_failed(suite(Flaw::Nondeterministic), ".posterior_determinism"));
  CHECK(any_failed(suite(Flaw::ActIgnoresState), ".act"));
  CHECK(any_failed(suite(Flaw::ActOutOfRange), ".act"));
}

}  // namespace ho2
