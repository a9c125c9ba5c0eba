// libFuzzer target: the RTK CSV, with geodetic and (given an origin) local columns.
#include "fuzz_input.h"
#include "io/rtk.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = umf::fuzz::inputFile(data, size, ".csv");
  (void)umf::io::readRtkCsv(path);
  (void)umf::io::readRtkCsv(path, umf::io::Geodetic{22.3, 114.2, 50.0});
  return 0;
}
