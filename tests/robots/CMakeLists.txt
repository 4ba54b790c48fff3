# Tests of robots: asmv_add_test(...) per *_test.cc.
