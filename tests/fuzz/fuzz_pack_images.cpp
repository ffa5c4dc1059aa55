// libFuzzer target: see fuzz_entry.h (fuzzPackImages). Crashes found go to tests/fuzz/crashes/pack_images/.
#include "fuzz_entry.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  boxcast::fuzz::fuzzPackImages(data, size);
  return 0;
}
