// Sequential transfer (HO2 paper, appendix B.3) through the runtime on the point mass: options
// pre-trained on two tasks are taken into a run on the third (task counts differ),
// frozen or fine-tuned; mismatched parameters are refused with a TransferError.
#include <doctest/doctest.h>

#include <filesystem>
#include <sstream>

#include "ho2/ad/adam.hpp"
#include "ho2/ad/grad_clip.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/runtime/checkpoint.hpp"
#include "ho2/runtime/experiment.hpp"
#include "ho2/runtime/trainer.hpp"
#include "ho2/runtime/transfer.hpp"

namespace fs = std::filesystem;
using namespace ho2;

namespace {

ExperimentConfig config(std::vector<std::string> overrides) {
  // Multi-task heads so that the controller and terminations are per task.
  overrides.insert(overrides.begin(), {"policy.multi_task_heads=true", "runner.eval_episodes=2",
                                       "runner.log_every=200", "runner.min_replay=100", "runner.batch_size=8"});
  return load_experiment(fs::path(HO2_SOURCE_DIR) / "configs" / "pointmass.toml", overrides);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ho2_test_transfer_" + name);
  fs::remove_all(dir);
  return dir;
}

std::vector<NamedTensor<float>> policy_tensors(const CheckpointState& c) {
  std::istringstream in(c.policy);
  return read_tensor_archive<float>(in, "parameters").tensors;
}

const Matrix& tensor(const std::vector<NamedTensor<float>>& tensors, const std::string& name) {
  for (const auto& t : tensors)
    if (t.name == name) return t.value;
  FAIL("no tensor " << name);
  throw std::logic_error("unreachable");
}

// The pre-trained source: HO2 on target_0 and target_1 (two controller heads).
const fs::path& source_run() {
  static const fs::path dir = [] {
    const fs::path d = fresh_dir("source");
    train(config({"runner.tasks=[\"target_0\", \"target_1\"]", "runner.env_steps=600", "runner.eval_every=600",
                  "runner.checkpoint_every=600"}),
          d);
    return d;
  }();
  return dir;
}

const std::vector<std::string> kFinal = {"runner.tasks=[\"target_2\"]", "runner.env_steps=500", "runner.eval_every=500",
                                         "runner.checkpoint_every=500"};

std::vector<std::string> with(std::vector<std::string> base, const std::vector<std::string>& more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}

}  // namespace

TEST_CASE("parameter parts: options with their torso, controller, terminations") {
  CHECK(parameter_in_part("options.mean.weight", "options"));
  CHECK(parameter_in_part("options.2.0.bias", "options"));
  CHECK(parameter_in_part("torso.0.weight", "options"));
  CHECK_FALSE(parameter_in_part("torso1.0.weight", "options"));
  CHECK(parameter_in_part("controller.0.weight", "controller"));
  CHECK_FALSE(parameter_in_part("controller.0.weight", "options"));
  CHECK(parameter_in_part("termination.1.bias", "terminations"));
  CHECK_FALSE(parameter_in_part("termination.1.bias", "controller"));
}

TEST_CASE("runner.tasks: the run sees a subset of the simulator's tasks") {
  const Experiment e(config({"runner.tasks=[\"target_2\", \"target_0\"]"}));
  CHECK(e.env().task_names == std::vector<std::string>{"target_2", "target_0"});
  auto sim = e.make_simulator();
  std::vector<float> obs(static_cast<std::size_t>(e.env().observation_size)), rewards(2), action(2, 0.f);
  sim->reset(3, 0, obs);  // subset task 0 is the simulator's target_2: its one-hot says so
  const ObservationGroup* task = e.env().group("task");
  REQUIRE(task != nullptr);
  CHECK(obs[static_cast<std::size_t>(task->offset + 2)] == 1.f);
  sim->step(action, obs, rewards);
  CHECK_THROWS_AS(Experiment(config({"runner.tasks=[\"target_7\"]"})), ConfigError);
  CHECK_THROWS_AS(load_experiment(fs::path(HO2_SOURCE_DIR) / "configs" / "pointmass.toml", {"transfer.reuse=[\"legs\"]"}),
                  ConfigError);
}

TEST_CASE("transfer: options taken across a change of task count equal the source's") {
  const CheckpointState source = read_checkpoint(*latest_checkpoint(source_run()));
  const auto src = policy_tensors(source);
  const Experiment final_task(config(with(kFinal, {"transfer.from=\"" + source_run().string() + "\""})));
  REQUIRE(final_task.env().num_tasks() == 1);
  auto policy = final_task.make_policy();
  auto fresh = final_task.make_policy();
  const TransferResult r = apply_transfer(final_task.config().transfer, policy->parameters());
  CHECK(r.checkpoint == *latest_checkpoint(source_run()));
  CHECK_FALSE(r.taken.empty());
  CHECK_FALSE(r.frozen);
  int options = 0, others = 0;
  for (const Parameter& p : policy->parameters()) {
    if (parameter_in_part(p.name, "options")) {
      ++options;
      CHECK_MESSAGE(p.value == tensor(src, p.name), p.name);
      CHECK(p.trainable);
    } else {
      ++others;  // the new controller and terminations start as a fresh run's
      CHECK_MESSAGE(p.value == fresh->parameters().get(p.name).value, p.name);
    }
  }
  CHECK(options > 0);
  CHECK(others > 0);
  CHECK(static_cast<int>(r.taken.size()) == options);
}

