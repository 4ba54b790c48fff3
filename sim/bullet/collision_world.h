#pragma once
// A Bullet collision world for swept-volume queries, behind a Bullet-free interface.
//
// Static obstacles are exact triangle meshes; moving bodies are sets of convex shapes. The
// interface speaks SI units (metres) and Eigen poses; inside, Bullet runs in double
// precision with millimetres as its unit, because its continuous collision code has
// tolerances hard-coded in world units (sim/bullet/README.md).
//
// Bullet is not thread-safe: use one CollisionWorld per thread. Every query result depends
// only on the world's contents and the query, never on other worlds.

#include <Eigen/Geometry>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "parts/collision_shape.h"
#include "parts/mesh.h"

namespace asmv::sim {

/// Handle of a static obstacle in one CollisionWorld (0, 1, 2, ... in the order added).
using ObstacleId = int;
/// Handle of a moving body in one CollisionWorld (0, 1, 2, ... in the order added).
using BodyId = int;

/// Settings of sweep and overlap queries.
struct SweepOptions {
  /// Contacts up to this depth count as touching, not as a collision (metres). Surfaces of
  /// mated parts meet exactly; decomposed pieces may stand out from the mesh by a little.
  double touch_tolerance_m = 2e-5;
};

/// One obstacle met by a moving body.
struct ObstacleHit {
  ObstacleId obstacle = -1;
  std::string obstacle_name;
  /// Index of the path sample where the overlap starts: the hit lies between sample
  /// `sample` and `sample + 1` (or at `sample` itself when `fraction` is 0).
  int sample = -1;
  /// Where between the two samples (0..1) the body has gone the touch tolerance into the
  /// obstacle (the first contact deeper than touching).
  double fraction = 0;
  double time_s = 0;  ///< time at `fraction`, interpolated between the samples' times
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();  ///< contact point there, world, metres
  /// Deepest penetration of the obstacle from the hit on, metres: the largest of the depth
  /// in the hit's segment (at its end pose if it ends inside, else halfway between entry
  /// and exit) and the depths at up to 8 later samples spread evenly over the rest of the
  /// path, up to the first one found outside the obstacle.
  double depth_m = 0;
};

/// A body's path through the world: poses of its frame B in the world, with times.
struct SweepRequest {
  BodyId body = -1;
  std::vector<Eigen::Isometry3d> X_WB;  ///< at least one pose
  std::vector<double> time_s;           ///< same length as X_WB (or empty: times 0, 1, 2...)
  std::set<ObstacleId> ignore;          ///< obstacles not to test
};

/// Everything the body met along the path: the earliest hit per obstacle, sorted by id.
struct SweepResult {
  std::vector<ObstacleHit> hits;
  int casts = 0;  ///< convex casts performed (pieces x segments), for benchmarks
};

/// A penetration of a body at one pose.
struct Penetration {
  ObstacleId obstacle = -1;
  std::string obstacle_name;
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();  ///< deepest point, world, metres
  double depth_m = 0;                                 ///< metres, > touch tolerance
};

/// A collision world of static triangle-mesh obstacles and moving convex bodies.
class CollisionWorld {
 public:
  CollisionWorld();
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// Adds a static obstacle: `mesh_O` (metres, in the obstacle frame O) placed at `X_WO`.
  /// The mesh is used exactly (no hull, no decomposition). Throws asmv::Error when the mesh
  /// has no triangles, a non-finite vertex or an index out of range.
  ObstacleId AddObstacle(const std::string& name, const parts::TriangleMesh& mesh_O,
                         const Eigen::Isometry3d& X_WO);
  /// Moves obstacle `id` to `X_WO`.
  void SetObstaclePose(ObstacleId id, const Eigen::Isometry3d& X_WO);
  /// Where obstacle `id` is.
  const Eigen::Isometry3d& ObstaclePose(ObstacleId id) const;
  const std::string& ObstacleName(ObstacleId id) const;
  int ObstacleCount() const;

  /// Adds a moving body made of `shapes_B` (in the body frame B, metres), used as they are
  /// with zero collision margin. Throws asmv::Error when a convex piece has fewer than 4
  /// points or is flat, or a primitive has a non-positive size.
  BodyId AddMovingBody(const std::string& name, const std::vector<parts::CollisionShape>& shapes_B);
  const std::string& BodyName(BodyId id) const;

  /// Sweeps the body along its path: convex casts between consecutive samples (so nothing
  /// thin is skipped between samples), plus overlap tests at the first and last pose (casts
  /// that start inside an obstacle are unreliable). Contacts no deeper than the touch
  /// tolerance are not hits.
  SweepResult Sweep(const SweepRequest& request, const SweepOptions& options = {}) const;

  /// Obstacles the body penetrates deeper than the touch tolerance at pose `X_WB`, sorted
  /// by id, each with its deepest point.
  std::vector<Penetration> Penetrations(BodyId body, const Eigen::Isometry3d& X_WB,
                                        const std::set<ObstacleId>& ignore = {},
                                        const SweepOptions& options = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace asmv::sim
