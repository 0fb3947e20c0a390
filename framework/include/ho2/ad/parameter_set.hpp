#pragma once
// Named groups of parameters: what a network owns, what an optimizer updates and what
// a checkpoint stores. Parameters live in a deque so references handed to modules
// stay valid as more are added.
#include "ho2/ad/tape.hpp"

#include <deque>
#include <string>
#include <string_view>

namespace ho2 {

template <class T>
class BasicParameterSet {
 public:
  using iterator = typename std::deque<BasicParameter<T>>::iterator;
  using const_iterator = typename std::deque<BasicParameter<T>>::const_iterator;

  BasicParameterSet() = default;
  // Modules hold references into the set: it is neither copied nor moved.
  BasicParameterSet(const BasicParameterSet&) = delete;
  BasicParameterSet& operator=(const BasicParameterSet&) = delete;

  // Adds a rows x cols parameter (value and grad zero); throws if the name exists.
  BasicParameter<T>& add(std::string name, int rows, int cols);
  // Parameter by name; throws std::out_of_range if absent.
  BasicParameter<T>& get(std::string_view name);
  // Parameter by name; throws std::out_of_range if absent.
  const BasicParameter<T>& get(std::string_view name) const;
  // Parameter by name, or nullptr.
  BasicParameter<T>* find(std::string_view name);
  // Parameter by insertion index.
  BasicParameter<T>& operator[](std::size_t i) { return params_[i]; }
  // Parameter by insertion index.
  const BasicParameter<T>& operator[](std::size_t i) const { return params_[i]; }
  // Number of parameters.
  std::size_t size() const { return params_.size(); }
  // Total number of scalars over all parameters.
  Eigen::Index count() const;
  // Sets every gradient to zero (shaped like its value).
  void zero_grad();
  // Copies values from a set with the same names and shapes in the same order (target
  // networks); throws std::invalid_argument otherwise.
  void copy_from(const BasicParameterSet& other);

  // Iteration in insertion order.
  iterator begin() { return params_.begin(); }
  iterator end() { return params_.end(); }
  const_iterator begin() const { return params_.begin(); }
  const_iterator end() const { return params_.end(); }

 private:
  std::deque<BasicParameter<T>> params_;
};

// Classes rather than aliases so that headers can forward-declare them.
class ParameterSet : public BasicParameterSet<float> {};
class ParameterSetD : public BasicParameterSet<double> {};

extern template class BasicParameterSet<float>;
extern template class BasicParameterSet<double>;

}  // namespace ho2
