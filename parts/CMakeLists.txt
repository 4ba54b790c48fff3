# The parts module: see parts/README.md. Targets are added with asmv_add_library().
asmv_add_library(parts
  SOURCES
    convex_decomposition.cc
    convex_hull.cc
    decomposition_cache.cc
    mass_properties.cc
    mate_inference.cc
    mesh.cc
    mesh_check.cc
    mesh_clip.cc
    mesh_import.cc
    mesh_repair.cc
    repair_mesh.cc
    round_features.cc
    polygon_triangulation.cc
    shapes.cc
    surface_distance.cc
  PUBLIC_LIBS asmv::base Eigen3::Eigen
  PRIVATE_LIBS assimp::assimp
)
