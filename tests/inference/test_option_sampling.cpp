// The online option draw: episode start, persistence, terminations, the switch
// limit and its window, mixtures and K == 1.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>

#include "ho2/options/option_sampling.hpp"

namespace ho2 {

TEST_CASE("draw_option follows pi_C at the start and beta afterwards") {
  Rng rng(1);
  const std::array<float, 3> one_hot = {0.f, 0.f, 1.f};
  const std::array<float, 3> never = {0.f, 0.f, 0.f}, always = {1.f, 1.f, 1.f};
  OptionState s;
  CHECK(draw_option(s, one_hot, never, rng) == 2);
  CHECK(s.option == 2);
  const std::array<float, 3> other = {1.f, 0.f, 0.f};
  for (int i = 0; i < 5; ++i) CHECK(draw_option(s, other, never, rng) == 2);  // never terminates
  CHECK(draw_option(s, other, always, rng) == 0);                             // terminates, draws pi_C
  CHECK(draw_option(s, one_hot, {}, rng) == 2);                               // mixture: beta == 1
  CHECK(s.switches == 2);
}

TEST_CASE("draw_option: K == 1 is option 0; bad sizes throw") {
  Rng rng(2);
  OptionState s;
  CHECK(draw_option(s, {}, {}, rng) == 0);
  const std::array<float, 1> one = {1.f};
  CHECK(draw_option(s, one, one, rng) == 0);
  const std::array<float, 2> two = {0.5f, 0.5f};
  CHECK_THROWS_AS(draw_option(s, two, one, rng), std::invalid_argument);
  s.option = 5;
  CHECK_THROWS_AS(draw_option(s, two, two, rng), std::invalid_argument);
}

TEST_CASE("draw_option respects the switch limit within a window") {
  Rng rng(3);
  const std::array<float, 2> probs = {0.5f, 0.5f}, always = {1.f, 1.f};
  const SwitchLimit limit{2, 8};
  OptionState s;
  for (int step = 0; step < 64; ++step) {
    draw_option(s, probs, always, rng, limit);
    // beta == 1: the first window starts with a pi_C draw and then switches twice;
    // later windows switch on their first two steps; the rest of a window holds.
    const int p = step % 8;
    const int want = step < 8 ? std::min(p, 2) : std::min(p + 1, 2);
    CHECK(s.switches == want);
    CHECK(s.steps_in_window == p + 1);
  }
  // With beta == 1 each window spends its two switches on its first steps, then holds.
  OptionState z;
  draw_option(z, probs, always, rng, SwitchLimit{0, 4});
  const int first = z.option;
  for (int i = 0; i < 3; ++i) CHECK(draw_option(z, probs, always, rng, SwitchLimit{0, 4}) == first);
}

TEST_CASE("draw_option is deterministic for a seed") {
  const std::array<float, 3> probs = {0.2f, 0.3f, 0.5f}, beta = {0.4f, 0.5f, 0.6f};
  auto run = [&](std::uint64_t seed) {
    Rng rng(seed);
    OptionState s;
    std::vector<int> out;
    for (int i = 0; i < 50; ++i) out.push_back(draw_option(s, probs, beta, rng));
    return out;
  };
  CHECK(run(9) == run(9));
  CHECK(run(9) != run(10));
}

}  // namespace ho2
