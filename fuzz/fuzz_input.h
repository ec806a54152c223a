// What every fuzz target shares: the readers take paths, so each input is written to a file
// in a directory of its own, then read. InputError is the readers' clean refusal of bad
// input; any other exception escapes to libFuzzer, which reports it as a crash.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "drogue/util/error.h"

namespace drogue {

// Writes the input to DIR/name, DIR a directory of this process under the temporary
// directory (relative paths in the input, e.g. a scenario's calibration, resolve there).
inline std::string WriteFuzzInput(const std::uint8_t* data, std::size_t size,
                                  const std::string& name) {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                    ("drogue-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), size);
  return path;
}

// Runs `read`, ignoring InputError.
template <typename Read>
void IgnoringInputError(Read read) {
  try {
    read();
  } catch (const InputError&) {
  }
}

}  // namespace drogue
