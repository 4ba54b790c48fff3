asmv_add_library(planner
  SOURCES
    base.cc
    yaml_input.cc
  PUBLIC_LIBS yaml-cpp
)
