#pragma once
// The positive dual variables of MPO: the E-step temperature eta (one per task, HO2
// paper, Eq. 15), the temperature of the optional action-penalty objective, and the Lagrange
// multipliers of the trust regions of Eq. 16 (mean, covariance, controller,
// termination). Each is stored as a free log-parameter p with value
// softplus(p) + 1e-8 and p floored at -18 after every update, the practice of the
// public MPO implementations (docs/algorithm.md, "MPO update").
#include <span>

#include "ho2/ad/parameter_set.hpp"

namespace ho2::mpo {

inline constexpr double kDualOffset = 1e-8;
inline constexpr float kDualFloor = -18.0f;

// softplus(p) + 1e-8.
double dual_value(double log_param);
// d dual_value / dp = sigmoid(p).
double dual_slope(double log_param);
// The log-parameter whose dual_value is `value` (inverse softplus).
float dual_log_param(double value);

struct DualIndex {
  static constexpr const char* kTemperature = "dual.temperature";              // 1 x M
  static constexpr const char* kPenaltyTemperature = "dual.penalty_temperature";  // 1 x M
  static constexpr const char* kMean = "dual.mean";                            // 1 x 1
  static constexpr const char* kCov = "dual.cov";
  static constexpr const char* kController = "dual.controller";
  static constexpr const char* kTermination = "dual.termination";
};

// Clamps every log-parameter of `duals` at kDualFloor.
void floor_duals(ParameterSet& duals);

}  // namespace ho2::mpo
