# The robots module: see robots/README.md.
asmv_add_library(robots
  SOURCES
    robot_model.cc
    kinematics.cc
    ur_wrist.cc
  PUBLIC_LIBS asmv::parts asmv::base Eigen3::Eigen
  PRIVATE_LIBS urdfdom::urdfdom_model
)
