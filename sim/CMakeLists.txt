# The sim module: see sim/README.md. Bullet is seen by sim/bullet/ only.
asmv_add_library(sim
  SOURCES
    bullet/collision_world.cc
    replay.cc
    scene.cc
    sweep_oracle.cc
    trace.cc
    trace_synth.cc
  PUBLIC_LIBS asmv::parts asmv::planner Eigen3::Eigen
  PRIVATE_LIBS PkgConfig::BULLET
)
# Scenes validate their robot (URDF, TCP link) through robots when it is part of the build.
if(TARGET asmv_robots)
  target_link_libraries(asmv_sim PUBLIC asmv::robots)
  target_compile_definitions(asmv_sim PRIVATE ASMV_SIM_HAVE_ROBOTS=1)
endif()
