#pragma once
// Numbers as text, the same way everywhere: in files asmv writes, in reports and messages.

#include <string>

namespace asmv {

/// The shortest text that reads back as the same double (std::to_chars): for values that
/// files and JSON must round-trip.
std::string Shortest(double value);

/// `value` with exactly `decimals` digits after the point ("%.*f"): for tables and messages.
std::string Fixed(double value, int decimals);

/// `value` to `decimals` digits after the point without trailing zeros, and "0" for -0:
/// for hand-readable files (scenes, keyframes), where 12.5 reads better than 12.500000.
std::string Trimmed(double value, int decimals);

/// `value` to `digits` significant digits ("%.*g"): for sizes and quantities in messages.
std::string Significant(double value, int digits);

}  // namespace asmv
