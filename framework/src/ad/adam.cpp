#include "ho2/ad/adam.hpp"

#include "ho2/ad/serialization.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ho2 {

template <class T>
BasicAdam<T>::BasicAdam(BasicParameterSet<T>& params, AdamOptions options) : params_(&params), options_(options) {}

// Zero moments for parameters added since the last step.
template <class T>
void BasicAdam<T>::sync_state() {
  for (std::size_t i = m_.size(); i < params_->size(); ++i) {
    const MatrixT<T>& value = (*params_)[i].value;
    m_.push_back(MatrixT<T>::Zero(value.rows(), value.cols()));
    v_.push_back(MatrixT<T>::Zero(value.rows(), value.cols()));
  }
}

template <class T>
void BasicAdam<T>::step() {
  sync_state();
  ++t_;
  // Bias corrections in double: b^t underflows gracefully and float rounding of
  // 1 - b2^t matters in the first steps.
  const double c1 = 1.0 - std::pow(options_.beta1, static_cast<double>(t_));
  const double c2 = 1.0 - std::pow(options_.beta2, static_cast<double>(t_));
  const T b1 = static_cast<T>(options_.beta1), b2 = static_cast<T>(options_.beta2);
  const T step_size = static_cast<T>(options_.learning_rate / c1);
  const T inv_sqrt_c2 = static_cast<T>(1.0 / std::sqrt(c2));
  const T eps = static_cast<T>(options_.epsilon);
  for (std::size_t i = 0; i < params_->size(); ++i) {
    BasicParameter<T>& p = (*params_)[i];
    if (!p.trainable) continue;  // frozen: value and moments unchanged
    if (p.grad.rows() != p.value.rows() || p.grad.cols() != p.value.cols())
      throw std::logic_error("Adam: gradient of '" + p.name + "' is not shaped like its value");
    m_[i] = b1 * m_[i] + (T(1) - b1) * p.grad;
    v_[i].array() = b2 * v_[i].array() + (T(1) - b2) * p.grad.array().square();
    p.value.array() -= step_size * m_[i].array() / (v_[i].array().sqrt() * inv_sqrt_c2 + eps);
  }
}

// Every parameter's moments, zero for those no step has touched yet: a checkpoint
// written before the first learner step loads like any other.
template <class T>
void BasicAdam<T>::save(std::ostream& os) const {
  const std::size_t n = params_->size();
  std::vector<MatrixT<T>> zeros;
  zeros.reserve(n - std::min(n, m_.size()));  // no reallocation: the views point into it
  std::vector<std::string> names;
  names.reserve(2 * n);
  std::vector<TensorView<T>> views;
  for (std::size_t i = 0; i < n; ++i) {
    const MatrixT<T>& value = (*params_)[i].value;
    const MatrixT<T>* m = i < m_.size() ? &m_[i] : &zeros.emplace_back(MatrixT<T>::Zero(value.rows(), value.cols()));
    const MatrixT<T>* v = i < v_.size() ? &v_[i] : m;
    names.push_back((*params_)[i].name + ".m");
    names.push_back((*params_)[i].name + ".v");
    views.push_back({names[2 * i], m});
    views.push_back({names[2 * i + 1], v});
  }
  write_tensor_archive<T>(os, "adam", static_cast<std::uint64_t>(t_), views);
}

template <class T>
void BasicAdam<T>::load(std::istream& is) {
  TensorArchive<T> archive = read_tensor_archive<T>(is, "adam");
  // The step count: 2^53 is beyond any run, and step() counts on from it without overflowing.
  if (archive.metadata > std::uint64_t(1) << 53) throw SerializationError("adam state: implausible step count");
  std::vector<std::string> names;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> shapes;
  for (const BasicParameter<T>& p : *params_) {
    for (const char* suffix : {".m", ".v"}) {
      names.push_back(p.name + suffix);
      shapes.emplace_back(p.value.rows(), p.value.cols());
    }
  }
  if (archive.tensors.empty() && archive.metadata == 0 && !names.empty()) {
    // No moments at step 0: a state no step had touched yet, as checkpoints written
    // before the first learner step held it until zero moments were saved for it.
    m_.clear();
    v_.clear();
    t_ = 0;
    return;
  }
  check_tensor_layout(archive, names, shapes);
  m_.clear();
  v_.clear();
  for (std::size_t i = 0; i < archive.tensors.size(); i += 2) {
    m_.push_back(std::move(archive.tensors[i].value));
    v_.push_back(std::move(archive.tensors[i + 1].value));
  }
  t_ = static_cast<std::int64_t>(archive.metadata);
}

template class BasicAdam<float>;
template class BasicAdam<double>;

}  // namespace ho2
