#include "tools/asmv/commands.h"

namespace asmv::cli {

void AddRobotCommands(CLI::App& /*app*/) {}

}  // namespace asmv::cli
