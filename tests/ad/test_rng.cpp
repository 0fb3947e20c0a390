// Rng: determinism, reference values, streams, state round trip, distributions.
#include <doctest/doctest.h>

#include "ho2/rng.hpp"

#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

namespace ho2 {
namespace {

TEST_CASE("Rng: same seed, same stream; different seeds differ") {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a.next();
    CHECK(x == b.next());
    CHECK(x != c.next());
  }
}

TEST_CASE("Rng: splitmix64 seeding and xoshiro256** reference output") {
  // splitmix64 from state 0 gives 0xe220a8397b1dcdaf first (Vigna's reference code).
  Rng r(0);
  CHECK(r.state()[0] == 0xe220a8397b1dcdafULL);
  // xoshiro256** on state {1, 2, 3, 4}: first output rotl(2 * 5, 7) * 9 = 11520.
  r.set_state({1, 2, 3, 4});
  CHECK(r.next() == 11520ULL);
  CHECK(r.next() == 0ULL);  // second reference output of Vigna's test vector
}

TEST_CASE("Rng: split streams are distinct and reproducible, parent unchanged") {
  Rng parent(7);
  const auto before = parent.state();
  Rng s1 = parent.split(1), s2 = parent.split(2), s1b = parent.split(1);
  CHECK(parent.state() == before);
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 50; ++i) {
    const std::uint64_t x = s1.next();
    CHECK(x == s1b.next());
    seen.insert(x);
    seen.insert(s2.next());
    seen.insert(parent.next());
  }
  CHECK(seen.size() == 150);
}

TEST_CASE("Rng: state save and restore") {
  Rng r(9);
  for (int i = 0; i < 10; ++i) r.normal();
  const auto saved = r.state();
  std::vector<double> first;
  for (int i = 0; i < 10; ++i) first.push_back(r.normal());
  r.set_state(saved);
  for (int i = 0; i < 10; ++i) CHECK(r.normal() == first[static_cast<std::size_t>(i)]);
  CHECK_THROWS_AS(r.set_state({0, 0, 0, 0}), std::invalid_argument);
}

TEST_CASE("Rng: uniform, normal and categorical statistics") {
  Rng r(11);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0, lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    su += u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  CHECK(lo >= 0.0);
  CHECK(hi < 1.0);
  CHECK(su / n == doctest::Approx(0.5).epsilon(0.01));
  CHECK(std::abs(sn / n) < 0.01);
  CHECK(sn2 / n == doctest::Approx(1.0).epsilon(0.01));
  const std::vector<double> p{0.1, 0.0, 0.6, 0.3};
  std::vector<double> counts(4, 0.0);
  for (int i = 0; i < n; ++i) counts[static_cast<std::size_t>(r.categorical(p))] += 1.0 / n;
  CHECK(counts[1] == 0.0);
  for (int k : {0, 2, 3}) CHECK(counts[static_cast<std::size_t>(k)] == doctest::Approx(p[static_cast<std::size_t>(k)]).epsilon(0.03));
  const std::vector<float> pf{0.0f, 2.0f};  // unnormalised
  CHECK(r.categorical(pf) == 1);
  const std::vector<double> bad{0.0, 0.0};
  CHECK_THROWS_AS(r.categorical(bad), std::invalid_argument);
}

// Bulk single-precision normals against the standard normal's moments and
// probabilities (Monte Carlo tolerances at 400000 draws: about 5 standard errors).
TEST_CASE("Rng: fill_normal draws standard normals, pairs independent") {
  Rng r(13);
  std::vector<float> z(400000);
  r.fill_normal(z);
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0, within1 = 0, within2 = 0, pair_sq = 0;
  for (float v : z) {
    const double x = v;
    m1 += x;
    m2 += x * x;
    m3 += x * x * x;
    m4 += x * x * x * x;
    within1 += std::abs(x) < 1.0;
    within2 += std::abs(x) < 2.0;
  }
  const double n = static_cast<double>(z.size());
  // cos and sin of one pair are uncorrelated and so are their squares (independence).
  for (std::size_t i = 0; i + 1 < z.size(); i += 2) pair_sq += (z[i] * z[i] - 1.0) * (z[i + 1] * z[i + 1] - 1.0);
  CHECK(std::abs(m1 / n) < 0.008);
  CHECK(m2 / n == doctest::Approx(1.0).epsilon(0.012));
  CHECK(std::abs(m3 / n) < 0.02);
  CHECK(m4 / n == doctest::Approx(3.0).epsilon(0.03));
  CHECK(within1 / n == doctest::Approx(0.682689).epsilon(0.005));
  CHECK(within2 / n == doctest::Approx(0.954500).epsilon(0.002));
  CHECK(std::abs(pair_sq / (n / 2)) < 0.03);
  for (float v : z) REQUIRE(std::isfinite(v));
}

TEST_CASE("Rng: fill_normal is determined by the seed and fills odd lengths") {
  for (std::size_t size : {std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(257), std::size_t(1000)}) {
    CAPTURE(size);
    Rng a(21), b(21);
    std::vector<float> x(size, 99.0f), y(size, -99.0f);
    a.fill_normal(x);
    b.fill_normal(y);
    CHECK(x == y);
    for (float v : x) CHECK(std::abs(v) < 6.0f);
    CHECK(a.next() == b.next());
  }
}

}  // namespace
}  // namespace ho2
