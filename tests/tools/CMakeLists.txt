# Tests of tools: asmv_add_test(...) per *_test.cc.
asmv_add_test(planner_commands_test SOURCES planner_commands_test.cc LIBS nlohmann_json::nlohmann_json)
asmv_add_test(robot_commands_test SOURCES robot_commands_test.cc LIBS asmv::robots nlohmann_json::nlohmann_json)
asmv_add_test(trace_commands_test SOURCES trace_commands_test.cc LIBS asmv::sim)
asmv_add_test(scene_commands_test SOURCES scene_commands_test.cc LIBS asmv::sim)
asmv_add_test(shipped_scenes_test SOURCES shipped_scenes_test.cc LIBS asmv::scenegen)
asmv_add_test(plan_command_test SOURCES plan_command_test.cc LIBS nlohmann_json::nlohmann_json)
asmv_add_test(plan_report_test SOURCES plan_report_test.cc LIBS asmv::report)
asmv_add_test(sequence_file_test SOURCES sequence_file_test.cc LIBS asmv::report)
asmv_add_test(validate_command_test SOURCES validate_command_test.cc LIBS nlohmann_json::nlohmann_json)
asmv_add_test(settle_journal_test SOURCES settle_journal_test.cc LIBS asmv::validation_run)
asmv_add_test(utf8_test SOURCES utf8_test.cc LIBS asmv::base)
asmv_add_test(fnv1a_test SOURCES fnv1a_test.cc LIBS asmv::base)
asmv_add_test(file_read_test SOURCES file_read_test.cc LIBS asmv::base)
asmv_add_test(atomic_file_test SOURCES atomic_file_test.cc LIBS asmv::base)
asmv_add_test(replay_command_test SOURCES replay_command_test.cc LIBS asmv::sim nlohmann_json::nlohmann_json)
asmv_add_test(render_command_test SOURCES render_command_test.cc LIBS asmv::render nlohmann_json::nlohmann_json)
asmv_add_test(html_report_test SOURCES html_report_test.cc LIBS asmv::report)
asmv_add_test(run_command_test SOURCES run_command_test.cc)
asmv_add_test(report_browser_test SOURCES report_browser_test.cc LIBS asmv::planner)
asmv_add_test(validation_run_test SOURCES validation_run_test.cc LIBS asmv::validation_run)
asmv_add_test(kill_writers_test SOURCES kill_writers_test.cc LIBS asmv::sim)
asmv_add_test(shards_test SOURCES shards_test.cc LIBS asmv::validation_run)
asmv_add_test(scale_commands_test SOURCES scale_commands_test.cc LIBS nlohmann_json::nlohmann_json)
# mpirun -n N asmv validate; skips (or fails, in CI) when asmv is built without MPI.
asmv_add_test(mpi_validate_test SOURCES mpi_validate_test.cc LIBS nlohmann_json::nlohmann_json)
if(ASMV_WITH_MPI)
  target_compile_definitions(mpi_validate_test PRIVATE ASMV_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
# The IndustReal gears test runs scene check --jobs 2 (decomposing the gears into a fresh
# cache), then teach, plan and validate: about 230 s alone with a fresh cache, longer on
# loaded cores. Registered on its own, with 2 processors and a timeout of 30 minutes.
asmv_add_test(teach_command_test SOURCES teach_command_test.cc LIBS asmv::sim
              FILTER "-TeachAutoTest.IndustRealGearsAreTaughtBaseFirst")
gtest_discover_tests(teach_command_test DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     TEST_FILTER "TeachAutoTest.IndustRealGearsAreTaughtBaseFirst"
                     PROPERTIES PROCESSORS 2 TIMEOUT 1800)
