# The renderer: see sim/render/README.md. OSMesa is seen by sim/render/osmesa/ only.
asmv_add_library(render
  SOURCES
    osmesa/osmesa_rasterizer.cc
    filmstrip.cc
    png_file.cc
    render.cc
    scene_snapshot.cc
  PUBLIC_LIBS asmv::sim asmv::robots asmv::parts asmv::base Eigen3::Eigen
  PRIVATE_LIBS PNG::PNG ${CMAKE_DL_LIBS}
)
# libOSMesa is opened when the first renderer is made (osmesa/osmesa_rasterizer.cc), not
# linked: only its headers are used here.
target_include_directories(asmv_render PRIVATE ${OSMESA_INCLUDE_DIRS})
