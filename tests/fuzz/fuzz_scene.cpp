// libFuzzer target: see fuzz_entry.h (fuzzScene). Crashes found go to tests/fuzz/crashes/scene/.
#include "fuzz_entry.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  boxcast::fuzz::fuzzScene(data, size);
  return 0;
}
