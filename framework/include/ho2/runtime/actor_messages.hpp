#pragma once
// The messages of a distributed run (runner.distributed = "mpi", docs/distributed.md)
// as bytes: what actor ranks send the learner (finished episodes, step reports,
// parameter requests, evaluation results, a goodbye, a failure) and what it sends
// them (parameters, credits, evaluation requests, stop). Each is one frame:
//   magic "HO2M" (4 bytes), u16 layout version, u16 kind, u64 payload bytes,
//   u64 FNV-1a checksum of the payload, then the payload (little-endian fields).
// Readers check every size against the bytes there before they allocate, so a
// message with a wrong header or length is a MessageError, never read past its end.
// Independent of MPI: the transport only moves these byte strings.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "ho2/env_spec.hpp"
#include "ho2/runtime/actor.hpp"
#include "ho2/runtime/evaluator.hpp"
#include "ho2/runtime/observation_normalizer.hpp"
#include "ho2/runtime/replay.hpp"

namespace ho2 {

inline constexpr std::uint16_t kMessageLayoutVersion = 3;  // 3: episodes carry camera images
inline constexpr std::size_t kMessageHeaderBytes = 24;

enum class MessageKind : std::uint16_t {
  // actor rank -> learner
  Episode = 1,
  Report = 2,
  ParamRequest = 3,
  Goodbye = 4,
  Failure = 5,
  EvalResult = 6,
  // learner -> actor rank
  Params = 16,
  Grant = 17,
  Stop = 18,
  EvalRequest = 19,
};

// A frame's kind and payload; the payload views the bytes unframe() was given.
struct Frame {
  MessageKind kind;
  std::string_view payload;
};
std::string frame(MessageKind kind, std::string_view payload);
// `sender` names where the bytes came from, for the error.
Frame unframe(std::string_view bytes, const std::string& sender);

// Env steps an actor rank took since its previous report, what its actors counted
// over them, and the sum over those steps of the parameter version each acted with
// (the learner turns it into the policy's staleness, in learner steps).
struct ActorReport {
  std::int64_t steps = 0;
  ActorStats stats;
  double version_sum = 0;
};

// The learner's published policy: its version (the learner steps it has seen), the
// observation scaling it was trained with, and its parameters (the tensor archive of
// ho2/ad/serialization.hpp). Empty parameters: the asker's version is the newest.
struct ParamsMessage {
  std::int64_t version = 0;
  ObservationScaling scaling;
  std::string parameters;
};

// What an actor rank sent over the whole run, and the policy it holds at the end,
// for the learner to check against what it received and published.
struct Goodbye {
  std::int64_t episodes = 0;
  std::int64_t transitions = 0;
  std::uint64_t episode_checksum = 0;  // sum of episode_checksum() of the episodes sent
  std::int64_t params_version = -1;    // -1: none received
  std::uint64_t params_checksum = 0;   // fnv1a of its parameters, saved again after loading
  std::int64_t evaluations = 0;        // evaluation results sent
};

std::string encode_episode(const Episode& episode);
// Checks the episode against the experiment's sizes and its own lengths.
Episode decode_episode(std::string_view payload, const EnvSpec& env, const std::string& sender);
// Order-free checksum term of one episode (its encoded bytes' FNV-1a).
std::uint64_t episode_checksum(std::string_view encoded_episode);

std::string encode_report(const ActorReport& report);
ActorReport decode_report(std::string_view payload, const std::string& sender);

std::string encode_params(const ParamsMessage& params);
ParamsMessage decode_params(std::string_view payload, int observation_size, const std::string& sender);

// ParamRequest (the version held, -1 for none) and Grant (the total env steps the
// rank may have taken, cumulative) carry one counter.
std::string encode_counter(std::int64_t value);
std::int64_t decode_counter(std::string_view payload, const std::string& sender, const char* what);

// EvalRequest carries a counter (the env step to evaluate at); EvalResult the
// evaluation, whose tasks are checked against the experiment's `num_tasks`.
std::string encode_eval_result(const EvalResult& result);
EvalResult decode_eval_result(std::string_view payload, int num_tasks, const std::string& sender);

std::string encode_goodbye(const Goodbye& goodbye);
Goodbye decode_goodbye(std::string_view payload, const std::string& sender);

}  // namespace ho2
