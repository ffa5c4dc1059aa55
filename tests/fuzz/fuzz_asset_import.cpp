// libFuzzer target: see fuzz_entry.h (fuzzAssetImport). Crashes found go to tests/fuzz/crashes/asset_import/.
#include "fuzz_entry.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  boxcast::fuzz::fuzzAssetImport(data, size);
  return 0;
}
