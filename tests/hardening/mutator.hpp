#pragma once
// Deterministic input mutation for the hardening tests: a seed gives the same inputs
// on every machine (ho2::Rng), so a failure reproduces from its index alone.
//
// Each mutated input is one corpus entry with one to three of the kinds below
// stacked. Text kinds write what a TOML parser trips over (huge literals, brackets);
// binary kinds write what a length or count field trips over (extreme integers,
// repeated records).
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "ho2/rng.hpp"

namespace ho2_hardening {

enum class Mutation { BitFlip, Truncate, Splice, HugeNumber, DeepNesting, LongString, NulBytes };
inline constexpr std::array kMutations = {Mutation::BitFlip,     Mutation::Truncate,   Mutation::Splice,
                                          Mutation::HugeNumber,  Mutation::DeepNesting, Mutation::LongString,
                                          Mutation::NulBytes};

inline const char* mutation_name(Mutation m) {
  switch (m) {
    case Mutation::BitFlip: return "bit flips";
    case Mutation::Truncate: return "truncation";
    case Mutation::Splice: return "splice";
    case Mutation::HugeNumber: return "huge number";
    case Mutation::DeepNesting: return "deep nesting";
    case Mutation::LongString: return "long string";
    case Mutation::NulBytes: return "NUL bytes";
  }
  return "?";
}

enum class Format { Text, Binary };

class Mutator {
 public:
  Mutator(std::uint64_t seed, Format format) : rng_(seed), format_(format) {}

  // A mutated copy of a random corpus entry.
  std::string mutate(const std::vector<std::string>& corpus) { return mutate(pick(corpus), corpus); }
  // A mutated copy of `input`; splices take their other half from `corpus`.
  std::string mutate(std::string input, const std::vector<std::string>& corpus) {
    const int rounds = 1 + static_cast<int>(below(3));
    for (int i = 0; i < rounds; ++i) apply(kMutations[below(kMutations.size())], input, corpus);
    return input;
  }
  void apply(Mutation m, std::string& s, const std::vector<std::string>& corpus) {
    ++applied_[static_cast<std::size_t>(m)];
    switch (m) {
      case Mutation::BitFlip: return flip_bits(s);
      case Mutation::Truncate: return truncate(s);
      case Mutation::Splice: return splice(s, pick(corpus));
      case Mutation::HugeNumber: return format_ == Format::Text ? huge_literal(s) : huge_integer(s);
      case Mutation::DeepNesting: return format_ == Format::Text ? nest(s) : repeat_chunk(s);
      case Mutation::LongString: return long_string(s);
      case Mutation::NulBytes: return nul_bytes(s);
    }
  }

  // How often each kind was applied so far (the tests report it).
  std::size_t applied(Mutation m) const { return applied_[static_cast<std::size_t>(m)]; }

  // Uniform in [0, n); n > 0.
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(rng_.next() % n); }
  bool chance(double p) { return rng_.uniform() < p; }
  const std::string& pick(const std::vector<std::string>& corpus) { return corpus[below(corpus.size())]; }

 private:
  std::size_t position(const std::string& s) { return below(s.size() + 1); }

  void flip_bits(std::string& s) {
    if (s.empty()) return;
    for (std::size_t n = 1 + below(8); n > 0; --n) s[below(s.size())] ^= static_cast<char>(1u << below(8));
  }
  // Keeps a prefix, or cuts a range out of the middle.
  void truncate(std::string& s) {
    const std::size_t at = position(s);
    if (chance(0.5)) s.resize(at);
    else s.erase(at, below(s.size() - at + 1));
  }
  // This input's head, the other's tail, at independent cut points.
  void splice(std::string& s, const std::string& other) {
    s = s.substr(0, position(s)) + other.substr(below(other.size() + 1));
  }
  // Replaces a run of digits (or inserts at random) with a number no field holds.
  void huge_literal(std::string& s) {
    static constexpr std::array<const char*, 12> kHuge = {
        "99999999999999999999999999", "-9223372036854775809", "9223372036854775807", "18446744073709551616",
        "1e999",                      "-1e-999",              "nan",                 "-inf",
        "0x7fffffffffffffff",         "2147483648",           "-0",                  "1_000_000_000_000_000_000"};
    std::size_t at = position(s);
    std::size_t length = 0;
    const auto digit = [&](std::size_t i) { return i < s.size() && s[i] >= '0' && s[i] <= '9'; };
    const std::size_t digit_at = s.find_first_of("0123456789", at);
    if (digit_at != std::string::npos) {
      at = digit_at;
      while (digit(at + length)) ++length;
    }
    s.replace(at, length, kHuge[below(kHuge.size())]);
  }
  // Overwrites 1, 2, 4 or 8 bytes with an extreme value, as a length or count field reads it.
  void huge_integer(std::string& s) {
    static constexpr std::array<std::uint64_t, 8> kExtreme = {~0ull,         1ull << 63, (1ull << 63) - 1, 1ull << 32,
                                                              0xFFFFFFFFull, 0x80000000, 0x7FFFFFFF,       0};
    const std::size_t width = std::size_t(1) << below(4);
    if (s.size() < width) return;
    const std::uint64_t v = kExtreme[below(kExtreme.size())];
    std::memcpy(s.data() + below(s.size() - width + 1), &v, width);  // little-endian: the low bytes
  }
  // Opens many levels of arrays, inline tables or dotted keys at one place.
  void nest(std::string& s) {
    static constexpr std::array<const char*, 6> kOpeners = {"[", "{a=", "a.", "[[", "{", "[{a=["};
    const std::size_t depth = std::size_t(1) << (4 + below(12));  // 16 .. 32768
    std::string run;
    const char* opener = kOpeners[below(kOpeners.size())];
    for (std::size_t i = 0; i < depth; ++i) run += opener;
    s.insert(position(s), run);
  }
  // The binary counterpart of nesting: one chunk repeated, as a count that says "more".
  void repeat_chunk(std::string& s) {
    if (s.empty()) return;
    const std::size_t at = below(s.size());
    const std::string chunk = s.substr(at, 1 + below(std::min<std::size_t>(64, s.size() - at)));
    std::string run;
    for (std::size_t n = 2 + below(256); n > 0; --n) run += chunk;
    s.insert(at, run);
  }
  void long_string(std::string& s) {
    static constexpr std::array<char, 8> kFill = {'a', '"', '\\', '\xff', '#', '\n', '\'', '9'};
    const std::size_t length = std::size_t(1) << (6 + below(11));  // 64 B .. 64 KiB
    s.insert(position(s), std::string(length, kFill[below(kFill.size())]));
  }
  void nul_bytes(std::string& s) {
    for (std::size_t n = 1 + below(16); n > 0; --n) {
      const std::size_t at = position(s);
      if (chance(0.5) && at < s.size()) s[at] = '\0';
      else s.insert(at, 1, '\0');
    }
  }

  ho2::Rng rng_;
  Format format_;
  std::array<std::size_t, kMutations.size()> applied_{};
};

}  // namespace ho2_hardening
