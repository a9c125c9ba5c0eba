// libFuzzer target: project files (JSON: sessions, decisions, parameters, caches).
#include "fuzz_input.h"
#include "project/project.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)umf::project::loadProject(umf::fuzz::inputFile(data, size, ".json"));
  return 0;
}
