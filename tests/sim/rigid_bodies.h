#pragma once
// Bodies for the dynamics tests and benchmarks: boxes with exact mass properties from
// their meshes, a table, the Factory 8 mm round peg in its hole.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "parts/convex_decomposition.h"
#include "parts/mass_properties.h"
#include "parts/mesh_import.h"
#include "parts/mesh_repair.h"
#include "parts/shapes.h"
#include "sim/bullet/dynamics_world.h"

namespace asmv::sim::testing {

/// Steel, kg/m^3.
inline constexpr double kSteelDensity = 7850.0;
/// Standard gravity, m/s^2 (the worlds' default).
inline constexpr double kG = 9.81;

inline Eigen::Isometry3d Translation(double x, double y, double z) {
  return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
}

/// A steel box of edge lengths `size_m` centred on its frame P, at `X_WP`, as one convex
/// piece (its 8 corners), with the mass properties of its mesh.
inline DynamicBodySpec BoxBody(const std::string& name, const Eigen::Vector3d& size_m,
                               const Eigen::Isometry3d& X_WP, double friction = 0.5) {
  const parts::TriangleMesh mesh = parts::MakeBox(size_m);
  DynamicBodySpec body;
  body.name = name;
  body.shapes_P = {parts::ConvexPiece{mesh.vertices}};
  body.mass = parts::ComputeMassProperties(mesh, kSteelDensity);
  body.friction = friction;
  body.X_WP = X_WP;
  return body;
}

/// A steel plate of edge lengths `size_m` centred on its frame P, at `X_WP`, made of
/// `slabs` convex pieces: equal slabs side by side along x (a body of many pieces), with the
/// mass properties of the whole plate.
inline DynamicBodySpec SlabPlate(const std::string& name, const Eigen::Vector3d& size_m, int slabs,
                                 const Eigen::Isometry3d& X_WP) {
  DynamicBodySpec plate = BoxBody(name, size_m, X_WP);
  plate.shapes_P.clear();
  for (int i = 0; i < slabs; ++i) {
    std::vector<Eigen::Vector3d> corners;
    for (const double x : {i * size_m.x() / slabs, (i + 1) * size_m.x() / slabs}) {
      for (const double y : {-size_m.y() / 2, size_m.y() / 2}) {
        for (const double z : {-size_m.z() / 2, size_m.z() / 2}) {
          corners.emplace_back(x - size_m.x() / 2, y, z);
        }
      }
    }
    plate.shapes_P.push_back(parts::ConvexPiece{corners});
  }
  return plate;
}

/// A 1 x 1 x 0.1 m table box whose top face is the plane z = 0 of W.
inline StaticBodySpec Table(double friction = 0.5) {
  StaticBodySpec table;
  table.name = "table";
  table.box_size_m = {1.0, 1.0, 0.1};
  table.X_WT = Translation(0, 0, -0.05);
  table.friction = friction;
  return table;
}

/// Three `edge_m` cubes stacked on the table (z = 0 top face), centred on the z axis.
inline std::vector<DynamicBodySpec> StackOfThree(double edge_m = 0.04) {
  std::vector<DynamicBodySpec> boxes;
  for (int k = 0; k < 3; ++k) {
    boxes.push_back(BoxBody("box" + std::to_string(k), Eigen::Vector3d::Constant(edge_m),
                            Translation(0, 0, (k + 0.5) * edge_m)));
  }
  return boxes;
}

/// The Factory 8 mm round peg (loose) and its hole block, both at their assembled pose
/// (the identity: the peg stands on the table through the block's through hole), read
/// from `shared_data` (testing::SharedDataDir()) and decomposed with the project's convex
/// decomposition, caching in `cache_dir`. factory_asset_info_insertion.yaml: hole 8.1 mm,
/// peg 7.986 mm (0.057 mm radial clearance), density 8000 kg/m^3, friction 0.5; the
/// concavity threshold is half the clearance so the hole stays open.
inline std::vector<DynamicBodySpec> FactoryRoundPegInHole(const std::string& shared_data,
                                                          const std::string& cache_dir) {
  const std::string dir = shared_data + "/isaacgymenvs/assets/factory/mesh/factory_insertion/";
  std::vector<DynamicBodySpec> bodies;
  for (const char* name : {"factory_round_hole_8mm_subdiv_3x", "factory_round_peg_8mm_loose"}) {
    const parts::TriangleMesh mesh = parts::ImportMesh(dir + name + ".obj").mesh;
    parts::DecompositionOptions options;
    options.max_concavity_m = 0.5 * (0.0081 - 0.007986) / 2.0;
    options.cache_dir = cache_dir;
    options.mesh_name = std::string(name) + ".obj";
    const parts::Decomposition pieces = parts::Decompose(mesh, options);
    DynamicBodySpec body;
    body.name = name;
    for (const parts::ConvexPiece& piece : pieces.pieces) body.shapes_P.push_back(piece);
    // The hole mesh is open only by T-junctions on its rims (parts/README.md); closed by
    // splitting them, it gives the mass properties (the peg's mesh comes back unchanged).
    body.mass = parts::ComputeMassProperties(parts::SplitTJunctions(mesh).mesh, 8000.0);
    body.friction = 0.5;
    bodies.push_back(std::move(body));
  }
  return bodies;
}

}  // namespace asmv::sim::testing
