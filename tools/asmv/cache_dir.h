#pragma once
// Where the command line caches convex decompositions (docs/formats.md, "Convex
// decomposition cache"). The libraries cache only in a directory their caller names; this
// is the one place that picks it from the environment.

#include <string>

namespace asmv::cli {

/// The cache directory of the command line: $ASMV_CACHE_DIR, else $XDG_CACHE_HOME/asmv,
/// else $HOME/.cache/asmv, else "" (no cache). A variable set to the empty string counts as
/// unset. The directory is not created here (the cache creates it when it first writes).
std::string CacheDirectory();

}  // namespace asmv::cli
