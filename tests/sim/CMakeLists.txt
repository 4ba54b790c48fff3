# Tests of sim: asmv_add_test(...) per *_test.cc.
asmv_add_test(collision_world_test SOURCES collision_world_test.cc LIBS asmv::sim)
asmv_add_test(trace_test SOURCES trace_test.cc LIBS asmv::sim)
asmv_add_test(trace_synth_test SOURCES trace_synth_test.cc LIBS asmv::sim)
asmv_add_test(scene_test SOURCES scene_test.cc LIBS asmv::sim)
asmv_add_test(replay_test SOURCES replay_test.cc LIBS asmv::sim)
asmv_add_test(sweep_oracle_test SOURCES sweep_oracle_test.cc sampled_overlap.cc LIBS asmv::sim)
asmv_add_test(paper_tables_test SOURCES paper_tables_test.cc sampled_overlap.cc LIBS asmv::sim asmv::planner)
asmv_add_test(replay_hash_test SOURCES replay_hash_test.cc LIBS asmv::sim)
