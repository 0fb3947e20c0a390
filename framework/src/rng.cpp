#include "ho2/rng.hpp"

#include "ho2/ad/eigen_core.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ho2 {
namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

template <class P>
int categorical_impl(Rng& rng, std::span<const P> probs) {
  double total = 0.0;
  for (P p : probs) {
    if (!(p >= P(0))) throw std::invalid_argument("Rng::categorical: negative or NaN probability");
    total += static_cast<double>(p);
  }
  if (!(total > 0.0)) throw std::invalid_argument("Rng::categorical: probabilities sum to zero");
  const double u = rng.uniform() * total;
  double acc = 0.0;
  int last_positive = 0;
  for (std::size_t i = 0; i < probs.size(); ++i) {
    if (probs[i] > P(0)) last_positive = static_cast<int>(i);
    acc += static_cast<double>(probs[i]);
    if (u < acc) return static_cast<int>(i);
  }
  // Rounding in the running sum can leave u just above acc: take the last possible index.
  return last_positive;
}

}  // namespace

Rng::Rng(std::uint64_t seed) {
  for (auto& w : s_) w = splitmix64(seed);
}

std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::normal() {
  // 1 - uniform() lies in (0, 1], so the log is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

void Rng::fill_normal(std::span<float> out) {
  constexpr std::size_t kPairs = 128;  // per chunk: stack buffers, one vectorised pass each
  alignas(64) float radius[kPairs], angle[kPairs], first[kPairs], second[kPairs];
  for (std::size_t done = 0; done < out.size();) {
    const std::size_t pairs = std::min(kPairs, (out.size() - done + 1) / 2);
    for (std::size_t p = 0; p < pairs; ++p) {
      const std::uint64_t bits = next();
      radius[p] = static_cast<float>((bits >> 40) + 1) * 0x1.0p-24f;  // (0, 1]: finite log
      angle[p] = static_cast<float>((bits >> 16) & 0xFFFFFFu) * 0x1.0p-24f;
    }
    const auto n = static_cast<Eigen::Index>(pairs);
    Eigen::Map<Eigen::ArrayXf> r(radius, n), a(angle, n);
    r = (-2.0f * r.log()).sqrt();
    a *= 2.0f * std::numbers::pi_v<float>;
    Eigen::Map<Eigen::ArrayXf>(first, n) = r * a.cos();
    Eigen::Map<Eigen::ArrayXf>(second, n) = r * a.sin();
    for (std::size_t p = 0; p < pairs; ++p) {
      out[done++] = first[p];
      if (done < out.size()) out[done++] = second[p];
    }
  }
}

int Rng::categorical(std::span<const double> probs) { return categorical_impl(*this, probs); }
int Rng::categorical(std::span<const float> probs) { return categorical_impl(*this, probs); }

Rng Rng::split(std::uint64_t stream) const {
  // Hash the whole state together with the stream id; splitmix64 decorrelates
  // neighbouring stream ids.
  std::uint64_t x = stream * 0xd1342543de82ef95ULL;
  for (std::uint64_t w : s_) {
    x ^= w;
    x = splitmix64(x);
  }
  return Rng(x);
}

void Rng::set_state(const std::array<std::uint64_t, 4>& s) {
  if (s[0] == 0 && s[1] == 0 && s[2] == 0 && s[3] == 0)
    throw std::invalid_argument("Rng::set_state: all-zero state");
  s_ = s;
}

}  // namespace ho2
