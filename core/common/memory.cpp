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

}  // namespace umf
