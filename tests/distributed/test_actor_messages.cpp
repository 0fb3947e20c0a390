// The frames of a distributed run (ho2/runtime/actor_messages.hpp): every message
// kind survives a round trip bit for bit, and a frame or payload with a wrong magic,
// version, kind, length or checksum, or contents that do not fit the experiment, is a
// MessageError with a message, never read past its end. A mutation sweep over real
// frames checks that no corruption crashes or is accepted unnoticed.
#include <doctest/doctest.h>

#include <cstring>

#include "ho2/errors.hpp"
#include "ho2/rng.hpp"
#include "ho2/runtime/actor_messages.hpp"

using namespace ho2;

namespace {

EnvSpec spec() {
  EnvSpec env;
  env.observation_size = 3;
  env.action_size = 2;
  env.task_names = {"a", "b"};
  return env;
}

Episode episode(int length) {
  Episode e;
  e.observation_size = 3;
  e.action_size = 2;
  e.num_tasks = 2;
  e.task = 1;
  e.terminated = true;
  for (int t = 0; t <= length; ++t)
    for (int i = 0; i < 3; ++i) e.observations.push_back(0.5f * static_cast<float>(t) - static_cast<float>(i));
  for (int t = 0; t < length; ++t) {
    e.actions.insert(e.actions.end(), {0.1f * static_cast<float>(t), -0.2f});
    e.rewards.insert(e.rewards.end(), {1.f, static_cast<float>(t)});
    e.options.push_back(t % 3);
    e.log_probs.push_back(-0.01f * static_cast<float>(t));
  }
  return e;
}

void check_same(const Episode& a, const Episode& b) {
  CHECK(a.observations == b.observations);
  CHECK(a.image_bytes == b.image_bytes);
  CHECK(a.images == b.images);
  CHECK(a.actions == b.actions);
  CHECK(a.rewards == b.rewards);
  CHECK(a.options == b.options);
  CHECK(a.log_probs == b.log_probs);
  CHECK(a.task == b.task);
  CHECK(a.terminated == b.terminated);
}

// The error a decode of `bytes` raises ("" when it accepts them).
template <class F>
std::string rejection(F&& decode) {
  try {
    decode();
  } catch (const MessageError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("every message kind survives its round trip") {
  const Episode e = episode(5);
  const std::string framed = frame(MessageKind::Episode, encode_episode(e));
  const Frame f = unframe(framed, "actor rank 1");
  CHECK(f.kind == MessageKind::Episode);
  check_same(decode_episode(f.payload, spec(), "actor rank 1"), e);
  CHECK(framed.size() == kMessageHeaderBytes + f.payload.size());

  ActorReport r;
  r.steps = 17;
  r.stats = {17, 2, 3, 1, 4.5, 1.0};
  r.version_sum = 1234.0;
  const ActorReport r2 = decode_report(encode_report(r), "x");
  CHECK(r2.steps == 17);
  CHECK(r2.stats.episodes == 2);
  CHECK(r2.stats.option_changes == 3);
  CHECK(r2.stats.blowups == 1);
  CHECK(r2.stats.return_sum == 4.5);
  CHECK(r2.version_sum == 1234.0);

  ParamsMessage p;
  p.version = 42;
  p.scaling.mean = {1, 2, 3};
  p.scaling.inverse_std = {0.5f, 0.25f, 2};
  p.scaling.clip = 5;
  p.parameters = std::string("\0archive\xff", 9);
  const ParamsMessage p2 = decode_params(encode_params(p), 3, "rank 0");
  CHECK(p2.version == 42);
  CHECK(p2.scaling.mean == p.scaling.mean);
  CHECK(p2.scaling.inverse_std == p.scaling.inverse_std);
  CHECK(p2.scaling.clip == 5);
  CHECK(p2.parameters == p.parameters);

  CHECK(decode_counter(encode_counter(-1), "x", "request") == -1);
  CHECK(decode_counter(encode_counter(123456), "x", "credit") == 123456);

  EvalResult v;
  v.env_steps = 5000;
  v.return_mean = {12.5, -3.0};
  v.success_rate = {1.0, 0.25};
  const EvalResult v2 = decode_eval_result(encode_eval_result(v), 2, "actor rank 1");
  CHECK(v2.env_steps == 5000);
  CHECK(v2.return_mean == v.return_mean);
  CHECK(v2.success_rate == v.success_rate);

  Goodbye g{7, 300, 0xabcdef, 99, 0x1234, 3};
  const Goodbye g2 = decode_goodbye(encode_goodbye(g), "x");
  CHECK(g2.evaluations == 3);
  CHECK(g2.episodes == 7);
  CHECK(g2.transitions == 300);
  CHECK(g2.episode_checksum == 0xabcdef);
  CHECK(g2.params_version == 99);
  CHECK(g2.params_checksum == 0x1234);
}

TEST_CASE("an episode's camera images travel with it, and images of another size are refused") {
  EnvSpec env = spec();
  env.add_image("top", 2, 2);
  Episode e = episode(4);
  e.image_bytes = env.image_bytes;
  for (int i = 0; i < 5 * env.image_bytes; ++i) e.images.push_back(static_cast<std::uint8_t>(i * 7));
  check_same(decode_episode(encode_episode(e), env, "actor rank 1"), e);
  CHECK(rejection([&] { decode_episode(encode_episode(e), spec(), "actor rank 1"); }).find("12 image bytes") !=
        std::string::npos);
  e.images.pop_back();
  CHECK(!rejection([&] { decode_episode(encode_episode(e), env, "actor rank 1"); }).empty());
}

TEST_CASE("a frame with a wrong header or length is rejected with a clear error") {
  const std::string good = frame(MessageKind::Report, encode_report({}));
  const auto why = [](std::string bytes) { return rejection([&] { unframe(bytes, "actor rank 2"); }); };

  CHECK(why(good.substr(0, 10)).find("shorter than a message header") != std::string::npos);
  std::string bad = good;
  bad[0] = 'X';
  CHECK(why(bad).find("not an ho2 message") != std::string::npos);
  bad = good;
  bad[4] = 9;  // layout version 9
  CHECK(why(bad).find("message layout version 9, this build speaks version " + std::to_string(kMessageLayoutVersion)) !=
        std::string::npos);
  bad = good;
  bad[6] = 99;  // kind 99
  CHECK(why(bad).find("unknown message kind 99") != std::string::npos);
  CHECK(why(good + "x").find("the header says") != std::string::npos);
  CHECK(why(good.substr(0, good.size() - 1)).find("the header says") != std::string::npos);
  bad = good;
  bad.back() ^= 1;
  CHECK(why(bad).find("checksum mismatch") != std::string::npos);
  CHECK(why(bad).find("actor rank 2") != std::string::npos);  // names the sender
}

TEST_CASE("payloads that do not fit the experiment or their own lengths are rejected") {
  const std::string payload = encode_episode(episode(4));
  EnvSpec other = spec();
  other.observation_size = 4;
  CHECK(rejection([&] { decode_episode(payload, other, "actor rank 1"); }).find("this experiment has 4") !=
        std::string::npos);
  CHECK(rejection([&] { decode_episode(payload.substr(0, payload.size() - 3), spec(), "r"); }).find("ends early") !=
        std::string::npos);
  CHECK(rejection([&] { decode_episode(payload + "zz", spec(), "r"); }).find("trailing bytes") != std::string::npos);
  // A step count far beyond the bytes there: refused before anything is allocated.
  std::string huge = payload;
  const std::uint64_t steps = std::uint64_t(1) << 60;
  std::memcpy(huge.data() + 17, &steps, sizeof steps);
  CHECK(rejection([&] { decode_episode(huge, spec(), "r"); }).find("do not fit in the bytes left") != std::string::npos);
  CHECK(rejection([&] { decode_params(encode_params({1, {{1, 2}, {1, 1}, 5}, "p"}), 3, "rank 0"); })
            .find("a scaling of 2 dimensions for 3 observations") != std::string::npos);
  CHECK(rejection([&] { decode_counter(encode_counter(-5), "r", "credit"); }).find("credit = -5") != std::string::npos);
  CHECK(!rejection([&] { decode_report(encode_report({}) + "x", "r"); }).empty());
  EvalResult v;
  v.return_mean = {1.0};
  v.success_rate = {0.5};
  CHECK(rejection([&] { decode_eval_result(encode_eval_result(v), 2, "actor rank 1"); })
            .find("an evaluation of 1 tasks; this experiment has 2") != std::string::npos);
  v.success_rate = {1.5};
  CHECK(rejection([&] { decode_eval_result(encode_eval_result(v), 1, "actor rank 1"); })
            .find("a success rate outside [0, 1]") != std::string::npos);
}

TEST_CASE("10,000 mutated frames: each is rejected with a message or decodes to a valid episode") {
  const std::string good = frame(MessageKind::Episode, encode_episode(episode(6)));
  Rng rng(17);
  int rejected = 0, accepted = 0;
  for (int i = 0; i < 10000; ++i) {
    std::string bytes = good;
    switch (rng.next() % 4) {
      case 0: bytes[rng.next() % bytes.size()] ^= static_cast<char>(1 << (rng.next() % 8)); break;
      case 1: bytes.resize(rng.next() % bytes.size()); break;
      case 2: bytes.insert(rng.next() % bytes.size(), std::string(1 + rng.next() % 16, '\0')); break;
      default: {
        // A mutation that keeps the header right (length and checksum recomputed):
        // only the payload checks stand between it and the replay.
        std::string payload = bytes.substr(kMessageHeaderBytes);
        payload[rng.next() % payload.size()] = static_cast<char>(rng.next());
        bytes = frame(MessageKind::Episode, payload);
      }
    }
    try {
      const Frame f = unframe(bytes, "fuzz");
      const Episode e = decode_episode(f.payload, spec(), "fuzz");
      CHECK(e.observations.size() == static_cast<std::size_t>((e.length() + 1) * 3));
      ++accepted;
    } catch (const MessageError& e) {
      CHECK(std::strlen(e.what()) > 0);
      ++rejected;
    }
  }
  MESSAGE("mutated frames: " << rejected << " rejected, " << accepted << " accepted as valid episodes (float bytes)");
  CHECK(rejected + accepted == 10000);
  CHECK(rejected > 7000);  // header, length and checksum catch all but payload-preserving mutations
}
