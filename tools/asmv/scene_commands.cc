#include "tools/asmv/commands.h"

namespace asmv::cli {

void AddSceneCommands(CLI::App& /*app*/) {}

}  // namespace asmv::cli
