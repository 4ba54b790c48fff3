# Tests of sim: asmv_add_test(...) per *_test.cc.
