# A validation run as a library: selection, settles with their journal, judging and the
# result files. The command line, batch runs and distributed drivers share it. See
# tools/validation_run/README.md.
asmv_add_library(validation_run
  SOURCES
    settle_journal.cc
    shards.cc
    validation_run.cc
  PUBLIC_LIBS asmv::report asmv::sim asmv::planner asmv::base nlohmann_json::nlohmann_json
)
