#include "ho2/analysis/option_statistics.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ho2 {

std::vector<std::int64_t> option_histogram(std::span<const int> options, int num_options) {
  std::vector<std::int64_t> counts(static_cast<std::size_t>(num_options), 0);
  for (int o : options) {
    if (o < 0 || o >= num_options)
      throw std::invalid_argument("option " + std::to_string(o) + " outside [0, " + std::to_string(num_options) + ")");
    ++counts[static_cast<std::size_t>(o)];
  }
  return counts;
}

double histogram_entropy(std::span<const std::int64_t> counts) {
  const double total = static_cast<double>(std::accumulate(counts.begin(), counts.end(), std::int64_t{0}));
  double h = 0;
  for (std::int64_t c : counts)
    if (c > 0) {
      const double p = static_cast<double>(c) / total;
      h -= p * std::log(p);
    }
  return h;
}

double switch_rate(std::span<const int> options, std::span<const int> episodes) {
  if (options.size() != episodes.size()) throw std::invalid_argument("switch_rate: options and episodes differ in length");
  std::int64_t transitions = 0, switches = 0;
  for (std::size_t i = 1; i < options.size(); ++i)
    if (episodes[i] == episodes[i - 1]) {
      ++transitions;
      switches += options[i] != options[i - 1] ? 1 : 0;
    }
  return transitions == 0 ? 0.0 : static_cast<double>(switches) / static_cast<double>(transitions);
}

}  // namespace ho2