TEST_CASE("transfer with fine_tune = false: options bit-identical after learning, the controller moves") {
  const CheckpointState source = read_checkpoint(*latest_checkpoint(source_run()));
  const auto src = policy_tensors(source);
  const fs::path dir = fresh_dir("frozen");
  const ExperimentConfig cfg =
      config(with(kFinal, {"transfer.from=\"" + source_run().string() + "\"", "transfer.fine_tune=false"}));
  const TrainSummary s = train(cfg, dir);
  REQUIRE(s.learner_steps > 10);
  const auto end = policy_tensors(read_checkpoint(s.last_checkpoint));
  auto fresh = Experiment(cfg).make_policy();
  int moved = 0;
  for (const auto& t : end) {
    if (parameter_in_part(t.name, "options")) {
      CHECK_MESSAGE(t.value == tensor(src, t.name), t.name);
    } else if (parameter_in_part(t.name, "controller") && t.value != fresh->parameters().get(t.name).value) {
      ++moved;
    }
  }
  CHECK(moved > 0);
  // fine_tune = true: the same run changes the options.
  const TrainSummary tuned = train(
      config(with(kFinal, {"transfer.from=\"" + source_run().string() + "\"", "transfer.fine_tune=true"})),
      fresh_dir("tuned"));
  const auto tuned_end = policy_tensors(read_checkpoint(tuned.last_checkpoint));
  CHECK(tensor(tuned_end, "options.mean.weight") != tensor(src, "options.mean.weight"));
}

TEST_CASE("transfer: a missing or differently shaped parameter is a TransferError naming it") {
  const std::string from = "transfer.from=\"" + source_run().string() + "\"";
  auto attempt = [&](const std::vector<std::string>& overrides) {
    const Experiment e(config(with(kFinal, with({from}, overrides))));
    auto policy = e.make_policy();
    apply_transfer(e.config().transfer, policy->parameters());
  };
  // Other torso widths: same names, other shapes.
  CHECK_THROWS_WITH_AS(attempt({"policy.torso=[32, 32]"}), doctest::Contains("'torso.0.weight'"), TransferError);
  // Per-option heads: names the source does not have.
  CHECK_THROWS_WITH_AS(attempt({"policy.head=[16]"}), doctest::Contains("'options.0.0.weight'"), TransferError);
  // Another option count: the joint mean layer differs in shape.
  CHECK_THROWS_WITH_AS(attempt({"policy.num_options=4"}), doctest::Contains("'options.mean.weight'"), TransferError);
  // The controller heads are per task: two in the source, one here.
  CHECK_THROWS_WITH_AS(attempt({"transfer.reuse=[\"options\", \"controller\"]"}), doctest::Contains("controller."),
                       TransferError);
  // Nothing to take from.
  CHECK_THROWS_WITH_AS(attempt({"transfer.from=\"/nonexistent/run\""}), doctest::Contains("/nonexistent/run"),
                       TransferError);
  // A failed transfer leaves the policy unchanged.
  const Experiment e(config(with(kFinal, {from, "transfer.reuse=[\"options\", \"controller\"]"})));
  auto policy = e.make_policy(), fresh = e.make_policy();
  CHECK_THROWS_AS(apply_transfer(e.config().transfer, policy->parameters()), TransferError);
  for (const Parameter& p : policy->parameters()) CHECK(p.value == fresh->parameters().get(p.name).value);
}

TEST_CASE("frozen parameters: Adam and gradient clipping leave them alone") {
  ParameterSet params;
  Parameter& a = params.add("a", 2, 2);
  Parameter& b = params.add("b", 1, 3);
  a.value.setConstant(1.f);
  b.value.setConstant(2.f);
  b.trainable = false;
  params.zero_grad();
  a.grad.setConstant(3.f);
  b.grad.setConstant(100.f);
  CHECK(grad_norm(params) == doctest::Approx(6.0));
  clip_grad_norm(params, 3.0);
  CHECK(a.grad(0, 0) == doctest::Approx(1.5f));
  CHECK(b.grad(0, 0) == 100.f);
  Adam adam(params, AdamOptions{0.1});
  adam.step();
  CHECK(a.value(0, 0) < 1.f);
  CHECK(b.value == Matrix::Constant(1, 3, 2.f));
}
