# Tests of tools: asmv_add_test(...) per *_test.cc.
