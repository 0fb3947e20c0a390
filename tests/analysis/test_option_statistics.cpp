// Option entropy and switch rate (HO2 paper, Table 2) on hand-made option sequences.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "ho2/analysis/option_statistics.hpp"

using namespace ho2;

TEST_CASE("option histogram counts steps per option, unused options included") {
  const std::vector<int> options = {0, 1, 1, 2, 2, 2};
  CHECK(option_histogram(options, 4) == std::vector<std::int64_t>{1, 2, 3, 0});
  CHECK_THROWS_AS(option_histogram(options, 2), std::invalid_argument);
}

TEST_CASE("histogram entropy in nats is exact") {
  CHECK(histogram_entropy(std::vector<std::int64_t>{5, 5}) == doctest::Approx(std::log(2.0)).epsilon(1e-12));
  CHECK(histogram_entropy(std::vector<std::int64_t>{1, 1, 1, 1}) == doctest::Approx(std::log(4.0)).epsilon(1e-12));
  CHECK(histogram_entropy(std::vector<std::int64_t>{4, 0, 0}) == 0.0);
  CHECK(histogram_entropy(std::vector<std::int64_t>{}) == 0.0);
  // p = (1/4, 3/4): -(0.25 ln 0.25 + 0.75 ln 0.75) = 0.5623351446188083
  CHECK(histogram_entropy(std::vector<std::int64_t>{1, 3, 0}) == doctest::Approx(0.5623351446188083).epsilon(1e-12));
}

TEST_CASE("switch rate counts changes between consecutive steps of one episode") {
  // Episode 0: 0 0 1 1 -> 3 transitions, 1 switch. Episode 1: 1 2 2 -> 2 transitions,
  // 1 switch. The boundary 1 | 1 is no transition. 2 / 5.
  CHECK(switch_rate(std::vector<int>{0, 0, 1, 1, 1, 2, 2}, std::vector<int>{0, 0, 0, 0, 1, 1, 1}) == 0.4);
  // A change across an episode boundary is no switch.
  CHECK(switch_rate(std::vector<int>{0, 1}, std::vector<int>{0, 1}) == 0.0);
  CHECK(switch_rate(std::vector<int>{0, 1, 0, 1}, std::vector<int>{3, 3, 3, 3}) == 1.0);
  CHECK(switch_rate(std::vector<int>{2, 2, 2}, std::vector<int>{0, 0, 0}) == 0.0);
  CHECK(switch_rate(std::vector<int>{}, std::vector<int>{}) == 0.0);
  CHECK_THROWS_AS(switch_rate(std::vector<int>{0}, std::vector<int>{}), std::invalid_argument);
}
