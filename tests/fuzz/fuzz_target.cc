// A libFuzzer target (built with ASMV_FUZZ=ON): ASMV_FUZZ_TARGET names the entry point of
// tests/fuzz/fuzz_entries.h it drives. asmv::Error is a normal answer to bad input.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "tests/fuzz/fuzz_entries.h"
#include "tools/base/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const asmv::fuzz::FuzzEntry* entry = asmv::fuzz::FindFuzzEntry(ASMV_FUZZ_TARGET);
  if (entry == nullptr) std::abort();
  try {
    entry->run(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const asmv::Error&) {
  }
  return 0;
}
