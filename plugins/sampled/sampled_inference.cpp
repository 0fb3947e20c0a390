#include "sampled_inference.hpp"

#include <stdexcept>
#include <string>

#include "ho2/options/option_sampling.hpp"
#include "ho2/options/segment_filter.hpp"
#include "ho2/options/log_space.hpp"
#include "ho2/options/option_math.hpp"

namespace ho2 {

std::vector<int> previous_options(std::span<const int> options, int steps, int batch) {
  const std::size_t rows = static_cast<std::size_t>(steps) * static_cast<std::size_t>(batch);
  if (options.size() != rows)
    throw std::invalid_argument("sampled inference: " + std::to_string(options.size()) + " options for " +
                                std::to_string(rows) + " segment rows");
  std::vector<int> previous(rows, -1);
  for (std::size_t r = static_cast<std::size_t>(batch); r < rows; ++r) previous[r] = options[r - batch];
  return previous;
}

template <class T>
std::vector<int> sample_option_chain(const OptionLogits<T>& logits, int steps, int batch, Rng& rng) {
  const int k = logits.num_options;
  const int rows = steps * batch;
  check_option_logits(logits, rows);
  std::vector<int> options(static_cast<std::size_t>(rows), 0);
  if (k == 1) return options;
  const MatrixT<T>& c = logits.controller->tape->value(*logits.controller);
  const MatrixT<T>* term = logits.termination ? &logits.termination->tape->value(*logits.termination) : nullptr;
  std::vector<float> pc(static_cast<std::size_t>(k)), beta(term ? static_cast<std::size_t>(k) : 0);
  std::vector<T> lc(static_cast<std::size_t>(k));
  for (int b = 0; b < batch; ++b) {
    OptionState state;
    for (int t = 0; t < steps; ++t) {
      const int r = t * batch + b;
      log_space::log_softmax_row(&c(r, 0), lc.data(), k);
      for (int o = 0; o < k; ++o) pc[o] = static_cast<float>(std::exp(lc[o]));
      for (std::size_t o = 0; o < beta.size(); ++o)
        beta[o] = static_cast<float>(std::exp(log_space::log_sigmoid((*term)(r, static_cast<int>(o)))));
      options[static_cast<std::size_t>(r)] = draw_option(state, pc, beta, rng);
    }
  }
  return options;
}

template <class T>
BasicVar<T> sampled_log_posterior(BasicTape<T>& tape, const OptionLogits<T>& logits, int steps, int batch,
                                  std::span<const int> options) {
  return log_transition_from(tape, logits, previous_options(options, steps, batch));
}

template std::vector<int> sample_option_chain<float>(const OptionLogits<float>&, int, int, Rng&);
template std::vector<int> sample_option_chain<double>(const OptionLogits<double>&, int, int, Rng&);
template BasicVar<float> sampled_log_posterior<float>(BasicTape<float>&, const OptionLogits<float>&, int, int,
                                                      std::span<const int>);
template BasicVar<double> sampled_log_posterior<double>(BasicTape<double>&, const OptionLogits<double>&, int, int,
                                                        std::span<const int>);

namespace {

SampledInference::Source parse_source(const std::string& s) {
  if (s == "executed") return SampledInference::Source::Executed;
  if (s == "fresh") return SampledInference::Source::Fresh;
  throw std::invalid_argument("sampled inference: source must be \"executed\" or \"fresh\", got \"" + s + "\"");
}

}  // namespace

SampledInference::SampledInference(const Settings& settings) : source_(parse_source(settings.get_string("source"))) {}

Var SampledInference::log_posterior(Tape& tape, const SegmentInput& input) {
  check_segment_input(input, false);
  const OptionLogits<float> logits = option_logits(*input.policy);
  if (source_ == Source::Executed) {
    for (int o : input.executed_options)
      if (o < 0 || o >= logits.num_options)
        throw std::invalid_argument("sampled inference: executed option " + std::to_string(o) + " outside [0, " +
                                    std::to_string(logits.num_options) + ")");
    return sampled_log_posterior(tape, logits, input.steps, input.batch, input.executed_options);
  }
  if (input.rng == nullptr) throw std::invalid_argument("sampled inference: source \"fresh\" needs SegmentInput::rng");
  const std::vector<int> chain = sample_option_chain(logits, input.steps, input.batch, *input.rng);
  return sampled_log_posterior(tape, logits, input.steps, input.batch, chain);
}

int SampledInference::act(OptionState& state, std::span<const float> controller_probs,
                          std::span<const float> termination_probs, Rng& rng) {
  return draw_option(state, controller_probs, termination_probs, rng);
}

}  // namespace ho2
