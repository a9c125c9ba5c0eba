// libFuzzer target: NMEA 0183 (GGA, GST, ZDA, RMC).
#include "fuzz_input.h"
#include "io/rtk.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)umf::io::readNmea(umf::fuzz::inputFile(data, size, ".nmea"));
  return 0;
}
