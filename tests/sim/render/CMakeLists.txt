# Tests of sim/render: asmv_add_test(...) per *_test.cc.
asmv_add_test(render_test SOURCES render_test.cc LIBS asmv::render)
asmv_add_test(png_file_test SOURCES png_file_test.cc LIBS asmv::render)
asmv_add_test(scene_snapshot_test SOURCES scene_snapshot_test.cc LIBS asmv::render)
asmv_add_test(filmstrip_test SOURCES filmstrip_test.cc LIBS asmv::render)
