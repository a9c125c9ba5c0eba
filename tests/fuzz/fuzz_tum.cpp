// libFuzzer target: TUM trajectories (poses.txt).
#include "fuzz_input.h"
#include "io/tum.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)umf::io::readTum(umf::fuzz::inputFile(data, size, ".txt"));
  return 0;
}
