#pragma once
// Writes a file so that readers see the old or the new content, never a part:
// write to "<file>.tmp", flush and fsync, then rename over the file. A failure (a
// full disk, a file-size limit, no permission) is a WriteError naming the file and
// the reason; the temporary file is removed and the file is left as it was.
#include <filesystem>
#include <string_view>

namespace ho2 {

void write_file_atomically(const std::filesystem::path& file, std::string_view content);

}  // namespace ho2
