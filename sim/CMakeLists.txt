# The sim module: see sim/README.md. Bullet is seen by sim/bullet/ only.
asmv_add_library(sim
  SOURCES
    alignment.cc
    assembly_mates.cc
    pair_sweeps.cc
    bullet/collision_world.cc
    bullet/dynamics_world.cc
    dynamic_replay.cc
    plan_pipeline.cc
    replay.cc
    scene.cc
    scene_writer.cc
    stability.cc
    teach_auto.cc
    sweep_oracle.cc
    trace.cc
    trace_synth.cc
    validation.cc
  PUBLIC_LIBS asmv::robots asmv::parts asmv::planner asmv::base Eigen3::Eigen
  PRIVATE_LIBS PkgConfig::BULLET
)
add_subdirectory(render)
