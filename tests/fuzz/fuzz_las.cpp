// libFuzzer target: the LAS reader (headers, VLRs, point records of formats 0-10).
#include "export/las.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)umf::exporter::readLas(umf::fuzz::inputFile(data, size, ".las"));
  return 0;
}
