// libFuzzer target: the batch workflow's cache files, which a cluster's shared file system may
// hand back damaged (a node killed mid-copy, another version's cache). The first byte picks the
// reader: even, a session's keyframes (prepare); odd, a slice of the loops (verify-loops).
#include <string>

#include "graph/scene_graph_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] % 2 == 0)
    (void)umf::graph::decodeKeyframes(bytes, "keyframes.bin");
  else
    (void)umf::graph::decodeLoops(bytes, 64, "loops.bin");
  return 0;
}
