// Critic regression targets on a hand-made batch: termination does not bootstrap,
// truncation does, padding stops multi-step sums, Retrace with full traces is the
// n-step return of the expected values.
#include <doctest/doctest.h>

#include <vector>

#include "../critic_targets.hpp"

namespace {

// Two segments of T = 3 steps (row t * 2 + b).
// Segment 0: terminates at step 1; step 2 is padding.
// Segment 1: truncated at step 0 (discount 1) and padded after it.
constexpr ho2::mpo::SegmentLayout kSeg{3, 2};
const std::vector<double> kReward = {1.0, 10.0, 2.0, 0.0, 0.0, 0.0};
const std::vector<float> kDiscount = {1, 1, 0, 1, 1, 1};
const std::vector<float> kValid = {1, 1, 1, 0, 0, 0};
// V(s_t) for t = 0..3
const std::vector<double> kValue = {5.0, 6.0, 7.0, 8.0, 9.0, 100.0, 11.0, 200.0};
constexpr double kGamma = 0.5;

}  // namespace

TEST_CASE("TD(0) targets: termination stops the bootstrap, truncation keeps it") {
  std::vector<double> y(6);
  ho2::mpo::td0_targets<double>(kSeg, kReward, kDiscount, kValue, kGamma, y);
  CHECK(y[0] == doctest::Approx(1.0 + 0.5 * 7.0));   // seg 0, t = 0
  CHECK(y[2] == doctest::Approx(2.0));               // seg 0, t = 1: terminal
  CHECK(y[1] == doctest::Approx(10.0 + 0.5 * 8.0));  // seg 1, t = 0: truncated, bootstraps from s_1
}

TEST_CASE("n-step targets stop at termination, padding and the segment end") {
  std::vector<double> y(6);
  ho2::mpo::nstep_targets<double>(kSeg, kReward, kDiscount, kValid, kValue, kGamma, 3, y);
  CHECK(y[0] == doctest::Approx(1.0 + 0.5 * 2.0));   // r0 + g r1, then terminal
  CHECK(y[2] == doctest::Approx(2.0));
  CHECK(y[1] == doctest::Approx(10.0 + 0.5 * 8.0));  // padding after the truncated step
  ho2::mpo::nstep_targets<double>(kSeg, kReward, kDiscount, kValid, kValue, kGamma, 1, y);
  std::vector<double> td(6);
  ho2::mpo::td0_targets<double>(kSeg, kReward, kDiscount, kValue, kGamma, td);
  CHECK(y[0] == doctest::Approx(td[0]));
  CHECK(y[1] == doctest::Approx(td[1]));
  CHECK(y[2] == doctest::Approx(td[2]));
}

TEST_CASE("n-step targets on a full segment bootstrap from the last observation") {
  const ho2::mpo::SegmentLayout seg{3, 1};
  const std::vector<double> reward = {1, 2, 3};
  const std::vector<float> ones = {1, 1, 1};
  const std::vector<double> value = {0, 0, 0, 40};
  std::vector<double> y(3);
  ho2::mpo::nstep_targets<double>(seg, reward, ones, ones, value, kGamma, 5, y);
  CHECK(y[0] == doctest::Approx(1 + 0.5 * 2 + 0.25 * 3 + 0.125 * 40));
  CHECK(y[2] == doctest::Approx(3 + 0.5 * 40));
}

TEST_CASE("Retrace: zero traces give TD(0), full traces on exact Q give the n-step return") {
  const ho2::mpo::SegmentLayout seg{3, 1};
  const std::vector<double> reward = {1, 2, 3};
  const std::vector<float> ones = {1, 1, 1};
  const std::vector<double> value = {0, 4, 6, 40};
  const std::vector<double> q_taken = {0, 4, 6};  // Q at the taken action equals V: no correction
  std::vector<double> y(3), td(3), nstep(3);
  const std::vector<double> zero = {0, 0, 0}, full = {1, 1, 1};
  ho2::mpo::retrace_targets<double>(seg, reward, ones, ones, value, q_taken, zero, kGamma, y);
  ho2::mpo::td0_targets<double>(seg, reward, ones, value, kGamma, td);
  for (int i = 0; i < 3; ++i) CHECK(y[i] == doctest::Approx(td[i]));
  ho2::mpo::retrace_targets<double>(seg, reward, ones, ones, value, value, full, kGamma, y);
  // With q_taken = V, c = 1: y_t = r_t + g (V_{t+1} + y_{t+1} - V_{t+1}) = the full return.
  ho2::mpo::nstep_targets<double>(seg, reward, ones, ones, value, kGamma, 3, nstep);
  for (int i = 0; i < 3; ++i) CHECK(y[i] == doctest::Approx(nstep[i]));
}

TEST_CASE("Retrace respects termination and padding") {
  std::vector<double> y(6);
  const std::vector<double> q_taken = {0, 0, 0, 0, 0, 0};
  const std::vector<double> full(6, 1.0);
  ho2::mpo::retrace_targets<double>(kSeg, kReward, kDiscount, kValid, kValue, q_taken, full, kGamma, y);
  CHECK(y[2] == doctest::Approx(2.0));                          // terminal
  CHECK(y[0] == doctest::Approx(1.0 + 0.5 * (7.0 + (2.0 - 0.0))));  // corrected by y_1
  CHECK(y[1] == doctest::Approx(10.0 + 0.5 * 8.0));             // next step is padding
}
