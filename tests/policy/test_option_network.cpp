// OptionNetwork: initial mean spread (HO2 paper, B.1) and scale, information asymmetry
// (a part's output ignores groups it does not see), multi-task heads, settings.
#include <doctest/doctest.h>

#include "ho2/experiment_config.hpp"
#include "ho2/plugin_loader.hpp"
#include "ho2/options/network_settings.hpp"
#include "ho2/options/option_network.hpp"

namespace ho2 {
namespace {

// proprio (3) | target (2) | task (2): three groups as information asymmetry splits them.
EnvSpec env_with_groups(int tasks = 2) {
  EnvSpec env;
  env.groups = {{"proprio", 0, 3}, {"target", 3, 2}, {"task", 5, 2}};
  env.observation_size = 7;
  env.action_size = 2;
  env.action_low = {-1.f, 0.f};
  env.action_high = {1.f, 4.f};
  for (int t = 0; t < tasks; ++t) env.task_names.push_back("task" + std::to_string(t));
  return env;
}

Matrix random_obs(std::uint64_t seed, int rows, int cols) {
  Rng rng(seed);
  Matrix m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(2 * rng.uniform() - 1);
  return m;
}

struct Net {
  ParameterSet params;
  Rng rng;
  OptionNetwork<float> net;
  Net(const OptionNetworkConfig& c, const EnvSpec& env, std::uint64_t seed = 1) : rng(seed), net(params, c, env, rng) {}
};

struct Values {
  Matrix mean, stddev, controller, termination;
};

Values run(Net& n, const Matrix& obs, std::span<const int> task = {}) {
  Tape tape;
  const OptionNetworkOutput<float> o = n.net.forward(tape, obs, task);
  Values v{tape.value(o.mean), tape.value(o.stddev), {}, {}};
  if (o.controller_logits) v.controller = tape.value(*o.controller_logits);
  if (o.termination_logits) v.termination = tape.value(*o.termination_logits);
  return v;
}

float max_diff(const Matrix& a, const Matrix& b) { return (a - b).cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("option means start spread between the action bounds, scales at init_scale") {
  OptionNetworkConfig c;
  c.num_options = 4;
  for (bool squash : {true, false})
    for (bool head : {false, true}) {
      c.tanh_mean = squash;
      c.head = head ? std::vector<int>{16} : std::vector<int>{};
      Net n(c, env_with_groups());
      const Values v = run(n, random_obs(2, 8, 7));
      const float lo[2] = {-1.f, 0.f}, hi[2] = {1.f, 4.f};
      for (int o = 0; o < 4; ++o)
        for (int d = 0; d < 2; ++d) {
          const float want = lo[d] + (o + 0.5f) / 4.f * (hi[d] - lo[d]);
          INFO("tanh_mean " << squash << " head layers " << head << " option " << o << " dim " << d);
          CHECK((v.mean.col(o * 2 + d).array() - want).abs().maxCoeff() < 0.05f * (hi[d] - lo[d]));
        }
      CHECK((v.stddev.array() - float(c.init_scale + c.min_scale)).abs().maxCoeff() < 0.02f);
    }
  c.spread_option_means = false;
  Net flat(c, env_with_groups());
  const Values v = run(flat, random_obs(2, 8, 7));
  CHECK((v.mean.col(0).array() - 0.f).abs().maxCoeff() < 0.1f);
  CHECK((v.mean.col(1).array() - 2.f).abs().maxCoeff() < 0.2f);
}

TEST_CASE("tanh_mean keeps every mean inside the action bounds, however far its pre-activation goes") {
  OptionNetworkConfig c;
  c.num_options = 2;
  c.torso = {8};
  for (bool squash : {true, false}) {
    c.tanh_mean = squash;
    Net n(c, env_with_groups());
    Matrix& bias = n.params.get("options.mean.bias").value;
    for (Eigen::Index j = 0; j < bias.cols(); ++j) bias(0, j) = j % 2 == 0 ? 50.f : -50.f;
    const Values v = run(n, random_obs(4, 6, 7));
    const bool inside = (v.mean.col(0).array() <= 1.f).all() && (v.mean.col(1).array() >= 0.f).all() &&
                        (v.mean.col(2).array() <= 1.f).all() && (v.mean.col(3).array() >= 0.f).all();
    CAPTURE(squash);
    CHECK(inside == squash);
    if (squash) {  // saturated at the bounds: high for even columns, low for odd ones
      CHECK(v.mean.col(0).minCoeff() == doctest::Approx(1.f));
      CHECK(v.mean.col(1).maxCoeff() == doctest::Approx(0.f));
    }
  }
}

TEST_CASE("the stddev never falls below min_scale") {
  OptionNetworkConfig c;
  c.num_options = 2;
  c.torso = {8};
  c.min_scale = 0.25;
  Net n(c, env_with_groups());
  // Drive the scale layer's pre-activation far negative.
  n.params.get("options.scale.bias").value.setConstant(-50.f);
  const Values v = run(n, random_obs(3, 5, 7));
  CHECK(v.stddev.minCoeff() >= 0.25f);
  CHECK(v.stddev.allFinite());
}

TEST_CASE("information asymmetry: a part's outputs ignore the groups it does not see") {
  OptionNetworkConfig c;
  c.num_options = 3;
  c.torso = {16, 16};
  c.option_groups = {"proprio"};
  c.controller_groups = {"proprio", "task"};
  c.termination_groups = {"proprio", "target"};
  Net n(c, env_with_groups());
  CHECK(n.net.option_columns() == std::vector<int>{0, 1, 2});
  CHECK(n.net.controller_columns() == std::vector<int>{0, 1, 2, 5, 6});
  CHECK(n.net.termination_columns() == std::vector<int>{0, 1, 2, 3, 4});
  const Matrix obs = random_obs(4, 6, 7);
  const Values base = run(n, obs);

  Matrix task_changed = obs;
  task_changed.middleCols(5, 2).setConstant(3.f);
  const Values t = run(n, task_changed);
  CHECK(max_diff(t.mean, base.mean) == 0.f);
  CHECK(max_diff(t.stddev, base.stddev) == 0.f);
  CHECK(max_diff(t.termination, base.termination) == 0.f);
  CHECK(max_diff(t.controller, base.controller) > 0.f);

  Matrix target_changed = obs;
  target_changed.middleCols(3, 2).setConstant(-3.f);
  const Values g = run(n, target_changed);
  CHECK(max_diff(g.mean, base.mean) == 0.f);
  CHECK(max_diff(g.controller, base.controller) == 0.f);
  CHECK(max_diff(g.termination, base.termination) > 0.f);

  Matrix proprio_changed = obs;
  proprio_changed.col(0).array() += 1.f;
  CHECK(max_diff(run(n, proprio_changed).mean, base.mean) > 0.f);

  // Parts that see the same groups share one torso; here three torsos exist.
  CHECK(n.params.find("torso.0.weight") != nullptr);
  CHECK(n.params.find("torso1.0.weight") != nullptr);
  CHECK(n.params.find("torso2.0.weight") != nullptr);
  OptionNetworkConfig shared;
  shared.torso = {8};
  Net one(shared, env_with_groups());
  CHECK(one.params.find("torso1.0.weight") == nullptr);

  OptionNetworkConfig bad;
  bad.option_groups = {"vision"};
  CHECK_THROWS_AS(Net(bad, env_with_groups()), std::invalid_argument);
}

TEST_CASE("multi-task heads: controller and terminations per task, options shared") {
  OptionNetworkConfig c;
  c.num_options = 3;
  c.torso = {16};
  c.head = {8};
  c.multi_task_heads = true;
  Net n(c, env_with_groups(3));
  CHECK(n.params.get("controller.0.bias").value.rows() == 3);  // one bias row per task
  Matrix obs(3, 7);
  obs.rowwise() = random_obs(5, 1, 7).row(0);  // one state, three tasks
  const std::vector<int> tasks = {0, 1, 2};
  const Values v = run(n, obs, tasks);
  CHECK(max_diff(v.mean.row(0), v.mean.row(1)) == 0.f);
  CHECK(max_diff(v.mean.row(0), v.mean.row(2)) == 0.f);
  CHECK(max_diff(v.controller.row(0), v.controller.row(1)) > 0.f);
  CHECK(max_diff(v.termination.row(1), v.termination.row(2)) > 0.f);
  // Row r uses head task[r], whatever the other rows are.
  const std::vector<int> same = {1, 1, 1};
  const Values s = run(n, obs, same);
  CHECK(max_diff(s.controller.row(0), v.controller.row(1)) < 1e-5f);
  CHECK(max_diff(s.termination.row(2), v.termination.row(1)) < 1e-5f);
  const std::vector<int> out_of_range = {0, 3, 1};
  CHECK_THROWS_AS(run(n, obs, out_of_range), std::invalid_argument);
}

TEST_CASE("parts are present as configured") {
  OptionNetworkConfig c;
  c.torso = {8};
  c.num_options = 1;
  Net flat(c, env_with_groups());
  const Values f = run(flat, random_obs(6, 2, 7));
  CHECK(f.controller.size() == 0);
  CHECK(f.termination.size() == 0);
  c.num_options = 3;
  c.terminations = false;
  Net mixture(c, env_with_groups());
  const Values m = run(mixture, random_obs(6, 2, 7));
  CHECK(m.controller.cols() == 3);
  CHECK(m.termination.size() == 0);
}

TEST_CASE("network settings: defaults follow paper Table 3") {
  const std::vector<SettingSpec> table = {policy_settings::kTorso,
                                          policy_settings::kHead,
                                          policy_settings::kActivation,
                                          policy_settings::kLayerNormFirst,
                                          policy_settings::kNumOptions,
                                          policy_settings::kInitScale,
                                          policy_settings::kMinScale,
                                          policy_settings::kSpreadOptionMeans,
                                          policy_settings::kTanhMean,
                                          policy_settings::kMultiTaskHeads,
                                          policy_settings::kOptionGroups,
                                          policy_settings::kControllerGroups,
                                          policy_settings::kTerminationGroups};
  const Settings s =
      resolve_settings(make_schema(table.data(), static_cast<std::uint32_t>(table.size())), "policy", {});
  const OptionNetworkConfig c = policy_settings::network_config(s, true, true);
  CHECK(c.torso == std::vector<int>{256, 256});
  CHECK(c.head.empty());
  CHECK(c.activation == Activation::Elu);
  CHECK(c.layer_norm_first);
  CHECK(c.num_options == 4);
  CHECK(c.spread_option_means);
  CHECK(c.tanh_mean);
  CHECK_FALSE(c.multi_task_heads);
  const Settings t = resolve_settings(make_schema(table.data(), static_cast<std::uint32_t>(table.size())), "policy",
                                      {"activation=\"relu\"", "head=[100]", "option_groups=[\"proprio\"]"});
  const OptionNetworkConfig d = policy_settings::network_config(t, true, true);
  CHECK(d.activation == Activation::Relu);
  CHECK(d.head == std::vector<int>{100});
  CHECK(d.option_groups == std::vector<std::string>{"proprio"});
}

}  // namespace ho2

namespace ho2 {
namespace {

// proprio (3) | task (2) floats, then two 6x5 RGB cameras "front" and "side".
EnvSpec env_with_images() {
  EnvSpec env = env_with_groups();
  env.groups = {{"proprio", 0, 3}, {"task", 3, 2}};
  env.observation_size = 5;
  env.add_image("front", 6, 5);
  env.add_image("side", 6, 5);
  return env;
}

OptionNetworkConfig small_conv_config() {
  OptionNetworkConfig c;
  c.num_options = 2;
  c.torso = {8};
  c.conv = {{4, 3}, {3, 2}, {1, 2}};
  return c;
}

}  // namespace

TEST_CASE("camera images: stacked channel-wise, through a conv torso, seen only by the parts that name them") {
  const EnvSpec env = env_with_images();
  REQUIRE(env.input_size() == 5 + 2 * 90);
  const StackedImages both = stacked_images(env, {});
  CHECK(both.height == 6);
  CHECK(both.width == 5);
  CHECK(both.channels == 6);
  // Pixel 0: front's three channels, then side's; pixel 1 follows.
  CHECK(std::vector<int>(both.columns.begin(), both.columns.begin() + 9) ==
        std::vector<int>{5, 6, 7, 95, 96, 97, 8, 9, 10});
  CHECK(stacked_images(env, {"proprio"}).empty());

  OptionNetworkConfig c = small_conv_config();
  c.option_groups = {"proprio"};
  c.controller_groups = {"proprio", "side", "task"};
  c.termination_groups = {"front"};
  Net n(c, env);
  CHECK(n.params.find("torso.conv.0.weight") == nullptr);  // the options see no image
  CHECK(n.params.find("torso1.conv.0.weight") != nullptr);
  CHECK(n.params.find("torso1.conv.1.weight")->value.rows() == 2 * 2 * 4);  // kernel 2, 4 channels in
  CHECK(n.params.find("torso2.conv.0.weight")->value.rows() == 3 * 3 * 3);  // one camera: 3 channels
  // 6x5 -> (k3, s1) 4x3 x4 -> (k2, s2) 2x1 x3 = 6 features beside proprio and task.
  CHECK(n.params.find("torso1.0.weight")->value.rows() == 3 + 2 + 6);
  CHECK(n.params.find("torso2.0.weight")->value.rows() == 6);

  const Matrix obs = random_obs(9, 4, env.input_size()).cwiseAbs();
  const Values base = run(n, obs);
  Matrix side_changed = obs;
  side_changed.middleCols(95, 90).setConstant(0.5f);
  const Values s = run(n, side_changed);
  CHECK(max_diff(s.mean, base.mean) == 0.f);
  CHECK(max_diff(s.termination, base.termination) == 0.f);
  CHECK(max_diff(s.controller, base.controller) > 0.f);
  Matrix front_changed = obs;
  front_changed.middleCols(5, 90).setConstant(0.5f);
  const Values f = run(n, front_changed);
  CHECK(max_diff(f.controller, base.controller) == 0.f);
  CHECK(max_diff(f.termination, base.termination) > 0.f);

  CHECK_THROWS_AS(run(n, random_obs(1, 2, 5)), std::invalid_argument);  // images missing
  EnvSpec uneven = env;
  uneven.images.back().height = 5;
  CHECK_THROWS_AS(Net(small_conv_config(), uneven), std::invalid_argument);  // cannot stack 6x5 with 5x5
  OptionNetworkConfig too_deep = small_conv_config();
  too_deep.conv = {{4, 4, 4}, {3, 3, 3}, {1, 1, 1}};
  CHECK_THROWS_AS(Net(too_deep, env), std::invalid_argument);
}

TEST_CASE("camera images: gradients of the conv torso parameters in double match finite differences") {
  const EnvSpec env = env_with_images();
  OptionNetworkConfig c = small_conv_config();
  c.controller_groups = {"proprio", "front", "side"};
  ParameterSetD params;
  Rng rng(3);
  OptionNetwork<double> net(params, c, env, rng);
  MatrixD obs(3, env.input_size());
  Rng data(5);
  for (Eigen::Index i = 0; i < obs.size(); ++i) obs.data()[i] = data.uniform();
  // sum(mean^2) + sum(controller logits^2): both conv torsos feed it.
  const auto objective = [&](TapeD& tape) {
    const OptionNetworkOutput<double> o = net.forward(tape, obs, {});
    return sum(o.mean * o.mean) + sum(*o.controller_logits * *o.controller_logits);
  };
  const auto loss = [&] {
    TapeD tape;
    return tape.value(objective(tape))(0, 0);
  };
  TapeD tape;
  params.zero_grad();
  tape.backward(objective(tape));
  int checked = 0;
  for (const char* name : {"torso.conv.0.weight", "torso.conv.1.bias", "torso1.conv.0.bias", "torso1.conv.1.weight"}) {
    ParameterD* p = params.find(name);
    REQUIRE(p != nullptr);
    for (Eigen::Index i = 0; i < p->value.size(); i += 3) {
      const double keep = p->value.data()[i], eps = 1e-6;
      p->value.data()[i] = keep + eps;
      const double up = loss();
      p->value.data()[i] = keep - eps;
      const double down = loss();
      p->value.data()[i] = keep;
      const double numeric = (up - down) / (2 * eps), analytic = p->grad.data()[i];
      CHECK(std::abs(numeric - analytic) <= 1e-6 + 1e-5 * std::max(std::abs(numeric), std::abs(analytic)));
      ++checked;
    }
  }
  CHECK(checked > 10);
}

}  // namespace ho2
