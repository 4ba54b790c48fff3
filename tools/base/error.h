#pragma once
// The project's one exception type for bad input, and the always-on invariant check.

#include <stdexcept>
#include <string>

namespace asmv {

/// Thrown for bad input: a file, an element in it, or an argument. The message names the
/// file and the line or element, and says what was expected. Expected outcomes (a blocked
/// path, an unreachable pose) are results, never this exception.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace asmv

/// Always-on invariant check: aborts with file:line and the failed condition. For internal
/// logic errors only, never for bad input.
#define ASMV_CHECK(condition)                                                        \
  do {                                                                               \
    if (!(condition)) ::asmv::internal::CheckFailed(__FILE__, __LINE__, #condition); \
  } while (false)

namespace asmv::internal {
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition);
}  // namespace asmv::internal
