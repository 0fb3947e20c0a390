#pragma once
// Regression targets of the critic from replayed segments (docs/algorithm.md, "Critic").
//
// Segments are time-major (row t * B + b). `value` has T + 1 steps: value[t * B + b]
// is E_{o ~ alpha_t, a ~ pi_L(.|s_t, o)} Q_target(s_t, a, o), the expectation under
// the target policy estimated with the E-step's samples, including step T (the
// bootstrap of the segment's last transition). discount[r] is 0 where the episode
// terminated at step r (no bootstrap) and 1 otherwise, so a time-limit truncation
// bootstraps from the next observation; valid[r] is 0 on padding, whose targets are
// never read (the critic loss masks them) and which stops every multi-step sum: the
// observation after the last real step is the episode's final observation.
#include <span>
#include <vector>

namespace ho2::mpo {

struct SegmentLayout {
  int steps = 0;  // T
  int batch = 0;  // B
};

// TD(0): y_t = r_t + gamma d_t V(s_{t+1}).
template <class T>
void td0_targets(SegmentLayout seg, std::span<const T> reward, std::span<const float> discount,
                 std::span<const T> value, T gamma, std::span<T> target) {
  const int rows = seg.steps * seg.batch;
  for (int r = 0; r < rows; ++r) target[r] = reward[r] + gamma * static_cast<T>(discount[r]) * value[r + seg.batch];
}

// n-step return: y_t = sum_{k<m} gamma^k (prod_{i<k} d_{t+i}) r_{t+k}
//                      + gamma^m (prod_{i<m} d_{t+i}) V(s_{t+m}),
// with m = n, cut short at the segment's end and at the first padding step.
template <class T>
void nstep_targets(SegmentLayout seg, std::span<const T> reward, std::span<const float> discount,
                   std::span<const float> valid, std::span<const T> value, T gamma, int n, std::span<T> target) {
  const int B = seg.batch;
  for (int t = 0; t < seg.steps; ++t) {
    for (int b = 0; b < B; ++b) {
      T sum = 0;
      T scale = 1;
      int s = t;
      while (s < seg.steps && s < t + n && valid[s * B + b] > 0) {
        sum += scale * reward[s * B + b];
        scale *= gamma * static_cast<T>(discount[s * B + b]);
        ++s;
      }
      target[t * B + b] = sum + scale * value[s * B + b];
    }
  }
}

// Retrace (Munos et al. 2016), computed backwards over each segment:
//   y_t = r_t + gamma d_t [ V(s_{t+1}) + c_{t+1} (y_{t+1} - Q_target(s_{t+1}, a_{t+1}, o_{t+1})) ],
// the correction dropped at the segment's end and before padding. trace[r] is
// c_r = lambda min(1, pi(a_r | .) / mu(a_r | .)); q_taken[r] = Q_target at the
// replayed action.
template <class T>
void retrace_targets(SegmentLayout seg, std::span<const T> reward, std::span<const float> discount,
                     std::span<const float> valid, std::span<const T> value, std::span<const T> q_taken,
                     std::span<const T> trace, T gamma, std::span<T> target) {
  const int B = seg.batch;
  for (int b = 0; b < B; ++b) {
    for (int t = seg.steps - 1; t >= 0; --t) {
      const int r = t * B + b;
      const int next = r + B;
      T bootstrap = value[next];
      if (t + 1 < seg.steps && valid[next] > 0) bootstrap += trace[next] * (target[next] - q_taken[next]);
      target[r] = reward[r] + gamma * static_cast<T>(discount[r]) * bootstrap;
    }
  }
}

}  // namespace ho2::mpo
