// Observation normalisation (runner.normalize_observations): the running moments
// against a two-pass computation, the scaling's clip and floor, the checkpoint blob
// as untrusted input, the acting policy, and through the runtime: the statistics are
// exactly those of the observations in the replay, evaluation from a checkpoint uses
// the policy's own scaling, and transfer carries or refuses it. (Determinism and
// exact resume with normalisation on: test_training.cpp.)
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "ho2/ad/parameter_set.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/rng.hpp"
#include "ho2/runtime/acting_policy.hpp"
#include "ho2/runtime/checkpoint.hpp"
#include "ho2/runtime/experiment.hpp"
#include "ho2/runtime/observation_normalizer.hpp"
#include "ho2/runtime/replay.hpp"
#include "ho2/runtime/trainer.hpp"
#include "ho2/runtime/transfer.hpp"

namespace fs = std::filesystem;
using namespace ho2;

namespace {

ExperimentConfig config(std::vector<std::string> overrides) {
  overrides.insert(overrides.begin(), {"runner.normalize_observations=true", "runner.checkpoint_replay=true",
                                       "runner.env_steps=1200", "runner.eval_every=600", "runner.log_every=300",
                                       "runner.checkpoint_every=600"});
  return load_experiment(fs::path(HO2_SOURCE_DIR) / "configs" / "pointmass.toml", overrides);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ho2_test_normalization_" + name);
  fs::remove_all(dir);
  return dir;
}

// Rows of `dims` values with very different offsets and spreads per dimension.
std::vector<float> sample_rows(int rows, int dims, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<float> out;
  for (int r = 0; r < rows; ++r)
    for (int i = 0; i < dims; ++i) out.push_back(static_cast<float>(1000.0 * i + std::pow(10.0, i - 1) * rng.normal()));
  return out;
}

ObservationMoments moments_of(const std::vector<float>& rows, int dims) {
  ObservationMoments m(dims);
  m.add(rows);
  return m;
}

}  // namespace

TEST_CASE("moments merged batch by batch equal a two-pass mean and variance") {
  constexpr int kDims = 4, kRows = 1000;
  const std::vector<float> rows = sample_rows(kRows, kDims, 7);
  ObservationMoments merged(kDims);
  std::size_t at = 0;
  for (int chunk = 1; at < rows.size(); chunk = chunk * 3 % 97 + 1) {  // uneven chunks, one row and up
    const std::size_t n = std::min(rows.size() - at, static_cast<std::size_t>(chunk * kDims));
    merged.add(std::span<const float>(rows).subspan(at, n));
    at += n;
  }
  CHECK(merged.count == kRows);
  for (int i = 0; i < kDims; ++i) {
    long double mean = 0, var = 0;
    for (int r = 0; r < kRows; ++r) mean += rows[static_cast<std::size_t>(r * kDims + i)];
    mean /= kRows;
    for (int r = 0; r < kRows; ++r) {
      const long double d = rows[static_cast<std::size_t>(r * kDims + i)] - mean;
      var += d * d;
    }
    var /= kRows;
    CHECK(merged.mean[static_cast<std::size_t>(i)] == doctest::Approx(static_cast<double>(mean)).epsilon(1e-12));
    CHECK(merged.m2[static_cast<std::size_t>(i)] / kRows == doctest::Approx(static_cast<double>(var)).epsilon(1e-9));
  }
  // Merging two halves' moments is the same as adding all rows at once.
  ObservationMoments first = moments_of({rows.begin(), rows.begin() + 400 * kDims}, kDims);
  first.merge(moments_of({rows.begin() + 400 * kDims, rows.end()}, kDims));
  const ObservationMoments whole = moments_of(rows, kDims);
  for (int i = 0; i < kDims; ++i) {
    CHECK(first.mean[static_cast<std::size_t>(i)] == doctest::Approx(whole.mean[static_cast<std::size_t>(i)]).epsilon(1e-12));
    CHECK(first.m2[static_cast<std::size_t>(i)] == doctest::Approx(whole.m2[static_cast<std::size_t>(i)]).epsilon(1e-9));
  }
}

TEST_CASE("the scaling standardises, clips and floors the standard deviation; no data is the identity") {
  ObservationMoments empty(2);
  CHECK(empty.scaling(5).identity());
  std::vector<float> untouched = {3.f, -4.f};
  empty.scaling(5).apply(untouched);
  CHECK(untouched == std::vector<float>{3.f, -4.f});

  // Dimension 0: values 1 and 3 (mean 2, std 1). Dimension 1: constant 5 (std 0 -> the floor).
  const ObservationMoments m = moments_of({1.f, 5.f, 3.f, 5.f}, 2);
  const ObservationScaling s = m.scaling(5);
  std::vector<float> x = {4.f, 5.001f};
  s.apply(x);
  CHECK(x[0] == doctest::Approx(2.0));
  CHECK(x[1] == doctest::Approx(0.001 / ObservationMoments::kMinStd).epsilon(1e-3));
  std::vector<float> far = {100.f, -100.f};
  s.apply(far);
  CHECK(far == std::vector<float>{5.f, -5.f});
  Matrix rows(2, 2);
  rows << 4.f, 5.f, 0.f, 5.f;
  s.apply_rows(rows);
  CHECK(rows(0, 0) == doctest::Approx(2.0));
  CHECK(rows(1, 0) == doctest::Approx(-2.0));
  CHECK(rows(1, 1) == 0.f);
}

