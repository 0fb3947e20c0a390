#pragma once
// How much and how often options are used (HO2 paper, appendix A.1, Table 2 columns "Option
// entropy" and "Switch rate").
#include <cstdint>
#include <span>
#include <vector>

namespace ho2 {

// Steps per option: counts[o] for o in [0, num_options); options outside that range
// are an error (std::invalid_argument).
std::vector<std::int64_t> option_histogram(std::span<const int> options, int num_options);

// Entropy of the histogram's distribution in nats: -sum p log p over the non-empty
// bins (0 for an empty histogram; log K at most, for K equally used options).
double histogram_entropy(std::span<const std::int64_t> counts);

// Fraction of steps whose option differs from the previous step's in the same
// episode. `episodes[i]` identifies step i's episode, steps of one episode are
// consecutive; the denominator counts only steps that have a previous step (an
// episode of L steps contributes L - 1), so the first step of an episode is never a
// switch nor a non-switch. 0 when no step has a predecessor.
double switch_rate(std::span<const int> options, std::span<const int> episodes);

}  // namespace ho2
