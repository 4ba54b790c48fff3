# Benchmarks: Google Benchmark executables, built but not run by CTest.
find_package(benchmark REQUIRED)

# asmv_add_benchmark(NAME SOURCES ... LIBS ...)
function(asmv_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${ASMV_COMPILE_OPTIONS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${ARG_LIBS})
endfunction()

asmv_add_benchmark(planner_bench SOURCES planner_bench.cc LIBS asmv::planner)
asmv_add_benchmark(parts_bench SOURCES parts_bench.cc LIBS asmv::parts)
asmv_add_benchmark(sweep_bench SOURCES sweep_bench.cc LIBS asmv::sim)
asmv_add_benchmark(robots_bench SOURCES robots_bench.cc LIBS asmv::robots)
target_compile_definitions(robots_bench PRIVATE ASMV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
asmv_add_benchmark(decomposition_bench SOURCES decomposition_bench.cc LIBS asmv::parts)
target_compile_definitions(decomposition_bench PRIVATE ASMV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
