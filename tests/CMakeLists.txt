find_package(GTest REQUIRED)
include(GoogleTest)

add_library(asmv_test_support STATIC test_support.cc)
target_include_directories(asmv_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asmv_test_support PUBLIC GTest::gtest GTest::gmock)
target_compile_definitions(asmv_test_support PRIVATE
  ASMV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ASMV_BINARY="$<TARGET_FILE:asmv>")

# asmv_add_test(NAME SOURCES ... LIBS ...): one test executable, each case a CTest test.
# asmv_add_test(NAME SOURCES ... [LIBS ...] [FILTER gtest-filter]): one CTest entry per
# test; FILTER (a --gtest_filter expression) registers only the tests it selects, so that a
# test with other needs can be registered again on its own with its own properties.
function(asmv_add_test name)
  cmake_parse_arguments(ARG "" "FILTER" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${ASMV_COMPILE_OPTIONS})
  target_link_libraries(${name} PRIVATE asmv_test_support GTest::gtest_main ${ARG_LIBS})
  if(ARG_FILTER)
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                         TEST_FILTER "${ARG_FILTER}")
  else()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
  endif()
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
