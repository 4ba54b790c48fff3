# Tests of robots: asmv_add_test(...) per *_test.cc.
asmv_add_test(robots_robot_model_test SOURCES robot_model_test.cc LIBS asmv::robots)
asmv_add_test(robots_kinematics_test
  SOURCES kinematics_test.cc
  LIBS asmv::robots nlohmann_json::nlohmann_json)
asmv_add_test(robots_ur_wrist_test SOURCES ur_wrist_test.cc LIBS asmv::robots)
