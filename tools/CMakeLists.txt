add_subdirectory(report)
add_subdirectory(validation_run)
add_subdirectory(run_report)
if(ASMV_WITH_MPI)
  add_subdirectory(mpi_run)
endif()

# The asmv command line. Each command family lives in its own file; main.cc only wires them.
add_executable(asmv
  asmv/main.cc
  asmv/cache_dir.cc
  asmv/planner_commands.cc
  asmv/robot_commands.cc
  asmv/scene_commands.cc
  asmv/trace_commands.cc
  asmv/plan_command.cc
  asmv/validate_command.cc
  asmv/scale_commands.cc
  asmv/replay_command.cc
  asmv/render_command.cc
  asmv/run_command.cc
  asmv/number_list.cc
  asmv/teach_command.cc
)
target_compile_definitions(asmv PRIVATE
  ASMV_SHIPPED_ROBOT="${PROJECT_SOURCE_DIR}/robots/ur5e/ur5e_gripper.urdf")
target_compile_options(asmv PRIVATE ${ASMV_COMPILE_OPTIONS})
target_link_libraries(asmv PRIVATE
  asmv::run_report asmv::validation_run asmv::report asmv::render asmv::sim asmv::robots asmv::parts asmv::planner asmv::base
  CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(asmv PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(ASMV_WITH_MPI)
  target_link_libraries(asmv PRIVATE asmv::mpi_run)
  target_compile_definitions(asmv PRIVATE ASMV_WITH_MPI=1)
endif()

# scenegen: regenerates the shipped scenes' meshes and files (scenes/die-set, scenes/pendulum,
# scenes/bridge).
asmv_add_library(scenegen
  SOURCES scenegen/shipped_scenes.cc scenegen/bridge_scene.cc scenegen/design_internal.cc
  PUBLIC_LIBS asmv::parts PRIVATE_LIBS asmv::sim)
add_executable(scenegen scenegen/main.cc)
target_compile_options(scenegen PRIVATE ${ASMV_COMPILE_OPTIONS})
target_link_libraries(scenegen PRIVATE asmv::scenegen CLI11::CLI11)
set_target_properties(scenegen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

