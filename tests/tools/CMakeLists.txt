# Tests of tools: asmv_add_test(...) per *_test.cc.
asmv_add_test(planner_commands_test SOURCES planner_commands_test.cc LIBS nlohmann_json::nlohmann_json)
asmv_add_test(robot_commands_test SOURCES robot_commands_test.cc LIBS asmv::robots nlohmann_json::nlohmann_json)
asmv_add_test(trace_commands_test SOURCES trace_commands_test.cc LIBS asmv::sim)
asmv_add_test(scene_commands_test SOURCES scene_commands_test.cc LIBS asmv::sim)
asmv_add_test(shipped_scenes_test SOURCES shipped_scenes_test.cc LIBS asmv::scenegen)
asmv_add_test(plan_command_test SOURCES plan_command_test.cc LIBS nlohmann_json::nlohmann_json)
asmv_add_test(plan_report_test SOURCES plan_report_test.cc LIBS asmv::report)
asmv_add_test(sequence_file_test SOURCES sequence_file_test.cc LIBS asmv::report)
