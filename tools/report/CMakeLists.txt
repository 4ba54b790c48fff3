# Reports of planner, plan, validation and dynamic replay results (text, JSON, CSV),
# candidate sequence files, shared by the command line and later stages (validation, batch
# runs). See tools/report/README.md.
asmv_add_library(report
  SOURCES
    plan_report.cc
    dynamic_replay_report.cc
    html_report.cc
    planner_report.cc
    sequence_file.cc
    validation_json.cc
  PUBLIC_LIBS asmv::sim asmv::planner asmv::base nlohmann_json::nlohmann_json
)
