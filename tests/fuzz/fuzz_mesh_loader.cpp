// libFuzzer target: see fuzz_entry.h (fuzzMeshLoader). Crashes found go to tests/fuzz/crashes/mesh_loader/.
#include "fuzz_entry.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  boxcast::fuzz::fuzzMeshLoader(data, size);
  return 0;
}
