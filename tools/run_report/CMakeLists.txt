# The report of a run folder: pictures, the precedence graph (Graphviz) and index.html. See
# tools/run_report/README.md.
asmv_add_library(run_report
  SOURCES
    run_report.cc
  PUBLIC_LIBS asmv::validation_run asmv::report asmv::render asmv::sim asmv::base nlohmann_json::nlohmann_json
)
