#include "ho2/ad/grad_clip.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ho2 {

// Squares are summed in T over blocks of 1024 entries, which Eigen vectorises (a
// float-to-double cast per entry does not: 1.3% of a learner step against 0.1%), and the
// block sums in double; a float block's sum is within 1024 * 2^-24 = 6e-5 of exact
// (relative), far below what a clipping threshold resolves.
template <class T>
double grad_norm(const BasicParameterSet<T>& params) {
  constexpr Eigen::Index kBlock = 1024;
  double sq = 0.0;
  for (const BasicParameter<T>& p : params) {
    if (!p.trainable) continue;
    const Eigen::Index n = p.grad.size();
    for (Eigen::Index i = 0; i < n; i += kBlock) {
      const Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>> block(p.grad.data() + i, std::min(kBlock, n - i));
      sq += static_cast<double>(block.square().sum());
    }
  }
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
