# The robots module: see robots/README.md.
set(asmv_robots_public_libs asmv::planner Eigen3::Eigen)
# Mesh collision geometry is loaded through the parts importer once it is part of the build.
set(asmv_robots_have_mesh_import OFF)
if(EXISTS ${PROJECT_SOURCE_DIR}/parts/mesh_import.h AND TARGET asmv_parts)
  set(asmv_robots_have_mesh_import ON)
  list(APPEND asmv_robots_public_libs asmv::parts)
endif()

asmv_add_library(robots
  SOURCES
    robot_model.cc
    kinematics.cc
    ur_wrist.cc
  PUBLIC_LIBS ${asmv_robots_public_libs}
  PRIVATE_LIBS urdfdom::urdfdom_model
)
if(asmv_robots_have_mesh_import)
  target_compile_definitions(asmv_robots PRIVATE ASMV_ROBOTS_HAVE_MESH_IMPORT=1)
endif()
