#pragma once
// Little-endian binary records as checkpoints and distributed messages write them:
// plain values, length-prefixed byte strings, and a reader that checks every size it
// reads against the bytes left before it allocates or copies anything. The reader
// throws `ErrorT` (a typed ho2 error) naming the source and what it holds.
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace ho2 {

// FNV-1a over bytes: the checksum of checkpoints and of distributed messages' data.
inline std::uint64_t fnv1a(std::string_view data, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : data) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// Counters no run reaches (2^53: exact in a double, far from overflowing when the
// runtime adds to them); a corrupt record that passes its checksum fails on them.
constexpr std::int64_t kMaxCounter = std::int64_t(1) << 53;

class ByteWriter {
 public:
  template <class T>
  void pod(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void bytes(std::string_view s) {
    pod(static_cast<std::uint64_t>(s.size()));
    out_ += s;
  }
  std::string& str() { return out_; }

 private:
  std::string out_;
};

template <class ErrorT>
class ByteReader {
 public:
  // `source` names the file or sender; `noun` what it holds ("checkpoint", "message").
  ByteReader(std::string_view data, std::string source, std::string noun)
      : data_(data), source_(std::move(source)), noun_(std::move(noun)) {}
  template <class T>
  T pod() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string bytes() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s(data_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  // A count of records of at least `record_bytes` each, checked against the bytes
  // left before anything is allocated for them.
  std::size_t count(std::size_t record_bytes, const char* what) {
    const auto n = pod<std::uint64_t>();
    if (n > (data_.size() - pos_) / record_bytes)
      corrupt(std::to_string(n) + " " + what + " do not fit in the bytes left");
    return static_cast<std::size_t>(n);
  }
  // A non-negative counter below kMaxCounter.
  std::int64_t counter(const char* what) {
    const auto v = pod<std::int64_t>();
    if (v < 0 || v > kMaxCounter) corrupt(std::string(what) + " = " + std::to_string(v));
    return v;
  }
  std::array<std::uint64_t, 4> rng_state(const char* what) {
    const auto state = pod<std::array<std::uint64_t, 4>>();
    if (state == std::array<std::uint64_t, 4>{}) corrupt(std::string("all-zero random state of the ") + what);
    return state;
  }
  bool done() const { return pos_ == data_.size(); }
  [[noreturn]] void corrupt(const std::string& why) const {
    throw ErrorT(source_ + ": " + noun_ + " is corrupt (" + why + ")");
  }

 private:
  void need(std::uint64_t n) const {
    if (n > data_.size() - pos_) throw ErrorT(source_ + ": " + noun_ + " payload ends early");
  }
  std::string_view data_;
  std::string source_, noun_;
  std::size_t pos_ = 0;
};

}  // namespace ho2
