#include "ho2/ad/parameter_set.hpp"

#include <stdexcept>

namespace ho2 {

template <class T>
BasicParameter<T>& BasicParameterSet<T>::add(std::string name, int rows, int cols) {
  if (find(name) != nullptr) throw std::invalid_argument("ParameterSet: duplicate parameter name '" + name + "'");
  if (rows < 0 || cols < 0) throw std::invalid_argument("ParameterSet: negative shape for '" + name + "'");
  BasicParameter<T>& p = params_.emplace_back();
  p.name = std::move(name);
  p.value.setZero(rows, cols);
  p.grad.setZero(rows, cols);
  return p;
}

template <class T>
BasicParameter<T>* BasicParameterSet<T>::find(std::string_view name) {
  for (BasicParameter<T>& p : params_)
    if (p.name == name) return &p;
  return nullptr;
}

template <class T>
BasicParameter<T>& BasicParameterSet<T>::get(std::string_view name) {
  BasicParameter<T>* p = find(name);
  if (p == nullptr) throw std::out_of_range("ParameterSet: no parameter named '" + std::string(name) + "'");
  return *p;
}

template <class T>
const BasicParameter<T>& BasicParameterSet<T>::get(std::string_view name) const {
  return const_cast<BasicParameterSet*>(this)->get(name);
}

template <class T>
Eigen::Index BasicParameterSet<T>::count() const {
  Eigen::Index n = 0;
  for (const BasicParameter<T>& p : params_) n += p.value.size();
  return n;
}

template <class T>
void BasicParameterSet<T>::zero_grad() {
  for (BasicParameter<T>& p : params_) p.grad.setZero(p.value.rows(), p.value.cols());
}

template <class T>
void BasicParameterSet<T>::copy_from(const BasicParameterSet& other) {
  if (other.size() != size()) throw std::invalid_argument("ParameterSet::copy_from: parameter counts differ");
  for (std::size_t i = 0; i < size(); ++i) {
    const BasicParameter<T>& src = other.params_[i];
    const BasicParameter<T>& dst = params_[i];
    if (src.name != dst.name || src.value.rows() != dst.value.rows() || src.value.cols() != dst.value.cols())
      throw std::invalid_argument("ParameterSet::copy_from: '" + src.name + "' does not match '" + dst.name + "'");
  }
  for (std::size_t i = 0; i < size(); ++i) params_[i].value = other.params_[i].value;
}

template class BasicParameterSet<float>;
template class BasicParameterSet<double>;

}  // namespace ho2
