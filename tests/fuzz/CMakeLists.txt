# Fuzzing the parsers (docs/testing.md, "Fuzzing"). The entry points are built in every
# configuration: the normal test build replays the regression inputs of tests/data/fuzz
# through them; ASMV_FUZZ=ON (clang) adds one libFuzzer executable per target.
if(ASMV_FUZZ OR ASMV_SANITIZE)
  # Of sim and report only their readers: the rest (Bullet, rendering, reports) is not
  # fuzzed, and compiling it with the sanitizers takes long.
  add_library(asmv_fuzz_entries STATIC fuzz_entries.cc
    ${PROJECT_SOURCE_DIR}/sim/scene.cc ${PROJECT_SOURCE_DIR}/sim/trace.cc
    ${PROJECT_SOURCE_DIR}/sim/trace_synth.cc ${PROJECT_SOURCE_DIR}/tools/report/sequence_file.cc)
  target_link_libraries(asmv_fuzz_entries PUBLIC asmv::robots asmv::parts asmv::planner
                                                 asmv::base nlohmann_json::nlohmann_json)
else()
  add_library(asmv_fuzz_entries STATIC fuzz_entries.cc)
  target_link_libraries(asmv_fuzz_entries PUBLIC asmv::sim asmv::report asmv::robots
                                                 asmv::parts asmv::planner asmv::base)
endif()
target_include_directories(asmv_fuzz_entries PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(asmv_fuzz_entries PRIVATE ${ASMV_COMPILE_OPTIONS})
target_compile_definitions(asmv_fuzz_entries PRIVATE ASMV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

set(ASMV_FUZZ_TARGETS scene keyframes trace_yaml trace_csv precedence urdf stl_binary stl_ascii
                      obj candidates)
if(ASMV_FUZZ)
  add_custom_target(fuzz_targets)
  foreach(target IN LISTS ASMV_FUZZ_TARGETS)
    add_executable(fuzz_${target} fuzz_target.cc)
    target_compile_options(fuzz_${target} PRIVATE ${ASMV_COMPILE_OPTIONS})
    target_compile_definitions(fuzz_${target} PRIVATE ASMV_FUZZ_TARGET="${target}")
    target_link_libraries(fuzz_${target} PRIVATE asmv_fuzz_entries)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets fuzz_${target})
  endforeach()
elseif(COMMAND asmv_add_test)
  asmv_add_test(fuzz_regression_test SOURCES fuzz_regression_test.cc LIBS asmv_fuzz_entries)
endif()
