#pragma once
// Adam (Kingma & Ba) with the usual bias correction:
//   m = b1 m + (1 - b1) g,  v = b2 v + (1 - b2) g^2,
//   p -= lr * (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps).
#include "ho2/ad/parameter_set.hpp"

#include <cstdint>
#include <iosfwd>
#include <vector>

namespace ho2 {

struct AdamOptions {
  double learning_rate = 3e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

template <class T>
class BasicAdam {
 public:
  // Optimises every trainable parameter of params (also ones added later; frozen ones,
  // Parameter::trainable false, keep value and moments); params must outlive it.
  explicit BasicAdam(BasicParameterSet<T>& params, AdamOptions options = {});
  // One update from the accumulated gradients (they are not zeroed).
  void step();
  // Number of steps taken.
  std::int64_t step_count() const { return t_; }
  // Hyper-parameters.
  const AdamOptions& options() const { return options_; }
  // Changes the learning rate (schedules).
  void set_learning_rate(double lr) { options_.learning_rate = lr; }
  // Writes moments and step count as a tensor archive of kind "adam".
  void save(std::ostream& os) const;
  // Restores a save(); throws SerializationError if it does not match the parameters.
  void load(std::istream& is);

 private:
  void sync_state();

  BasicParameterSet<T>* params_;
  AdamOptions options_;
  std::vector<MatrixT<T>> m_;
  std::vector<MatrixT<T>> v_;
  std::int64_t t_ = 0;
};

using Adam = BasicAdam<float>;
using AdamD = BasicAdam<double>;

extern template class BasicAdam<float>;
extern template class BasicAdam<double>;

}  // namespace ho2
