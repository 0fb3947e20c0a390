#pragma once
// Deterministic random numbers: xoshiro256** seeded through splitmix64. Normal and
// categorical draws are implemented here (not with std:: distributions, whose
// algorithms differ between standard libraries) so a seed gives the same stream on
// every platform and compiler.
#include <array>
#include <cstdint>
#include <span>

namespace ho2 {

class Rng {
 public:
  // Seeds the four state words from splitmix64(seed).
  explicit Rng(std::uint64_t seed = 0);

  // Next raw 64-bit output.
  std::uint64_t next();
  // Uniform double in [0, 1) with 53 random bits.
  double uniform();
  // Standard normal draw (Box-Muller on two uniforms; no cached spare, so state() is
  // the complete state).
  double normal();
  // Fills `out` with standard normal draws in single precision (for sampling float
  // actions in bulk): Box-Muller on 24-bit uniforms, two per raw output, using both
  // the cosine and the sine of every pair, vectorised. Draws beyond 5.77 sigma (the
  // smallest uniform is 2^-24; probability 8e-9) are not produced. A different
  // stream from normal(): the same seed gives other numbers.
  void fill_normal(std::span<float> out);
  // Index i drawn with probability probs[i] / sum(probs); probs must be non-negative
  // with a positive sum.
  int categorical(std::span<const double> probs);
  // Same for float probabilities.
  int categorical(std::span<const float> probs);
  // Independent child generator for stream id (e.g. one per actor or per thread);
  // derived from the current state and stream, the parent is not advanced.
  Rng split(std::uint64_t stream) const;

  // Full generator state, for checkpoints.
  std::array<std::uint64_t, 4> state() const { return s_; }
  // Restores a state from state() (an all-zero state is rejected: xoshiro's fixpoint).
  void set_state(const std::array<std::uint64_t, 4>& s);

 private:
  std::array<std::uint64_t, 4> s_{};
};

}  // namespace ho2
