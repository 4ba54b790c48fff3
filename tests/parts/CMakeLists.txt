# Tests of parts: asmv_add_test(...) per *_test.cc.
asmv_add_test(parts_test
  SOURCES
    frames_test.cc
    mass_properties_test.cc
    mesh_check_test.cc
    mesh_import_conformance_test.cc
    mesh_import_test.cc
    mesh_repair_test.cc
    repair_mesh_test.cc
    mesh_test.cc
    shapes_test.cc
  LIBS asmv::parts nlohmann_json::nlohmann_json
)

asmv_add_test(convex_decomposition_test
  SOURCES
    convex_decomposition_test.cc
    convex_hull_test.cc
    mesh_clip_test.cc
    polygon_triangulation_test.cc
  LIBS asmv::parts
)

asmv_add_test(mate_inference_test SOURCES mate_inference_test.cc LIBS asmv::parts)
asmv_add_test(surface_distance_test SOURCES surface_distance_test.cc LIBS asmv::parts)
asmv_add_test(round_features_test SOURCES round_features_test.cc LIBS asmv::parts)
