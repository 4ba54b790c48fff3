asmv_add_test(planner_test
  SOURCES
    assembly_tree_test.cc
    deduction_test.cc
    first_failure_test.cc
    part_index_test.cc
    precedence_file_test.cc
    precedence_graph_test.cc
    sequence_count_test.cc
    subassembly_lattice_test.cc
  LIBS asmv::planner
)
