#pragma once
// The parsers of asmv as fuzzing entry points: each takes arbitrary bytes, hands them to the
// project's own reading function (through a file where the reader takes a path) and returns
// normally or throws asmv::Error. Anything else (another exception, a crash, a sanitizer
// report, a hang) is a defect. Used by the libFuzzer targets (ASMV_FUZZ, tools/fuzz.sh) and
// by the regression test that replays tests/data/fuzz/<target>/ in the normal build.

#include <string>
#include <string_view>
#include <vector>

namespace asmv::fuzz {

/// One fuzzing target: its name (the folder of its regression inputs) and its entry point.
struct FuzzEntry {
  const char* name;
  /// Parses `bytes`; throws asmv::Error for input the parser refuses.
  void (*run)(std::string_view bytes);
};

/// Every target: scene, keyframes, trace_yaml, trace_csv, precedence, urdf, stl_binary,
/// stl_ascii, obj, candidates.
const std::vector<FuzzEntry>& FuzzEntries();

/// The target called `name`, or nullptr.
const FuzzEntry* FindFuzzEntry(std::string_view name);

}  // namespace asmv::fuzz
