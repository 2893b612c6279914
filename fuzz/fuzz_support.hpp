#pragma once
// Helpers shared by the file-parser harnesses: parsers that take a path get the input
// through a per-process temporary file.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace dofbox::fuzzing {

inline std::filesystem::path write_temp_file(const std::uint8_t* data, std::size_t size,
                                             const char* suffix) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("dofbox-fuzz-" + std::to_string(::getpid()) + suffix);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace dofbox::fuzzing
