asmv_add_library(planner
  SOURCES
    assembly_tree.cc
    deduction.cc
    first_failure.cc
    part_index.cc
    precedence_file.cc
    precedence_graph.cc
    sequence_count.cc
    subassembly_lattice.cc
  PUBLIC_LIBS asmv::base PkgConfig::GMPXX
)
