#include "ho2/ad/grad_clip.hpp"

#include <cmath>
#include <stdexcept>

namespace ho2 {

template <class T>
double grad_norm(const BasicParameterSet<T>& params) {
  double sq = 0.0;
  for (const BasicParameter<T>& p : params)
    if (p.trainable) sq += p.grad.template cast<double>().squaredNorm();
  return std::sqrt(sq);
}

template <class T>
double clip_grad_norm(BasicParameterSet<T>& params, double max_norm) {
  if (!(max_norm > 0.0)) throw std::invalid_argument("clip_grad_norm: max_norm must be positive");
  const double norm = grad_norm(params);
  if (norm > max_norm) {
    const T scale = static_cast<T>(max_norm / norm);
    for (BasicParameter<T>& p : params)
      if (p.trainable) p.grad *= scale;
  }
  return norm;
}

template double grad_norm(const BasicParameterSet<float>&);
template double grad_norm(const BasicParameterSet<double>&);
template double clip_grad_norm(BasicParameterSet<float>&, double);
template double clip_grad_norm(BasicParameterSet<double>&, double);

}  // namespace ho2