TEST_CASE("moments round-trip through save and load; a bad blob is a SerializationError") {
  const ObservationMoments m = moments_of(sample_rows(50, 3, 3), 3);
  const std::string blob = m.save();
  const ObservationMoments back = ObservationMoments::load(blob, 3);
  CHECK(back.count == m.count);
  CHECK(back.mean == m.mean);
  CHECK(back.m2 == m.m2);
  CHECK_THROWS_AS(ObservationMoments::load(blob, 4), SerializationError);
  CHECK_THROWS_AS(ObservationMoments::load(blob.substr(0, blob.size() - 1), 3), SerializationError);
  CHECK_THROWS_AS(ObservationMoments::load(blob + "x", 3), SerializationError);
  // Offsets: i32 size, f64 count, 3 f64 means, 3 f64 m2.
  const auto with_double = [&](std::size_t offset, double v) {
    std::string b = blob;
    std::memcpy(b.data() + offset, &v, sizeof v);
    return b;
  };
  CHECK_THROWS_AS(ObservationMoments::load(with_double(4, -1.0), 3), SerializationError);
  CHECK_THROWS_AS(ObservationMoments::load(with_double(12, std::nan("")), 3), SerializationError);
  CHECK_THROWS_AS(ObservationMoments::load(with_double(12 + 3 * 8, -2.0), 3), SerializationError);
  CHECK_THROWS_AS(ObservationMoments::load(with_double(12 + 3 * 8, INFINITY), 3), SerializationError);
}

TEST_CASE("an acting policy with a scaling acts as the unscaled one on the scaled observation") {
  const Experiment experiment(config({}));
  const int size = experiment.env().observation_size;
  auto parameters = experiment.make_policy();
  ActingPolicy scaled(experiment), plain(experiment);
  const ObservationScaling s = moments_of(sample_rows(20, size, 5), size).scaling(5);
  scaled.copy_parameters(parameters->parameters(), s);
  plain.copy_parameters(parameters->parameters(), {});
  std::vector<float> observation = sample_rows(1, size, 11), scaled_observation = observation;
  s.apply(scaled_observation);
  REQUIRE(scaled_observation != observation);
  std::vector<float> a(static_cast<std::size_t>(experiment.env().action_size)), b = a, c = a;
  OptionState sa, sb, sc;
  Rng ra(1), rb(1), rc(1);
  scaled.act({observation}, 0, sa, ra, false, a);
  plain.act({scaled_observation}, 0, sb, rb, false, b);
  plain.act({observation}, 0, sc, rc, false, c);
  CHECK(a == b);
  CHECK(a != c);
}

TEST_CASE("a run's statistics are those of the observations of every episode in its replay") {
  const fs::path dir = fresh_dir("replay");
  const ExperimentConfig cfg = config({});
  const TrainSummary summary = train(cfg, dir);
  const CheckpointState end = read_checkpoint(summary.last_checkpoint);
  const Experiment experiment(cfg);
  const int size = experiment.env().observation_size;
  const ObservationMoments stats = ObservationMoments::load(end.observation_moments, size);
  const ObservationMoments policy = ObservationMoments::load(end.policy_observation_moments, size);

  ReplayBuffer replay(experiment.env(), cfg.runner.get_int("replay_capacity"));
  std::istringstream archive(end.replay);
  replay.load(archive);
  ObservationMoments expected(size);
  for (const Episode& e : replay.stored_episodes()) expected.add(e.observations);
  REQUIRE(expected.count > 1000);
  CHECK(stats.count == expected.count);
  for (int i = 0; i < size; ++i) {
    const auto k = static_cast<std::size_t>(i);
    CHECK(stats.mean[k] == doctest::Approx(expected.mean[k]).epsilon(1e-9));
    CHECK(stats.m2[k] == doctest::Approx(expected.m2[k]).epsilon(1e-9));
  }
  // The policy was trained with the statistics of some step before the end.
  CHECK(policy.count > 0);
  CHECK(policy.count <= stats.count);
}

TEST_CASE("evaluating a checkpoint uses the scaling its policy was trained with") {
  const fs::path dir = fresh_dir("evaluate");
  const TrainSummary summary = train(config({}), dir);
  CheckpointState end = read_checkpoint(summary.last_checkpoint);
  const int episodes = static_cast<int>(config({}).runner.get_int("eval_episodes"));
  const EvalResult again = evaluate_checkpoint(end, dir / "config.toml", episodes);
  CHECK(again.return_mean == end.evaluations.back().return_mean);
  end.policy_observation_moments.clear();  // the same parameters on raw observations
  CHECK(evaluate_checkpoint(end, dir / "config.toml", episodes).return_mean != again.return_mean);
}

TEST_CASE("transfer carries the source policy's statistics, and refuses a source normalised otherwise") {
  const fs::path source = fresh_dir("transfer_source");
  train(config({"runner.env_steps=600"}), source);
  const CheckpointState src = read_checkpoint(*latest_checkpoint(source));
  const int size = Experiment(config({})).env().observation_size;
  const double source_count = ObservationMoments::load(src.policy_observation_moments, size).count;
  REQUIRE(source_count > 0);
  const std::string from = "transfer.from=\"" + source.string() + "\"";
  const fs::path target = fresh_dir("transfer_target");
  const TrainSummary t = train(config({from, "runner.env_steps=300", "runner.checkpoint_every=300"}), target);
  const CheckpointState first = read_checkpoint(t.last_checkpoint);
  CHECK(ObservationMoments::load(first.observation_moments, size).count > source_count);

  const fs::path raw = fresh_dir("transfer_raw");
  CHECK_THROWS_AS(train(config({from, "runner.normalize_observations=false"}), raw), TransferError);
  const fs::path raw_source = fresh_dir("transfer_raw_source");
  train(config({"runner.normalize_observations=false", "runner.env_steps=300", "runner.checkpoint_every=300"}),
        raw_source);
  CHECK_THROWS_AS(train(config({"transfer.from=\"" + raw_source.string() + "\""}), fresh_dir("transfer_into")),
                  TransferError);
}
