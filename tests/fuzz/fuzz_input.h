#pragma once
// The readers take paths, as the application gives them: each fuzz input is written to one
// temporary file per process, then read back by the reader under test.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace umf::fuzz {

inline std::string inputFile(const uint8_t* data, size_t size, const char* extension) {
  static const std::string path = [extension] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir ? dir : "/tmp") + "/umf-fuzz-" + std::to_string(::getpid()) + extension;
  }();
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) std::abort();
  if (size) std::fwrite(data, 1, size, file);
  std::fclose(file);
  return path;
}

}  // namespace umf::fuzz
