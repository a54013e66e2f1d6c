// libFuzzer target: see FuzzEntries.h and docs/fuzzing.md.
#include "FuzzEntries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    seisview::fuzz::transferPresetEntry(data,
                                        size);  // the errors it caught by design: not findings
    return 0;
}
