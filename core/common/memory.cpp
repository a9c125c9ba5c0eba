#include "common/memory.h"

#include <malloc.h>

#include <fstream>
#include <string>

namespace umf {

namespace {

// A "Name:   123 kB" line of /proc/self/status in MB.
double statusFieldMb(const std::string& field) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind(field, 0) == 0) return std::stod(line.substr(field.size())) / 1024.0;
  return 0.0;
}

}  // namespace

double peakRssMb() {
  return statusFieldMb("VmHWM:");
}

double currentRssMb() {
  return statusFieldMb("VmRSS:");
}

void releaseFreeMemory() {
  malloc_trim(0);
}

void keepFreedMemoryForReuse() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest; fixed, no longer adjusted
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
#endif
}

}  // namespace umf
