#include "tools/asmv/commands.h"

namespace asmv::cli {

void AddTraceCommands(CLI::App& /*app*/) {}

}  // namespace asmv::cli
