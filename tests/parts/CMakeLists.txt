# Tests of parts: asmv_add_test(...) per *_test.cc.
