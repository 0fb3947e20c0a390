#include "ho2/runtime/observation_normalizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "ho2/ad/serialization.hpp"

namespace ho2 {

void ObservationScaling::apply(std::span<float> observation) const {
  if (identity()) return;
  for (std::size_t i = 0; i < observation.size(); ++i)
    observation[i] = std::clamp((observation[i] - mean[i]) * inverse_std[i], -clip, clip);
}

void ObservationScaling::apply_rows(Matrix& observations) const {
  if (identity()) return;
  // Only the float observation columns: image columns (after them) are not scaled.
  for (Eigen::Index r = 0; r < observations.rows(); ++r) apply(std::span<float>(observations.row(r).data(), mean.size()));
}

ObservationMoments::ObservationMoments(int size)
    : mean(static_cast<std::size_t>(size), 0.0), m2(static_cast<std::size_t>(size), 0.0) {}

void ObservationMoments::add(std::span<const float> rows) {
  const std::size_t d = mean.size();
  const std::size_t n = d == 0 ? 0 : rows.size() / d;
  if (n == 0) return;
  ObservationMoments batch(size());
  batch.count = static_cast<double>(n);
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t i = 0; i < d; ++i) batch.mean[i] += rows[r * d + i];
  for (double& m : batch.mean) m /= batch.count;
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t i = 0; i < d; ++i) {
      const double dev = rows[r * d + i] - batch.mean[i];
      batch.m2[i] += dev * dev;
    }
  merge(batch);
}

void ObservationMoments::merge(const ObservationMoments& other) {
  if (other.count == 0) return;
  const double total = count + other.count;
  for (std::size_t i = 0; i < mean.size(); ++i) {
    const double delta = other.mean[i] - mean[i];
    mean[i] += delta * other.count / total;
    m2[i] += other.m2[i] + delta * delta * count * other.count / total;
  }
  count = total;
}

ObservationScaling ObservationMoments::scaling(float clip) const {
  ObservationScaling s;
  if (count == 0) return s;
  s.clip = clip;
  for (std::size_t i = 0; i < mean.size(); ++i) {
    s.mean.push_back(static_cast<float>(mean[i]));
    s.inverse_std.push_back(static_cast<float>(1.0 / std::max(std::sqrt(m2[i] / count), kMinStd)));
  }
  return s;
}

namespace {

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

template <class T>
T take(std::string_view& in) {
  if (in.size() < sizeof(T)) throw SerializationError("observation statistics truncated");
  T v;
  std::memcpy(&v, in.data(), sizeof v);
  in.remove_prefix(sizeof v);
  return v;
}

}  // namespace

std::string ObservationMoments::save() const {
  std::string out;
  put(out, static_cast<std::int32_t>(size()));
  put(out, count);
  for (double m : mean) put(out, m);
  for (double m : m2) put(out, m);
  return out;
}

ObservationMoments ObservationMoments::load(std::string_view blob, int size) {
  const auto stored = take<std::int32_t>(blob);
  if (stored != size)
    throw SerializationError("observation statistics of " + std::to_string(stored) + " dimensions, the experiment has " +
                             std::to_string(size));
  ObservationMoments m(size);
  m.count = take<double>(blob);
  if (!std::isfinite(m.count) || m.count < 0) throw SerializationError("observation statistics with an invalid count");
  for (double& v : m.mean)
    if (!std::isfinite(v = take<double>(blob))) throw SerializationError("observation statistics with a non-finite mean");
  for (double& v : m.m2)
    if (v = take<double>(blob); !std::isfinite(v) || v < 0)
      throw SerializationError("observation statistics with a negative or non-finite variance");
  if (!blob.empty()) throw SerializationError("observation statistics with trailing data");
  return m;
}

void ObservationStatistics::record(std::span<const float> rows) {
  ObservationMoments batch(size_);
  batch.add(rows);  // outside the lock: actors contend only for the merge
  std::lock_guard lock(mutex_);
  moments_.merge(batch);
}

ObservationMoments ObservationStatistics::moments() const {
  std::lock_guard lock(mutex_);
  return moments_;
}

void ObservationStatistics::restore(ObservationMoments moments) {
  std::lock_guard lock(mutex_);
  moments_ = std::move(moments);
}

}  // namespace ho2
