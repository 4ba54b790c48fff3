#pragma once
// A Bullet rigid-body dynamics world behind a Bullet-free interface.
//
// Bodies are static (the workstation: a box or a triangle mesh), dynamic (parts, with the
// mass, centre of mass and inertia of their meshes) or kinematic (robot links: placed by
// the caller every step; they push dynamic bodies and are never pushed). A dynamic body
// can be held to a kinematic one by a fixed constraint (a grasp) and released again. Contacts
// can be turned off pair by pair, and the touching pairs read back after a step.
//
// The interface speaks SI units and poses of the part frame P (X_WP); inside, Bullet runs
// in double precision with millimetres as its unit and each dynamic body's frame at its
// centre of mass along its principal axes of inertia (what Bullet requires). Every Bullet
// setting that depends on that scale is set in one place in dynamics_world.cc, and
// docs/physics.md gives what was measured with them.
//
// Time advances in fixed steps. Bullet is not thread-safe: use one DynamicsWorld per
// thread. A world's results depend only on what was added to it and the calls made on
// it, in order: the same calls on a fresh world give bit-identical poses.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "parts/collision_shape.h"
#include "parts/mass_properties.h"
#include "parts/mesh.h"

namespace asmv::sim {

/// Handle of a body in one DynamicsWorld (0, 1, 2, ... in the order added, all kinds).
using RigidBodyId = int;
/// Handle of a grasp constraint in one DynamicsWorld (0, 1, 2, ... in the order made).
using GraspId = int;

/// The contact features of convex pieces (the faces Bullet clips contacts with), made once
/// per distinct piece, the compounds of whole bodies (all their shapes in their body frame),
/// made once per distinct body, and the contacts that pairs of those pieces make at a world's
/// first step, once per pair and pair of poses: handed to every world given the same cache. A
/// validation run builds the same parts at the same poses in one world per subassembly. It
/// grows with the distinct pieces, bodies, and pairs of pieces and their poses it is given.
/// Thread-safe (worlds on several threads may share one); a world gives the same results, bit
/// for bit, with or without one.
class ConvexPieceCache {
 public:
  ConvexPieceCache();
  ~ConvexPieceCache();
  ConvexPieceCache(const ConvexPieceCache&) = delete;
  ConvexPieceCache& operator=(const ConvexPieceCache&) = delete;

  /// Pairs of pieces at given poses whose contacts at a world's first step it holds.
  std::size_t FirstContactCount() const;

  struct Impl;
  /// Bullet's side, for dynamics_world.cc only.
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Settings of a dynamics world.
struct DynamicsSettings {
  /// Fixed time step, s. At 1 kHz a resting stack of three drifts 2 um per second and a
  /// peg in its hole 0.006 um; at 240 Hz 4 and 25 times more (docs/physics.md).
  double time_step_s = 1e-3;
  /// Gravity in the world frame W, m/s^2.
  Eigen::Vector3d gravity_m_s2 = Eigen::Vector3d(0, 0, -9.81);
  /// Let dynamic bodies that have stayed slow for a while sleep (Bullet then stops moving
  /// them until something active touches them). Thresholds: dynamics_world.cc.
  bool allow_sleeping = true;
  /// Where the world takes convex pieces' contact features, bodies' compounds and its pairs'
  /// first contacts from, and leaves those it makes; none: the world makes all of them itself.
  std::shared_ptr<ConvexPieceCache> piece_cache;
};

/// Kind of a body.
enum class RigidBodyKind { kStatic, kDynamic, kKinematic };

/// A static body: a box when `box_size_m` is non-zero, else the triangle mesh `mesh_T`
/// (used exactly, as given).
struct StaticBodySpec {
  std::string name;
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();  ///< edge lengths, box centred on T
  parts::TriangleMesh mesh_T;                            ///< in T, metres
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  double friction = 0.5;  ///< Coulomb coefficient
};

/// A dynamic body: a part with its collision shapes and mass properties.
struct DynamicBodySpec {
  std::string name;
  /// Collision shapes in the part frame P, metres, used as given (their union is the
  /// solid that collides).
  std::vector<parts::CollisionShape> shapes_P;
  /// Mass, centre of mass and inertia about it, in P (parts::ComputeMassProperties).
  parts::MassProperties mass;
  /// Coulomb coefficient. A contact between bodies a and b uses sqrt(friction_a *
  /// friction_b), so equal coefficients give that coefficient.
  double friction = 0.5;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();  ///< starting pose, at rest
};

/// Where a body is and how fast it moves.
struct RigidBodyState {
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();  ///< body frame (P, or L) in W
  /// Centre of mass in W, metres (the frame origin for static and kinematic bodies).
  Eigen::Vector3d p_WCm = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WCm = Eigen::Vector3d::Zero();  ///< velocity of the centre of mass, W, m/s
  Eigen::Vector3d w_WP = Eigen::Vector3d::Zero();   ///< angular velocity, W, rad/s
  bool sleeping = false;                            ///< dynamic bodies only
};

/// A point where two bodies touch or overlap.
struct ContactPoint {
  /// Midway between the two surfaces, W, metres.
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  double depth_m = 0;  ///< how far the surfaces overlap there, m (0: touching)
};

/// Two bodies touching after a step.
struct BodyContact {
  RigidBodyId a = -1;                ///< the lower id
  RigidBodyId b = -1;                ///< the higher id
  std::vector<ContactPoint> points;  ///< deepest first (at least one)
};

/// What counts as a simulation gone wrong (DynamicsWorld::CheckDivergence).
struct DivergenceLimits {
  /// Every dynamic body's centre of mass must stay in this box (W, metres); an empty box
  /// checks nothing.
  Eigen::AlignedBox3d workspace_W;
  /// The mechanical energy (DynamicsWorld::MechanicalEnergy) must stay at or below this,
  /// J; nullopt checks nothing. Set it from the energy at rest plus an allowance: without
  /// moving kinematic bodies, energy can only be lost, never gained.
  std::optional<double> max_energy_J;
};

/// How a simulation diverged.
enum class DivergenceKind {
  kNonFinite,      ///< a pose or velocity is NaN or infinite
  kLeftWorkspace,  ///< a body's centre of mass left the workspace box
  kEnergyGrowth,   ///< the mechanical energy exceeded its limit
};

/// "non-finite state", "left the workspace", "energy growth".
const char* DivergenceKindName(DivergenceKind kind);

/// A divergence found by CheckDivergence.
struct Divergence {
  DivergenceKind kind = DivergenceKind::kNonFinite;
  RigidBodyId body = -1;    ///< the body concerned, -1 for energy growth
  std::string description;  ///< one sentence with the numbers, SI units
};

/// A Bullet dynamics world of static, dynamic and kinematic rigid bodies.
class DynamicsWorld {
 public:
  /// Throws asmv::Error for a non-positive or non-finite time step or a non-finite gravity.
  explicit DynamicsWorld(const DynamicsSettings& settings = {});
  ~DynamicsWorld();
  DynamicsWorld(const DynamicsWorld&) = delete;
  DynamicsWorld& operator=(const DynamicsWorld&) = delete;

