#pragma once
// Numbers given on the command line as one comma-separated option value.

#include <Eigen/Core>
#include <string>

namespace asmv::cli {

/// "a,b,c" as numbers (spaces around each allowed; "nan" and "inf" read as such, for the
/// libraries to reject with context). Throws asmv::Error naming `option` for an empty list
/// or an item that is not a number.
Eigen::VectorXd ParseNumberList(const std::string& text, const std::string& option);

}  // namespace asmv::cli
