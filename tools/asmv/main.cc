// asmv: the command line. Parses arguments and dispatches to the command families.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "tools/base/error.h"
#include "tools/base/log.h"
#include "tools/asmv/commands.h"

int main(int argc, char** argv) {
  CLI::App app{
      "asmv: physics-backed assembly verifier. From one taught assembly it extracts\n"
      "precedence constraints, generates every feasible sequence and validates them."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "asmv 0.1.0");
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Print progress and debug messages on stderr");
  app.parse_complete_callback([&verbose] {
    asmv::log::SetSink(
        [](asmv::log::Level level, std::string_view message) {
          const char* prefix = level == asmv::log::Level::kWarning ? "asmv: warning: " : "asmv: ";
          std::cerr << prefix << message << '\n';
        },
        verbose ? asmv::log::Level::kDebug : asmv::log::Level::kWarning);
  });

  asmv::cli::AddPlannerCommands(app);
  asmv::cli::AddRobotCommands(app);
  asmv::cli::AddSceneCommands(app);
  asmv::cli::AddTraceCommands(app);
  asmv::cli::AddTeachCommand(app);
  asmv::cli::AddPlanCommand(app);
  asmv::cli::AddValidateCommand(app);
  asmv::cli::AddReplayCommand(app);
  asmv::cli::AddRenderCommand(app);
  asmv::cli::AddRunCommands(app);
  asmv::cli::AddScaleCommands(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 2, whatever CLI11's own code.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const asmv::Error& e) {
    std::cout.flush();
    std::cerr << "asmv: error: " << e.what() << '\n';
    return 1;
  } catch (...) {
    // Anything else is a defect of asmv, not of the input: say so, with what was asked.
    std::cout.flush();
    std::string what = "unknown exception";
    try {
      throw;
    } catch (const std::bad_alloc&) {
      what = "out of memory";
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    std::string command_line = "asmv";
    for (int k = 1; k < argc; ++k) command_line += std::string(" ") + argv[k];
    std::cerr << "asmv: internal error: " << what << " (command line: " << command_line << ")\n";
    return 3;
  }
  return 0;
}
