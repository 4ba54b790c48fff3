# The project-wide basics every module uses: see tools/base/README.md.
asmv_add_library(base
  SOURCES
    atomic_file.cc
    error.cc
    file_read.cc
    log.cc
    number_format.cc
    utf8.cc
    workers.cc
    yaml_input.cc
  PUBLIC_LIBS yaml-cpp
)
