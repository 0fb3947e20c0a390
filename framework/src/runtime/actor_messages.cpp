#include "ho2/runtime/actor_messages.hpp"

#include <cmath>

#include "byte_codec.hpp"
#include "ho2/errors.hpp"

namespace ho2 {
namespace {

constexpr char kMagic[4] = {'H', 'O', '2', 'M'};
using Reader = ByteReader<MessageError>;

bool known(std::uint16_t kind) {
  switch (static_cast<MessageKind>(kind)) {
    case MessageKind::Episode: case MessageKind::Report: case MessageKind::ParamRequest: case MessageKind::Goodbye:
    case MessageKind::Failure: case MessageKind::EvalResult: case MessageKind::Params: case MessageKind::Grant:
    case MessageKind::Stop: case MessageKind::EvalRequest:
      return true;
  }
  return false;
}

void expect_done(const Reader& r, const char* what) {
  if (!r.done()) r.corrupt(std::string("trailing bytes after the ") + what);
}

template <class T>
void write_array(ByteWriter& w, const std::vector<T>& v) {
  w.str().append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
template <class T>
void read_array(Reader& r, std::vector<T>& v, std::size_t n) {
  v.resize(n);
  for (T& x : v) x = r.pod<T>();
}

}  // namespace

std::string frame(MessageKind kind, std::string_view payload) {
  ByteWriter w;
  w.str().append(kMagic, sizeof kMagic);
  w.pod(kMessageLayoutVersion);
  w.pod(static_cast<std::uint16_t>(kind));
  w.pod(static_cast<std::uint64_t>(payload.size()));
  w.pod(fnv1a(payload));
  w.str() += payload;
  return std::move(w.str());
}

Frame unframe(std::string_view bytes, const std::string& sender) {
  const std::string from = "message from " + sender;
  if (bytes.size() < kMessageHeaderBytes)
    throw MessageError(from + ": " + std::to_string(bytes.size()) + " bytes, shorter than a message header (" +
                       std::to_string(kMessageHeaderBytes) + ")");
  if (bytes.substr(0, sizeof kMagic) != std::string_view(kMagic, sizeof kMagic))
    throw MessageError(from + ": not an ho2 message (no HO2M header)");
  Reader r(bytes.substr(sizeof kMagic), from, "message");
  const auto version = r.pod<std::uint16_t>();
  if (version != kMessageLayoutVersion)
    throw MessageError(from + ": message layout version " + std::to_string(version) + ", this build speaks version " +
                       std::to_string(kMessageLayoutVersion) + " (every rank must run the same ho2)");
  const auto kind = r.pod<std::uint16_t>();
  if (!known(kind)) throw MessageError(from + ": unknown message kind " + std::to_string(kind));
  const auto length = r.pod<std::uint64_t>();
  const auto checksum = r.pod<std::uint64_t>();
  const std::string_view payload = bytes.substr(kMessageHeaderBytes);
  if (length != payload.size())
    throw MessageError(from + ": the header says " + std::to_string(length) + " payload bytes, the message has " +
                       std::to_string(payload.size()));
  if (checksum != fnv1a(payload)) throw MessageError(from + ": message is corrupt (checksum mismatch)");
  return {static_cast<MessageKind>(kind), payload};
}

std::string encode_episode(const Episode& e) {
  ByteWriter w;
  for (int v : {e.observation_size, e.image_bytes, e.action_size, e.num_tasks, e.task}) w.pod(static_cast<std::int32_t>(v));
  w.pod(static_cast<std::uint8_t>(e.terminated ? 1 : 0));
  w.pod(static_cast<std::uint64_t>(e.length()));
  write_array(w, e.observations);
  write_array(w, e.images);
  write_array(w, e.actions);
  write_array(w, e.rewards);
  std::vector<std::int32_t> options(e.options.begin(), e.options.end());
  write_array(w, options);
  write_array(w, e.log_probs);
  return std::move(w.str());
}

Episode decode_episode(std::string_view payload, const EnvSpec& env, const std::string& sender) {
  Reader r(payload, "episode from " + sender, "message");
  Episode e;
  e.observation_size = r.pod<std::int32_t>();
  e.image_bytes = r.pod<std::int32_t>();
  e.action_size = r.pod<std::int32_t>();
  e.num_tasks = r.pod<std::int32_t>();
  e.task = r.pod<std::int32_t>();
  if (e.observation_size != env.observation_size || e.image_bytes != env.image_bytes || e.action_size != env.action_size || e.num_tasks != env.num_tasks())
    r.corrupt("an episode of " + std::to_string(e.observation_size) + " observations, " +
              std::to_string(e.image_bytes) + " image bytes, " + std::to_string(e.action_size) + " actions, " +
              std::to_string(e.num_tasks) + " tasks; this experiment has " + std::to_string(env.observation_size) +
              ", " + std::to_string(env.image_bytes) + ", " + std::to_string(env.action_size) + ", " +
              std::to_string(env.num_tasks()));
  if (e.task < 0 || e.task >= e.num_tasks) r.corrupt("task " + std::to_string(e.task));
  const auto terminated = r.pod<std::uint8_t>();
  if (terminated > 1) r.corrupt("terminated flag " + std::to_string(terminated));
  e.terminated = terminated == 1;
  // Bytes per step: an observation, its images, an action, the rewards, an option
  // and a log-prob.
  const std::size_t step_bytes = sizeof(float) * static_cast<std::size_t>(e.observation_size + e.action_size + e.num_tasks + 1) +
                                 static_cast<std::size_t>(e.image_bytes) + sizeof(std::int32_t);
  const std::size_t steps = r.count(step_bytes, "steps");
  const auto n = [&](int per_step, std::size_t extra) { return steps * static_cast<std::size_t>(per_step) + extra; };
  read_array(r, e.observations, n(e.observation_size, static_cast<std::size_t>(e.observation_size)));
  read_array(r, e.images, n(e.image_bytes, static_cast<std::size_t>(e.image_bytes)));
  read_array(r, e.actions, n(e.action_size, 0));
  read_array(r, e.rewards, n(e.num_tasks, 0));
  std::vector<std::int32_t> options;
  read_array(r, options, steps);
  for (std::int32_t o : options)
    if (o < 0) r.corrupt("option " + std::to_string(o));
  e.options.assign(options.begin(), options.end());
  read_array(r, e.log_probs, steps);
  expect_done(r, "episode");
  return e;
}

std::uint64_t episode_checksum(std::string_view encoded_episode) { return fnv1a(encoded_episode); }

std::string encode_report(const ActorReport& report) {
  ByteWriter w;
  const ActorStats& s = report.stats;
  for (std::int64_t v : {report.steps, s.steps, s.episodes, s.option_changes, s.blowups}) w.pod(v);
  for (double v : {s.return_sum, s.success_sum, report.version_sum}) w.pod(v);
  return std::move(w.str());
}

ActorReport decode_report(std::string_view payload, const std::string& sender) {
  Reader r(payload, "report from " + sender, "message");
  ActorReport report;
  report.steps = r.counter("steps");
  ActorStats& s = report.stats;
  s.steps = r.counter("actor steps");
  s.episodes = r.counter("episodes");
  s.option_changes = r.counter("option changes");
  s.blowups = r.counter("blow-ups");
  s.return_sum = r.pod<double>();
  s.success_sum = r.pod<double>();
  report.version_sum = r.pod<double>();
  if (!std::isfinite(s.return_sum) || !std::isfinite(s.success_sum) || !std::isfinite(report.version_sum) ||
      report.version_sum < 0)
    r.corrupt("a non-finite or negative sum");
  expect_done(r, "report");
  return report;
}

std::string encode_params(const ParamsMessage& p) {
  ByteWriter w;
  w.pod(p.version);
  w.pod(p.scaling.clip);
  w.pod(static_cast<std::uint64_t>(p.scaling.mean.size()));
  write_array(w, p.scaling.mean);
  write_array(w, p.scaling.inverse_std);
  w.bytes(p.parameters);
  return std::move(w.str());
}

ParamsMessage decode_params(std::string_view payload, int observation_size, const std::string& sender) {
  Reader r(payload, "parameters from " + sender, "message");
  ParamsMessage p;
  p.version = r.counter("version");
  p.scaling.clip = r.pod<float>();
  const std::size_t dims = r.count(2 * sizeof(float), "scaling dimensions");
  if (dims != 0 && dims != static_cast<std::size_t>(observation_size))
    r.corrupt("a scaling of " + std::to_string(dims) + " dimensions for " + std::to_string(observation_size) +
              " observations");
  read_array(r, p.scaling.mean, dims);
  read_array(r, p.scaling.inverse_std, dims);
  p.parameters = r.bytes();
  expect_done(r, "parameters");
  return p;
}

std::string encode_counter(std::int64_t value) {
  ByteWriter w;
  w.pod(value);
  return std::move(w.str());
}

std::int64_t decode_counter(std::string_view payload, const std::string& sender, const char* what) {
  Reader r(payload, std::string(what) + " from " + sender, "message");
  const auto v = r.pod<std::int64_t>();
  if (v < -1 || v > kMaxCounter) r.corrupt(std::string(what) + " = " + std::to_string(v));
  expect_done(r, what);
  return v;
}

std::string encode_eval_result(const EvalResult& e) {
  ByteWriter w;
  w.pod(e.env_steps);
  w.pod(static_cast<std::uint64_t>(e.return_mean.size()));
  write_array(w, e.return_mean);
  write_array(w, e.success_rate);
  return std::move(w.str());
}

EvalResult decode_eval_result(std::string_view payload, int num_tasks, const std::string& sender) {
  Reader r(payload, "evaluation from " + sender, "message");
  EvalResult e;
  e.env_steps = r.counter("env steps");
  const std::size_t tasks = r.count(2 * sizeof(double), "tasks");
  if (tasks != static_cast<std::size_t>(num_tasks))
    r.corrupt("an evaluation of " + std::to_string(tasks) + " tasks; this experiment has " + std::to_string(num_tasks));
  read_array(r, e.return_mean, tasks);
  read_array(r, e.success_rate, tasks);
  for (std::size_t k = 0; k < tasks; ++k)
    if (!std::isfinite(e.return_mean[k]) || !(e.success_rate[k] >= 0 && e.success_rate[k] <= 1))
      r.corrupt("task " + std::to_string(k) + ": a non-finite return or a success rate outside [0, 1]");
  expect_done(r, "evaluation");
  return e;
}

std::string encode_goodbye(const Goodbye& g) {
  ByteWriter w;
  for (std::int64_t v : {g.episodes, g.transitions}) w.pod(v);
  w.pod(g.episode_checksum);
  w.pod(g.params_version);
  w.pod(g.params_checksum);
  w.pod(g.evaluations);
  return std::move(w.str());
}

Goodbye decode_goodbye(std::string_view payload, const std::string& sender) {
  Reader r(payload, "goodbye from " + sender, "message");
  Goodbye g;
  g.episodes = r.counter("episodes");
  g.transitions = r.counter("transitions");
  g.episode_checksum = r.pod<std::uint64_t>();
  g.params_version = r.pod<std::int64_t>();
  if (g.params_version < -1 || g.params_version > kMaxCounter) r.corrupt("parameter version");
  g.params_checksum = r.pod<std::uint64_t>();
  g.evaluations = r.counter("evaluations");
  expect_done(r, "goodbye");
  return g;
}

}  // namespace ho2
