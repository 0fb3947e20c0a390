#include "dual_variables.hpp"

#include <algorithm>
#include <cmath>

namespace ho2::mpo {

double dual_value(double p) { return std::max(p, 0.0) + std::log1p(std::exp(-std::abs(p))) + kDualOffset; }

double dual_slope(double p) { return 1.0 / (1.0 + std::exp(-p)); }

float dual_log_param(double value) {
  // softplus^-1(v) = log(e^v - 1) = v + log(1 - e^-v); exact for large v too.
  return static_cast<float>(value + std::log(-std::expm1(-value)));
}

void floor_duals(ParameterSet& duals) {
  for (Parameter& p : duals) p.value = p.value.cwiseMax(kDualFloor);
}

}  // namespace ho2::mpo
