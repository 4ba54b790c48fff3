#include "tools/asmv/commands.h"

namespace asmv::cli {

void AddPlanCommand(CLI::App& /*app*/) {}

}  // namespace asmv::cli
