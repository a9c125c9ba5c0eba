// libFuzzer target: ROS bag 2.0 records, chunks (none, bz2, lz4) and NavSatFix messages.
#include "fuzz_input.h"
#include "io/rosbag.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)umf::io::readRosbagRtk(umf::fuzz::inputFile(data, size, ".bag"));
  return 0;
}
