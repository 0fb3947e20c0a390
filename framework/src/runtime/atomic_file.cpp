#include "ho2/runtime/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "ho2/errors.hpp"

namespace ho2 {
namespace {

// The temporary file is removed and `file` is left as it was: a failed write (a full
// disk, a file-size limit) never costs the previous version.
[[noreturn]] void fail(const std::filesystem::path& file, const std::filesystem::path& tmp, const std::string& why) {
  ::unlink(tmp.c_str());
  throw WriteError("cannot write " + file.string() + ": " + why + "; " + file.filename().string() +
                   " is left as it was");
}

std::string written(std::size_t done, std::size_t size) {
  return " (after " + std::to_string(done) + " of " + std::to_string(size) + " bytes)";
}

}  // namespace

void write_file_atomically(const std::filesystem::path& file, std::string_view content) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) fail(file, tmp, std::string("cannot create ") + tmp.filename().string() + ": " + std::strerror(errno));
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      const int error = errno;
      if (error == EINTR) continue;
      const std::string why = std::strerror(error) + written(content.size() - left, content.size());
      ::close(fd);
      fail(file, tmp, why);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  // The data must be on disk before the rename makes it the file.
  if (::fsync(fd) != 0) {
    const std::string why = std::string("flushing failed: ") + std::strerror(errno);
    ::close(fd);
    fail(file, tmp, why);
  }
  if (::close(fd) != 0) fail(file, tmp, std::string("closing failed: ") + std::strerror(errno));
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) fail(file, tmp, "renaming " + tmp.filename().string() + " failed: " + ec.message());
}

}  // namespace ho2
