// libFuzzer target: see fuzz_entry.h (fuzzPackManifest). Crashes found go to tests/fuzz/crashes/pack_manifest/.
#include "fuzz_entry.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  boxcast::fuzz::fuzzPackManifest(data, size);
  return 0;
}
