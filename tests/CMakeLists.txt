find_package(GTest REQUIRED)
include(GoogleTest)

add_library(asmv_test_support STATIC test_support.cc)
target_include_directories(asmv_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asmv_test_support PUBLIC GTest::gtest GTest::gmock)
target_compile_definitions(asmv_test_support PRIVATE
  ASMV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ASMV_BINARY="$<TARGET_FILE:asmv>")

# asmv_add_test(NAME SOURCES ... LIBS ...): one test executable, each case a CTest test.
function(asmv_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${ASMV_COMPILE_OPTIONS})
  target_link_libraries(${name} PRIVATE asmv_test_support GTest::gtest_main ${ARG_LIBS})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(planner)
add_subdirectory(parts)
add_subdirectory(robots)
add_subdirectory(sim)
add_subdirectory(tools)
add_subdirectory(fuzz)

if(ASMV_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
