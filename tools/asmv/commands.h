#pragma once
// The command families of the asmv command line. Each Add* function registers its
// subcommands on `app`; their callbacks throw asmv::Error on bad input, which main() turns
// into a message and exit status 1.

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

namespace asmv::cli {

/// Option checks for numbers that must be >= 0 (NonNegative) or > 0 (Positive), with plain
/// messages ("--limit: must be 0 or more, got -1"); CLI11's own quote a range up to the
/// largest double.
inline CLI::Validator NumberAtLeast(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(value)) return "expected a number, got '" + text + "'";
        if (allow_zero ? value >= 0 : value > 0) return "";
        return std::string(allow_zero ? "must be 0 or more" : "must be more than 0") + ", got " + text;
      },
      allow_zero ? "NUMBER >= 0" : "NUMBER > 0");
}
inline CLI::Validator NonNegative() { return NumberAtLeast(true); }
inline CLI::Validator Positive() { return NumberAtLeast(false); }

void AddPlannerCommands(CLI::App& app);  // sequences, matrix       (planner_commands.cc)
void AddRobotCommands(CLI::App& app);    // robot info|fk|ik        (robot_commands.cc)
void AddSceneCommands(CLI::App& app);    // scene init|check        (scene_commands.cc)
void AddTraceCommands(CLI::App& app);    // trace synth             (trace_commands.cc)
void AddPlanCommand(CLI::App& app);      // plan                    (plan_command.cc)
void AddValidateCommand(CLI::App& app);  // validate                (validate_command.cc)
void AddReplayCommand(CLI::App& app);    // replay                  (replay_command.cc)
void AddRenderCommand(CLI::App& app);    // render                  (render_command.cc)
void AddRunCommands(CLI::App& app);      // run, report             (run_command.cc)
void AddScaleCommands(CLI::App& app);   // merge, batch            (scale_commands.cc)
void AddTeachCommand(CLI::App& app);     // teach auto              (teach_command.cc)

}  // namespace asmv::cli
