#include "ho2/ad/serialization.hpp"

#include <cstring>
#include <fstream>
#include <istream>
#include <ostream>

namespace ho2 {
namespace {

constexpr char kMagic[8] = {'H', 'O', '2', 'T', 'E', 'N', 'S', 'R'};
// Bounds that no real archive reaches: a corrupted length field fails here instead of
// attempting a huge allocation.
constexpr std::uint32_t kMaxNameLength = 1u << 16;
constexpr std::uint64_t kMaxEntries = std::uint64_t(1) << 34;

template <class U>
void put(std::ostream& os, const U& v) {
  os.write(reinterpret_cast<const char*>(&v), sizeof(U));
}

void put_string(std::ostream& os, std::string_view s) {
  put(os, static_cast<std::uint32_t>(s.size()));
  os.write(s.data(), static_cast<std::streamsize>(s.size()));
}

void read_bytes(std::istream& is, char* out, std::size_t n, const char* what) {
  is.read(out, static_cast<std::streamsize>(n));
  if (static_cast<std::size_t>(is.gcount()) != n)
    throw SerializationError(std::string("tensor archive truncated while reading ") + what);
}

template <class U>
U get(std::istream& is, const char* what) {
  U v;
  read_bytes(is, reinterpret_cast<char*>(&v), sizeof(U), what);
  return v;
}

std::string get_string(std::istream& is, const char* what) {
  const auto n = get<std::uint32_t>(is, what);
  if (n > kMaxNameLength) throw SerializationError(std::string("tensor archive: implausible length of ") + what);
  std::string s(n, '\0');
  read_bytes(is, s.data(), n, what);
  return s;
}

template <class T>
std::vector<TensorView<T>> all_parameters(const BasicParameterSet<T>& params) {
  std::vector<TensorView<T>> out;
  for (const BasicParameter<T>& p : params) out.push_back({p.name, &p.value});
  return out;
}

// On seekable streams, fails before allocating when fewer than n bytes remain.
void require_remaining(std::istream& is, std::uint64_t n, const std::string& what) {
  const std::streampos here = is.tellg();
  if (here == std::streampos(-1)) return;
  is.seekg(0, std::ios::end);
  const std::streampos end = is.tellg();
  is.seekg(here);
  if (end != std::streampos(-1) && static_cast<std::uint64_t>(end - here) < n)
    throw SerializationError("tensor archive truncated while reading " + what);
}

}  // namespace

template <class T>
void write_tensor_archive(std::ostream& os, std::string_view kind, std::uint64_t metadata,
                          const std::vector<TensorView<T>>& tensors) {
  os.write(kMagic, sizeof(kMagic));
  put(os, kTensorArchiveVersion);
  put(os, static_cast<std::uint32_t>(sizeof(T)));
  put_string(os, kind);
  put(os, metadata);
  put(os, static_cast<std::uint64_t>(tensors.size()));
  for (const TensorView<T>& t : tensors) {
    put_string(os, t.name);
    put(os, static_cast<std::uint64_t>(t.value->rows()));
    put(os, static_cast<std::uint64_t>(t.value->cols()));
    os.write(reinterpret_cast<const char*>(t.value->data()), static_cast<std::streamsize>(t.value->size() * sizeof(T)));
  }
  if (!os) throw SerializationError("tensor archive: write failed");
}

template <class T>
TensorArchive<T> read_tensor_archive(std::istream& is, std::string_view kind) {
  char magic[sizeof(kMagic)];
  read_bytes(is, magic, sizeof(magic), "magic");
  if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) throw SerializationError("not an HO2 tensor archive (bad magic)");
  const auto version = get<std::uint32_t>(is, "format version");
  if (version != kTensorArchiveVersion)
    throw SerializationError("tensor archive format version " + std::to_string(version) + " is not supported (expected " +
                             std::to_string(kTensorArchiveVersion) + ")");
  const auto scalar = get<std::uint32_t>(is, "scalar size");
  if (scalar != sizeof(T))
    throw SerializationError("tensor archive holds " + std::to_string(scalar) + "-byte scalars, expected " +
                             std::to_string(sizeof(T)));
  const std::string found_kind = get_string(is, "kind");
  if (found_kind != kind)
    throw SerializationError("tensor archive holds '" + found_kind + "', expected '" + std::string(kind) + "'");
  TensorArchive<T> archive;
  archive.metadata = get<std::uint64_t>(is, "metadata");
  const auto count = get<std::uint64_t>(is, "tensor count");
  if (count > kMaxEntries) throw SerializationError("tensor archive: implausible tensor count");
  for (std::uint64_t k = 0; k < count; ++k) {
    NamedTensor<T> t;
    t.name = get_string(is, "tensor name");
    const auto rows = get<std::uint64_t>(is, "tensor shape");
    const auto cols = get<std::uint64_t>(is, "tensor shape");
    if (rows > kMaxEntries || cols > kMaxEntries || (rows != 0 && cols > kMaxEntries / rows))
      throw SerializationError("tensor archive: implausible shape of '" + t.name + "'");
    const std::string what = "data of '" + t.name + "'";
    const std::uint64_t bytes = rows * cols * sizeof(T);
    require_remaining(is, bytes, what);
    t.value.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    read_bytes(is, reinterpret_cast<char*>(t.value.data()), static_cast<std::size_t>(bytes), what.c_str());
    archive.tensors.push_back(std::move(t));
  }
  return archive;
}

