# The sim module: see sim/README.md. Bullet is seen by sim/bullet/ only.
asmv_add_library(sim
  SOURCES
    bullet/collision_world.cc
    replay.cc
    scene.cc
    scene_writer.cc
    sweep_oracle.cc
    trace.cc
    trace_synth.cc
  PUBLIC_LIBS asmv::robots asmv::parts asmv::planner asmv::base Eigen3::Eigen
  PRIVATE_LIBS PkgConfig::BULLET
)
