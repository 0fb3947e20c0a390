#pragma once
// SampledInference: the HO2 paper's A.6 ablation. Instead of the full posterior, one
// concrete option per step propagates along the segment: the options the actor
// executed ("executed", from the buffer) or a chain drawn while learning ("fresh",
// o_0 ~ pi_C, o_t ~ pi_H(. | s_t, o_{t-1})). Step t then uses Eq. 2 given the sampled
// previous option, log pi_H(o_t | s_t, o~_{t-1}) (log pi_C at t = 0), so gradients
// reach only the current step's controller and terminations.
#include <span>
#include <vector>

#include "ho2/inference_engine.hpp"
#include "ho2/options/option_logits.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

// Previous option of every row of a time-major segment: -1 for t = 0, else the
// option of row r - B.
std::vector<int> previous_options(std::span<const int> options, int steps, int batch);

// Draws an option chain for the segment from the logits' values (no gradient):
// o_0 ~ pi_C(. | s_0), o_t ~ pi_H(. | s_t, o_{t-1}). T*B options, time-major.
template <class T>
std::vector<int> sample_option_chain(const OptionLogits<T>& logits, int steps, int batch, Rng& rng);

// log pi_H(. | s_t, o~_{t-1}) for every row, o~ = `options` (T*B x K, normalised rows).
template <class T>
BasicVar<T> sampled_log_posterior(BasicTape<T>& tape, const OptionLogits<T>& logits, int steps, int batch,
                                  std::span<const int> options);

class SampledInference final : public InferenceEngine {
 public:
  enum class Source { Executed, Fresh };

  explicit SampledInference(const Settings& settings);

  Var log_posterior(Tape& tape, const SegmentInput& input) override;
  int act(OptionState& state, std::span<const float> controller_probs, std::span<const float> termination_probs,
          Rng& rng) override;

 private:
  Source source_;
};

}  // namespace ho2
