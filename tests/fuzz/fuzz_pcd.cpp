// libFuzzer target: the PCD header and data of every encoding.
#include "fuzz_input.h"
#include "io/pcd.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)umf::io::readPcd(umf::fuzz::inputFile(data, size, ".pcd"), true);
  return 0;
}
