asmv_add_library(planner
  SOURCES
    assembly_tree.cc
    base.cc
    deduction.cc
    precedence_file.cc
    precedence_graph.cc
    sequence_count.cc
    subassembly_lattice.cc
    yaml_input.cc
  PUBLIC_LIBS yaml-cpp PkgConfig::GMPXX
)
