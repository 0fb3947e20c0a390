#pragma once
// Versioned binary tensor archives for parameters and optimizer state.
//
// Layout (little-endian): magic "HO2TENSR" (8 bytes), u32 format version, u32 scalar
// size in bytes, u32 kind length + kind ("parameters", "adam", ...), u64 metadata
// (e.g. the Adam step count), u64 tensor count, then per tensor: u32 name length +
// name, u64 rows, u64 cols, rows * cols row-major scalars. Readers validate everything
// and report a truncated, foreign, wrong-version or mismatched file with a
// SerializationError; a failed load leaves its target unchanged.
#include "ho2/ad/parameter_set.hpp"
#include "ho2/errors.hpp"

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace ho2 {

// Thrown for any unreadable, truncated or mismatched archive (a typed error of the
// framework, so whoever reads untrusted state can catch ho2::Error alone).
class SerializationError : public Error {
 public:
  using Error::Error;
};

inline constexpr std::uint32_t kTensorArchiveVersion = 1;

template <class T>
struct NamedTensor {
  std::string name;
  MatrixT<T> value;
};

// A tensor to write: a name and a matrix owned elsewhere.
template <class T>
struct TensorView {
  std::string_view name;
  const MatrixT<T>* value;
};

template <class T>
struct TensorArchive {
  std::uint64_t metadata = 0;
  std::vector<NamedTensor<T>> tensors;
};

// Writes an archive of the given kind; throws SerializationError if the stream fails.
template <class T>
void write_tensor_archive(std::ostream& os, std::string_view kind, std::uint64_t metadata,
                          const std::vector<TensorView<T>>& tensors);
// Reads an archive, requiring the given kind, this format version and scalar size.
template <class T>
TensorArchive<T> read_tensor_archive(std::istream& is, std::string_view kind);
// Checks that an archive holds exactly the expected names and shapes, in order.
template <class T>
void check_tensor_layout(const TensorArchive<T>& archive, const std::vector<std::string>& names,
                         const std::vector<std::pair<Eigen::Index, Eigen::Index>>& shapes);

// Saves all parameter values (kind "parameters").
template <class T> void save_parameters(const BasicParameterSet<T>& params, std::ostream& os);
// Loads parameter values; names and shapes must match the set exactly.
template <class T> void load_parameters(BasicParameterSet<T>& params, std::istream& is);
// Saves all parameter values to a file.
template <class T> void save_parameters(const BasicParameterSet<T>& params, const std::filesystem::path& path);
// Loads parameter values from a file.
template <class T> void load_parameters(BasicParameterSet<T>& params, const std::filesystem::path& path);

}  // namespace ho2
