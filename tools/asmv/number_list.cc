#include "tools/asmv/number_list.h"

#include <cstdlib>
#include <sstream>
#include <vector>

#include "tools/base/error.h"

namespace asmv::cli {

Eigen::VectorXd ParseNumberList(const std::string& text, const std::string& option) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    const size_t first = item.find_first_not_of(' ');
    const size_t last = item.find_last_not_of(' ');
    const std::string trimmed =
        first == std::string::npos ? "" : item.substr(first, last - first + 1);
    char* end = nullptr;
    const double value = std::strtod(trimmed.c_str(), &end);
    if (trimmed.empty() || *end != '\0') {
      throw Error(option + ": '" + trimmed + "' is not a number (expected comma-separated values)");
    }
    values.push_back(value);
  }
  if (values.empty()) throw Error(option + ": expected comma-separated values");
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

}  // namespace asmv::cli
