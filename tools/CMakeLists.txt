# The asmv command line. Each command family lives in its own file; main.cc only wires them.
add_executable(asmv
  asmv/main.cc
  asmv/output.cc
  asmv/planner_commands.cc
  asmv/planner_report.cc
  asmv/robot_commands.cc
  asmv/scene_commands.cc
  asmv/trace_commands.cc
  asmv/plan_command.cc
)
target_compile_options(asmv PRIVATE ${ASMV_COMPILE_OPTIONS})
target_link_libraries(asmv PRIVATE asmv::planner CLI11::CLI11 nlohmann_json::nlohmann_json)
foreach(module parts robots sim)
  if(TARGET asmv_${module})
    target_link_libraries(asmv PRIVATE asmv::${module})
  endif()
endforeach()
set_target_properties(asmv PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