template <class T>
void check_tensor_layout(const TensorArchive<T>& archive, const std::vector<std::string>& names,
                         const std::vector<std::pair<Eigen::Index, Eigen::Index>>& shapes) {
  if (archive.tensors.size() != names.size())
    throw SerializationError("tensor archive holds " + std::to_string(archive.tensors.size()) + " tensors, expected " +
                             std::to_string(names.size()));
  for (std::size_t i = 0; i < names.size(); ++i) {
    const NamedTensor<T>& t = archive.tensors[i];
    if (t.name != names[i])
      throw SerializationError("tensor archive entry " + std::to_string(i) + " is '" + t.name + "', expected '" +
                               names[i] + "'");
    if (t.value.rows() != shapes[i].first || t.value.cols() != shapes[i].second)
      throw SerializationError("tensor '" + t.name + "' is " + std::to_string(t.value.rows()) + "x" +
                               std::to_string(t.value.cols()) + " in the archive, expected " +
                               std::to_string(shapes[i].first) + "x" + std::to_string(shapes[i].second));
  }
}

template <class T>
void save_parameters(const BasicParameterSet<T>& params, std::ostream& os) {
  write_tensor_archive<T>(os, "parameters", 0, all_parameters(params));
}

template <class T>
void load_parameters(BasicParameterSet<T>& params, std::istream& is) {
  TensorArchive<T> archive = read_tensor_archive<T>(is, "parameters");
  std::vector<std::string> names;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> shapes;
  for (const BasicParameter<T>& p : params) {
    names.push_back(p.name);
    shapes.emplace_back(p.value.rows(), p.value.cols());
  }
  check_tensor_layout(archive, names, shapes);
  std::size_t i = 0;
  for (BasicParameter<T>& p : params) p.value = std::move(archive.tensors[i++].value);
}

template <class T>
void save_parameters(const BasicParameterSet<T>& params, const std::filesystem::path& path) {
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  if (!os) throw SerializationError("cannot open '" + path.string() + "' for writing");
  save_parameters(params, os);
}

template <class T>
void load_parameters(BasicParameterSet<T>& params, const std::filesystem::path& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw SerializationError("cannot open '" + path.string() + "' for reading");
  load_parameters(params, is);
}

#define HO2_INSTANTIATE(T)                                                                                     \
  template void write_tensor_archive(std::ostream&, std::string_view, std::uint64_t,                          \
                                     const std::vector<TensorView<T>>&);                                       \
  template TensorArchive<T> read_tensor_archive(std::istream&, std::string_view);                             \
  template void check_tensor_layout(const TensorArchive<T>&, const std::vector<std::string>&,                 \
                                    const std::vector<std::pair<Eigen::Index, Eigen::Index>>&);               \
  template void save_parameters(const BasicParameterSet<T>&, std::ostream&);                                  \
  template void load_parameters(BasicParameterSet<T>&, std::istream&);                                        \
  template void save_parameters(const BasicParameterSet<T>&, const std::filesystem::path&);                   \
  template void load_parameters(BasicParameterSet<T>&, const std::filesystem::path&);
HO2_INSTANTIATE(float)
HO2_INSTANTIATE(double)
#undef HO2_INSTANTIATE

}  // namespace ho2
