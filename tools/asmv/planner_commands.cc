#include "tools/asmv/commands.h"

namespace asmv::cli {

void AddPlannerCommands(CLI::App& /*app*/) {}

}  // namespace asmv::cli
