#pragma once
// The command families of the asmv command line. Each Add* function registers its
// subcommands on `app`; their callbacks throw asmv::Error on bad input, which main() turns
// into a message and exit status 1.

#include <CLI/CLI.hpp>

namespace asmv::cli {

void AddPlannerCommands(CLI::App& app);  // sequences, matrix       (planner_commands.cc)
void AddRobotCommands(CLI::App& app);    // robot info|fk|ik        (robot_commands.cc)
void AddSceneCommands(CLI::App& app);    // scene init|check        (scene_commands.cc)
void AddTraceCommands(CLI::App& app);    // trace synth             (trace_commands.cc)
void AddPlanCommand(CLI::App& app);      // plan                    (plan_command.cc)
void AddValidateCommand(CLI::App& app);  // validate                (validate_command.cc)
void AddRenderCommand(CLI::App& app);    // render                  (render_command.cc)

}  // namespace asmv::cli