  /// Adds a static body. Throws asmv::Error naming it for a non-positive box size, a mesh
  /// without triangles, a non-finite vertex or an index out of range, a negative friction.
  RigidBodyId AddStaticBody(const StaticBodySpec& spec);

  /// Adds a dynamic body at `spec.X_WP`, at rest. Throws asmv::Error naming it for no
  /// shapes, an invalid shape (a convex piece with fewer than 4 points or flat, a primitive
  /// of non-positive size), a non-positive or non-finite mass, an inertia that is not
  /// symmetric positive definite, a negative friction.
  RigidBodyId AddDynamicBody(const DynamicBodySpec& spec);

  /// Adds a kinematic body made of `shapes_L` (in its frame L, metres) at `X_WL`. A body
  /// without shapes collides with nothing: a frame to hold grasps by (a TCP). Throws
  /// asmv::Error naming it as AddDynamicBody does for an invalid shape and the friction.
  RigidBodyId AddKinematicBody(const std::string& name,
                               const std::vector<parts::CollisionShape>& shapes_L,
                               const Eigen::Isometry3d& X_WL, double friction = 0.5);

  /// Moves kinematic body `id` to `X_WL` over the next Step(), with the constant velocity
  /// that takes it there (so it pushes what it meets on the way).
  void SetKinematicPose(RigidBodyId id, const Eigen::Isometry3d& X_WL);

  /// Puts body `id` at `X_WP` (of its frame, P or L) at rest, now: a dynamic body with zero
  /// velocities, awake, its rest time started afresh; a kinematic body without the velocity
  /// SetKinematicPose would give it, so it pushes nothing on the next step (it stays there
  /// until moved again). Static bodies do not move (ASMV_CHECK).
  void SetPose(RigidBodyId id, const Eigen::Isometry3d& X_WP);

  /// Turns contacts between bodies `a` and `b` off (`collide` false) or back on. Turning
  /// them off drops the contact points the pair has now, so neither pushes the other from
  /// the next step on. Bodies that can never collide (static and kinematic ones with each
  /// other) are accepted and stay as they are.
  void SetPairCollision(RigidBodyId a, RigidBodyId b, bool collide);

  /// Holds dynamic body `body` to kinematic body `holder` at their present relative pose
  /// (a fixed constraint; the two no longer collide with each other) and wakes it.
  GraspId Grasp(RigidBodyId body, RigidBodyId holder);
  /// Removes the grasp: the body moves freely from its present state on. A grasp is
  /// released once (ASMV_CHECK).
  void Release(GraspId grasp);

  /// Advances the world by one time step.
  void Step();
  /// Steps taken and simulated time (steps x time step), s.
  std::int64_t step_count() const;
  double time_s() const;
  const DynamicsSettings& settings() const;

  int BodyCount() const;
  const std::string& Name(RigidBodyId id) const;
  RigidBodyKind Kind(RigidBodyId id) const;
  /// Mass of a dynamic body, kg (0 for static and kinematic bodies).
  double Mass(RigidBodyId id) const;
  /// The axis-aligned box around body `id`'s collision shapes now, W, metres.
  Eigen::AlignedBox3d Bounds(RigidBodyId id) const;
  /// Pose, speeds and sleeping state of body `id` now.
  RigidBodyState State(RigidBodyId id) const;
  /// The pairs of bodies touching or overlapping after the last Step(), sorted by (a, b):
  /// the contact points at a distance of zero or less (Bullet keeps points up to 0.02 mm
  /// apart as well; they are left out). Static and kinematic bodies collide with dynamic
  /// bodies only, so a pair always holds a dynamic body. Empty before the first step.
  std::vector<BodyContact> Contacts() const;
  /// True when every dynamic body sleeps (and there is at least one).
  bool AllAsleep() const;
  /// Kinetic energy of the dynamic bodies plus their potential energy in gravity
  /// (-m g . p_WCm, zero at the world origin), J.
  double MechanicalEnergy() const;
  /// The first divergence found (bodies in id order: non-finite state, then the
  /// workspace; then the energy), or nullopt.
  std::optional<Divergence> CheckDivergence(const DivergenceLimits& limits) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace asmv::sim
