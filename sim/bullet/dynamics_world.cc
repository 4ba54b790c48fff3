// The Bullet side of DynamicsWorld. Everything here is in millimetres (Bullet's unit),
// kilograms and seconds, and converted at the public functions.

#include "sim/bullet/dynamics_world.h"

#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <BulletCollision/CollisionShapes/btConvexPolyhedron.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btPolyhedralContactClipping.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <variant>

#include "parts/convex_hull.h"
#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"

namespace asmv::sim {
namespace {

// ---------------------------------------------------------------------------------------
// Bullet's thresholds for this world, in Bullet's units (mm, s, rad). Bullet's defaults are
// tuned for bodies about a metre in size with the metre as unit; here the unit is the
// millimetre and parts are 5-500 mm with fits down to 0.06 mm of clearance, so every
// setting that depends on the scale is chosen here, and only here.
// ---------------------------------------------------------------------------------------

// Collision margins, mm. Convex hulls get none: a margin grows a hull outward (Bullet's
// 0.04 would close a 0.06 mm clearance fit twice over), and with polyhedral contacts (below)
// a hull needs none for a steady manifold. Boxes and cylinders keep their margin inside
// their size; 0.01 mm rounds their edges invisibly.
constexpr double kHullMarginMm = 0.0;
constexpr double kPrimitiveMarginMm = 0.01;
// Contacts between polyhedra (hulls, boxes) by clipping their faces against each other,
// which gives the whole contact patch at once, reduced to four points that span it
// (PatchAlgorithm). GJK alone gives one point per step: a box set down flat is first held
// at one corner and turns, and a peg on its end rocks without end.
constexpr bool kPolyhedralContacts = true;
// Contact breaking threshold, mm: contact points are made up to this distance apart
// (speculative: they only stop an approach) and kept until they separate or slide this
// far. Bullet's default (2% of a shape's size) would be 0.1-10 mm here and would put
// every wall of a loose fit (0.06 mm clearance) into the solver; 0.02 mm keeps only
// surfaces that touch.
constexpr double kContactBreakingMm = 0.02;
// Penetration the solver leaves alone, mm (linear slop): a resting body sinks this far
// into its support and stays there instead of being pushed out and falling back every
// step. 1 um is far below every tolerance that is checked.
constexpr double kLinearSlopMm = 1e-3;
// Split impulse: penetrations are removed by a separate position correction that adds no
// velocity (no energy), from any depth (threshold 0 mm; Bullet's -0.04 would leave all
// penetrations at this scale to velocity-level Baumgarte correction, which adds kinetic
// energy). erp2: the fraction of a penetration removed per step (Bullet's is 0.2).
constexpr bool kSplitImpulse = true;
constexpr double kSplitImpulsePenetrationThresholdMm = 0.0;
constexpr double kSplitImpulseErp = 0.8;
// Solver: 100 iterations per step, two friction directions per contact fixed by the
// contact normal (not by the sliding velocity, which turns with every jitter). A peg
// standing on its 8 mm end still rocks at 0.2 mm/s after 2 s with 30 iterations and at
// 0.1 mm/s with 50; 100 bring it under 0.02 mm/s, slow enough to sleep. Bullet's own warm
// start (0.85 of last step's impulses), order (contacts, then friction, not shuffled) and
// relaxation (1) stay: on the pendulum's 61 settles 60 or 150 iterations, a warm start of 1,
// shuffled or interleaved rows and a relaxation of 0.9-1.4 all took more steps or more CPU
// time (docs/physics.md, Measured). Bullet's SIMD rows are single precision only.
constexpr int kSolverIterations = 100;
constexpr int kSolverModeFlags =
    SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION;
// The solver stops early when an iteration changes no constraint's velocity by more than
// 1e-5 mm/s (Bullet compares the largest squared change, (mm/s)^2, with this; its default 0
// never stops early). That is 10^4 times below the sleeping speed: the iterations left would
// change nothing that is measured. A box resting on the table converges in two iterations;
// a part resting on another dynamic part does not in 100, as in 99% of the pendulum scene's
// solves: Gauss-Seidel over the four normal rows of a patch (one more than the height and
// two tilts they hold) on a stack of dynamic bodies removes only about 2% of the velocities'
// error per iteration (docs/physics.md, "Why the solver does not converge"); 500 iterations
// still end at 1e-7 and cost more than the steps they save, and solving a patch's normal
// rows as one contact problem left the solves of the subassemblies holding the pendulum at
// 100 as well. Looser (1e-4 to 1e-1) leaves bodies trembling longer: at 1e-2 the pendulum's
// settles took 6,209 steps instead of 4,916 and twice the CPU time.
constexpr double kSolverResidualMm2PerS2 = 1e-10;
// Sleeping: a dynamic body whose centre of mass moves slower than 0.1 mm/s and that turns
// slower than 0.001 rad/s (0.06 deg/s) for kSleepTime_s falls asleep with the rest of its
// island (everything in contact with it). At those speeds it would take 10 s to move the
// smallest threshold that is checked (1 mm, 1 degree). Bullet's defaults (0.8 units/s,
// 1 rad/s) are for metres; its deactivation time is a process-wide global (2 s) that is
// left alone: the world hands Bullet a long-expired timer instead (see UpdateSleeping).
constexpr double kSleepLinearMmPerS = 0.1;
constexpr double kSleepAngularRadPerS = 1e-3;
constexpr double kSleepTime_s = 0.1;
// Continuous collision detection (CCD): a body that moves more than kCcdMotionFraction of
// its smallest half size in one step is swept as a sphere of kCcdSphereFraction of that
// half size about its centre of mass, so that it cannot pass through a thin wall between
// two steps. Both in the body's own size, since Bullet's (units per step) are absolute.
constexpr double kCcdMotionFraction = 0.5;
constexpr double kCcdSphereFraction = 0.2;
// Bullet's deterministic processing of overlapping pairs, so that repeated runs agree.
constexpr bool kDeterministicOverlappingPairs = true;
// Contact patches (PatchAlgorithm). A patch keeps the points it holds while they still span
// at least kPatchHoldSpan of the area (for two points, the length) that the newly chosen
// would, and the deepest of them is within kPatchHoldDepthMm (a tenth of the linear slop) of
// the deepest point: on a flat resting contact every point is equally deep, and choosing
// afresh each step would hop between equivalent points, restart their impulses and keep the
// body trembling above the sleeping speed. A patch is recomputed only when the pair has moved
// relative to each other by more than kPatchReuseMm or turned by more than kPatchReuseRad
// since it was made; until then its points, tracked on both bodies, stand (Bullet refreshes
// their positions and depths every step). The distance is twice the linear slop: a body set
// down at its assembled pose sinks into the slop in its first step (1.0 to 1.7 um for 99% of
// the pendulum scene's touching pairs of pieces), so at the slop itself every patch was made
// again at the second step, 7% of all settling time. No point enters the contact unnoticed
// by more than 2 um, 1/500 of the default drift threshold (1 mm), and a point that
// was beyond the breaking threshold (10 times that) cannot reach the surface before the patch
// is made again. The turn moves a point 10 mm from a piece's centre by 1 um. 3 and 5 um saved
// 3% more wall time, and let points in deeper; a tenth of the slop and of the turn (0.1 um,
// 1e-5 rad) recomputed the patches of a body still above the sleeping speed (0.2 um per 2 ms
// step) at nearly every step, and the pendulum's settles took twice the CPU time for the same
// verdicts (docs/physics.md, Measured).
constexpr double kPatchHoldSpan = 0.99;
constexpr double kPatchHoldDepthMm = 1e-4;
constexpr double kPatchReuseMm = 2 * kLinearSlopMm;
constexpr double kPatchReuseRad = 1e-4;
// Merged patches (MergingSolver). The contact points of a body pair, over all its pairs of
// pieces, are grouped by normal and each group of more than kMergedPatchPoints is reduced to
// that many for the solver. Normals within kMergeNormalRad (0.57 degree) are one group: the
// faces of one flat surface cut into pieces agree to rounding, while the facets of the
// finest shipped polygon (a 288-gon, 1.25 degrees apart) stay apart.
constexpr size_t kMergedPatchPoints = 4;
constexpr double kMergeNormalRad = 0.01;
// Pieces of two bodies (CompoundPairAlgorithm). The pairs of pieces that can touch are found
// from the bodies' trees of piece bounds grown by kPieceListMarginMm beyond the reach of a
// contact, and that list stands until the bodies have moved that far relative to each other:
// no piece pair left out can come within reach before. Bullet walks both trees, bounds every
// piece and drops pairs whose bounds part, at every step; a settling body moves a few um per
// step, so 0.1 mm holds the list for tens of steps (the pendulum's settles made it again at
// 1.5% of a body pair's steps) while adding few pairs (those within 0.1 mm that are apart cost
// a GJK query, then the apart test below). 0.03 mm and 0.3 mm took the same CPU time.
constexpr double kPieceListMarginMm = 0.1;
// ---------------------------------------------------------------------------------------

btVector3 ToBtMm(const Eigen::Vector3d& p_m) {
  return btVector3(p_m.x() * kMmPerM, p_m.y() * kMmPerM, p_m.z() * kMmPerM);
}
Eigen::Vector3d FromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btTransform ToBtMm(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  const btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                          R(2, 2));
  return btTransform(basis, ToBtMm(Eigen::Vector3d(X.translation())));
}
Eigen::Isometry3d FromBtMm(const btTransform& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& b = t.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = b[r][c];
  }
  X.translation() = FromBt(t.getOrigin()) / kMmPerM;
  return X;
}

std::string Named(const std::string& what, const std::string& name) {
  return what + " '" + name + "'";
}

void CheckFriction(double friction, const std::string& what) {
  if (!(friction >= 0) || !std::isfinite(friction)) {
    throw Error(what + ": friction must be a non-negative number, got " + Shortest(friction));
  }
}

// Bullet multiplies the two bodies' coefficients at a contact; giving it square roots
// makes that product the geometric mean, so equal coefficients mean what they say.
double BulletFriction(double friction) { return std::sqrt(friction); }

// The shapes of one body as a compound in its Bullet frame B (mm), owning every child.
struct Compound {
  std::unique_ptr<btCompoundShape> shape = std::make_unique<btCompoundShape>();
  std::vector<std::unique_ptr<btCollisionShape>> children;
  double min_half_size_mm = std::numeric_limits<double>::infinity();

  void Add(std::unique_ptr<btCollisionShape> child, const Eigen::Isometry3d& X_BS) {
    shape->addChildShape(ToBtMm(X_BS), child.get());
    children.push_back(std::move(child));
  }
};

}  // namespace

// Polyhedra by the exact coordinates of the points they were made from (mm), and the
// compounds of whole bodies by their shapes and body frames (CompoundKey). A compound is never
// changed once made: the worlds sharing it only read it (Bullet's collision algorithms query a
// compound's shapes and the tree of their bounds, and keep their own state). The pieces of
// those compounds live as long as the cache, so their addresses name them: first_contacts
// keeps, by a pair of them and their poses, what their pair first made (FirstContacts).
struct ConvexPieceCache::Impl {
  struct FirstContacts;
  ~Impl();

  std::mutex mutex;
  std::map<std::vector<std::array<double, 3>>, btConvexPolyhedron> polyhedra;
  std::map<std::vector<std::uint64_t>, std::shared_ptr<Compound>> compounds;
  std::set<const btCollisionShape*> pieces;  // of the compounds
  std::unique_ptr<FirstContacts> first_contacts;
};

ConvexPieceCache::ConvexPieceCache() : impl_(std::make_unique<Impl>()) {}
ConvexPieceCache::~ConvexPieceCache() = default;

namespace {

// The convex hull of `points_S` (metres, frame S), as given; its polyhedron from `cache`
// when it holds one for these points (nullptr: none).
std::unique_ptr<btCollisionShape> MakeHull(const std::vector<Eigen::Vector3d>& points_S,
                                           const std::string& what, ConvexPieceCache* cache) {
  if (points_S.size() < 4) {
    throw Error(what + ": a convex piece needs at least 4 points, got " +
                std::to_string(points_S.size()));
  }
  for (const Eigen::Vector3d& p : points_S) {
    if (!p.allFinite()) throw Error(what + ": non-finite coordinate");
  }
  auto shape = std::make_unique<btConvexHullShape>();
  std::vector<std::array<double, 3>> key;
  key.reserve(points_S.size());
  for (const Eigen::Vector3d& p : points_S) {
    const btVector3 p_mm = ToBtMm(p);
    shape->addPoint(p_mm, false);
    key.push_back({p_mm.x(), p_mm.y(), p_mm.z()});
  }
  shape->recalcLocalAabb();
  shape->setMargin(kHullMarginMm);
  if (cache != nullptr) {
    ConvexPieceCache::Impl& c = cache->impl();
    const std::lock_guard<std::mutex> lock(c.mutex);
    const auto found = c.polyhedra.find(key);
    if (found != c.polyhedra.end()) {  // made from these points, so neither flat nor new
      shape->setPolyhedralFeatures(found->second);
      return shape;
    }
  }
  // A flat piece has no volume: GJK on it gives meaningless depths, and clipping fails.
  if (!parts::SpansVolume(points_S)) {
    throw Error(what + ": convex piece is flat (its points span no volume)");
  }
  if (kPolyhedralContacts) {
    shape->initializePolyhedralFeatures();
    if (cache != nullptr && shape->getConvexPolyhedron() != nullptr) {
      ConvexPieceCache::Impl& c = cache->impl();
      const std::lock_guard<std::mutex> lock(c.mutex);
      c.polyhedra.try_emplace(std::move(key), *shape->getConvexPolyhedron());
    }
  }
  return shape;
}

// A box of half edge lengths `half_m`, its margin inside its size.
std::unique_ptr<btBoxShape> MakeBox(const Eigen::Vector3d& half_m) {
  auto box = std::make_unique<btBoxShape>(ToBtMm(half_m));
  box->setMargin(std::min(kPrimitiveMarginMm, 0.5 * half_m.minCoeff() * kMmPerM));
  if (kPolyhedralContacts) box->initializePolyhedralFeatures();
  return box;
}

// Positive finite sizes only: true when every value is.
bool AllPositive(std::initializer_list<double> sizes) {
  return std::all_of(sizes.begin(), sizes.end(),
                     [](double v) { return v > 0 && std::isfinite(v); });
}

// The compound of `shapes_P` with every shape moved by X_BP (body frame B from P).
Compound MakeCompound(const std::vector<parts::CollisionShape>& shapes_P,
                      const Eigen::Isometry3d& X_BP, const std::string& what,
                      ConvexPieceCache* cache) {
  if (shapes_P.empty()) throw Error(what + ": no collision shapes");
  Compound compound;
  for (size_t k = 0; k < shapes_P.size(); ++k) {
    const std::string piece = what + " shape " + std::to_string(k);
    const auto require = [&piece](bool ok, const char* message) {
      if (!ok) throw Error(piece + ": " + message);
    };
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, parts::ConvexPiece>) {
            std::vector<Eigen::Vector3d> points_B;
            points_B.reserve(s.points_P.size());
            for (const Eigen::Vector3d& p : s.points_P) points_B.push_back(X_BP * p);
            compound.Add(MakeHull(points_B, piece, cache), Eigen::Isometry3d::Identity());
          } else if constexpr (std::is_same_v<T, parts::BoxShape>) {
            const Eigen::Vector3d& h = s.half_extents_m;
            require(AllPositive({h.x(), h.y(), h.z()}), "box size must be positive");
            compound.Add(MakeBox(h), X_BP * s.X_PS);
          } else if constexpr (std::is_same_v<T, parts::CylinderShape>) {
            require(AllPositive({s.radius_m, s.length_m}),
                    "cylinder radius and length must be positive");
            const double r = s.radius_m * kMmPerM, half = 0.5 * s.length_m * kMmPerM;
            auto cylinder = std::make_unique<btCylinderShapeZ>(btVector3(r, r, half));
            cylinder->setMargin(std::min(kPrimitiveMarginMm, 0.5 * std::min(r, half)));
            compound.Add(std::move(cylinder), X_BP * s.X_PS);
          } else {
            static_assert(std::is_same_v<T, parts::SphereShape>);
            require(AllPositive({s.radius_m}), "sphere radius must be positive");
            compound.Add(std::make_unique<btSphereShape>(s.radius_m * kMmPerM), X_BP * s.X_PS);
          }
        },
        shapes_P[k]);
  }
  compound.shape->recalculateLocalAabb();
  btVector3 lo, hi;
  compound.shape->getAabb(btTransform::getIdentity(), lo, hi);
  const btVector3 half = 0.5 * (hi - lo);
  compound.min_half_size_mm = std::min({half.x(), half.y(), half.z()});
  return compound;
}

// The exact bits of `shapes_P` and `X_BP`, which make a body's compound: equal keys, equal
// compounds.
std::vector<std::uint64_t> CompoundKey(const std::vector<parts::CollisionShape>& shapes_P,
                                       const Eigen::Isometry3d& X_BP) {
  std::vector<std::uint64_t> key;
  const auto add = [&key](double v) { key.push_back(std::bit_cast<std::uint64_t>(v)); };
  const auto add_pose = [&add](const Eigen::Isometry3d& X) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) add(X.matrix()(r, c));
    }
  };
  add_pose(X_BP);
  for (const parts::CollisionShape& shape : shapes_P) {
    key.push_back(shape.index());
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, parts::ConvexPiece>) {
            key.push_back(s.points_P.size());
            for (const Eigen::Vector3d& p : s.points_P) add(p.x()), add(p.y()), add(p.z());
          } else {
            add_pose(s.X_PS);
            if constexpr (std::is_same_v<T, parts::BoxShape>) {
              add(s.half_extents_m.x()), add(s.half_extents_m.y()), add(s.half_extents_m.z());
            } else if constexpr (std::is_same_v<T, parts::CylinderShape>) {
              add(s.radius_m), add(s.length_m);
            } else {
              static_assert(std::is_same_v<T, parts::SphereShape>);
              add(s.radius_m);
            }
          }
        },
        shape);
  }
  return key;
}

// The compound of `shapes_P` moved by X_BP (MakeCompound), made once per `cache` (nullptr:
// none) and shared by every body built from the same shapes and frame.
std::shared_ptr<Compound> SharedCompound(const std::vector<parts::CollisionShape>& shapes_P,
                                         const Eigen::Isometry3d& X_BP, const std::string& what,
                                         ConvexPieceCache* cache) {
  if (cache == nullptr) {
    return std::make_shared<Compound>(MakeCompound(shapes_P, X_BP, what, nullptr));
  }
  std::vector<std::uint64_t> key = CompoundKey(shapes_P, X_BP);
  ConvexPieceCache::Impl& c = cache->impl();
  {
    const std::lock_guard<std::mutex> lock(c.mutex);
    const auto found = c.compounds.find(key);
    if (found != c.compounds.end()) return found->second;
  }
  // Made outside the lock (MakeHull takes it); a compound another thread made meanwhile from
  // the same key is the same, and the first one stays.
  auto made = std::make_shared<Compound>(MakeCompound(shapes_P, X_BP, what, cache));
  const std::lock_guard<std::mutex> lock(c.mutex);
  const auto [at, inserted] = c.compounds.try_emplace(std::move(key), std::move(made));
  if (inserted) {
    for (const auto& piece : at->second->children) c.pieces.insert(piece.get());
  }
  return at->second;
}

// Sets what every body in this world shares: no restitution or damping, the sleeping
// thresholds, CCD for its size.
void ConfigureBody(btRigidBody& body, double friction, double min_half_size_mm) {
  body.setFriction(BulletFriction(friction));
  body.setRestitution(0);
  body.setRollingFriction(0);
  body.setSpinningFriction(0);
  body.setDamping(0, 0);
  body.setSleepingThresholds(kSleepLinearMmPerS, kSleepAngularRadPerS);
  body.setCcdMotionThreshold(kCcdMotionFraction * min_half_size_mm);
  body.setCcdSweptSphereRadius(kCcdSphereFraction * min_half_size_mm);
}

// Contacts of polyhedra, reduced to four points that span the patch.
//
// Face clipping (kPolyhedralContacts) gives every vertex of the contact patch at once, but
// a manifold holds four points, and Bullet keeps whichever four its insertion heuristic
// leaves: for a peg standing on its 288-gon end that can be three neighbours on one side
// and one opposite, and a tall part on such a base rocks on it for ever. Here each call's
// points are buffered and reduced to the deepest, the one farthest from it, the one making
// the largest triangle with both, and the one farthest outside that triangle; old manifold
// points that none of them replaces are dropped, since the new patch supersedes them.
struct PatchPoint {
  btVector3 normal_on_b;
  btVector3 point_on_b;
  double depth = 0;
};

// For each of the points `held_W` a patch holds, the nearest of `points` within `reach2`
// (squared, mm^2); empty unless every held point has one of its own.
std::vector<int> HeldPoints(const std::vector<PatchPoint>& points,
                            const std::vector<btVector3>& held_W, double reach2) {
  std::vector<int> held;
  // Up to four held points per pass over `points` (a patch holds four): their searches are
  // independent, so the processor runs them side by side.
  constexpr size_t kPerPass = 4;
  for (size_t first = 0; first < held_W.size(); first += kPerPass) {
    const size_t count = std::min(kPerPass, held_W.size() - first);
    std::array<int, kPerPass> best;
    std::array<double, kPerPass> best_d2;
    best.fill(-1);
    best_d2.fill(reach2);
    for (int k = 0; k < static_cast<int>(points.size()); ++k) {
      for (size_t h = 0; h < count; ++h) {
        const double d2 = (points[k].point_on_b - held_W[first + h]).length2();
        if (d2 < best_d2[h]) best[h] = k, best_d2[h] = d2;
      }
    }
    for (size_t h = 0; h < count; ++h) {
      if (best[h] < 0 || std::find(held.begin(), held.end(), best[h]) != held.end()) return {};
      held.push_back(best[h]);
    }
  }
  return held;
}

// How far points `ks` of `points` spread: 0 for one, the distance of two (mm), the area of
// the convex hull of three or four seen along the normal (mm^2: the largest of the triangles
// and of the three quadrilaterals through all four).
double PatchSpan(const std::vector<PatchPoint>& points, const std::vector<int>& ks) {
  const auto at = [&points](int i) -> const btVector3& { return points[i].point_on_b; };
  if (ks.size() < 3) return ks.size() == 2 ? (at(ks[1]) - at(ks[0])).length() : 0.0;
  const btVector3 n = points[ks[0]].normal_on_b;
  const auto twice = [&](int p, int q, int r) {
    return std::abs(static_cast<double>((at(q) - at(p)).cross(at(r) - at(p)).dot(n)));
  };
  if (ks.size() == 3) return 0.5 * twice(ks[0], ks[1], ks[2]);
  const int a = ks[0], b = ks[1], c = ks[2], d = ks[3];
  double best = std::max({twice(a, b, c), twice(a, b, d), twice(a, c, d), twice(b, c, d)});
  for (const std::array<int, 4>& o :
       {std::array{a, b, c, d}, std::array{a, b, d, c}, std::array{a, c, b, d}}) {
    const btVector3 quad = (at(o[1]) - at(o[0])).cross(at(o[2]) - at(o[0])) +
                           (at(o[2]) - at(o[0])).cross(at(o[3]) - at(o[0]));
    best = std::max(best, std::abs(static_cast<double>(quad.dot(n))));
  }
  return 0.5 * best;
}

// At most four of `points` that span them: the deepest, the one farthest from it, the one
// making the largest triangle with both and the one farthest outside that triangle.
std::vector<int> ReducePatch(const std::vector<PatchPoint>& points) {
  const int n = static_cast<int>(points.size());
  const auto at = [&points](int i) -> const btVector3& { return points[i].point_on_b; };
  const auto argmax = [n](const auto& score) {
    int best = -1;
    double best_score = 0;
    for (int i = 0; i < n; ++i) {
      const double s = score(i);
      if (best < 0 || s > best_score) best = i, best_score = s;
    }
    return std::make_pair(best, best_score);
  };
  const int a = argmax([&](int i) { return -points[i].depth; }).first;
  const btVector3 normal = points[a].normal_on_b;
  const int b = argmax([&](int i) { return (at(i) - at(a)).length2(); }).first;
  std::vector<int> keep = {a};
  if ((at(b) - at(a)).length2() == 0) return keep;
  keep.push_back(b);
  // Signed twice-area of (p, q, r) seen along the normal.
  const auto area = [&](const btVector3& p, const btVector3& q, const btVector3& r) {
    return static_cast<double>((q - p).cross(r - p).dot(normal));
  };
  const auto [c, c_area] = argmax([&](int i) { return std::abs(area(at(a), at(b), at(i))); });
  if (c_area == 0) return keep;
  keep.push_back(c);
  // Orient the triangle counter-clockwise, then take the point farthest outside an edge.
  const double sign = area(at(a), at(b), at(c)) > 0 ? 1.0 : -1.0;
  const auto [d, d_out] = argmax([&](int i) {
    return -std::min({sign * area(at(a), at(b), at(i)), sign * area(at(b), at(c), at(i)),
                      sign * area(at(c), at(a), at(i))});
  });
  if (d_out > 0) keep.push_back(d);
  return keep;
}

// The points of `points` (two or more) a patch keeps: those nearest to the points `held_W`
// it held (within `reach2`, mm^2) while they span at least kPatchHoldSpan of what the fresh
// choice (ReducePatch) would and the deepest of them is within kPatchHoldDepthMm of the
// deepest point; the fresh choice otherwise.
std::vector<int> ChoosePatch(const std::vector<PatchPoint>& points,
                             const std::vector<btVector3>& held_W, double reach2) {
  std::vector<int> keep = ReducePatch(points);
  const std::vector<int> held = HeldPoints(points, held_W, reach2);
  if (!held.empty() && held.size() == keep.size()) {
    double deepest = points[held[0]].depth;
    for (int k : held) deepest = std::min<double>(deepest, points[k].depth);
    if (deepest <= points[keep[0]].depth + kPatchHoldDepthMm &&
        PatchSpan(points, held) >= kPatchHoldSpan * PatchSpan(points, keep)) {
      keep = held;
    }
  }
  return keep;
}

class PatchResult : public btManifoldResult {
 public:
  PatchResult(const btCollisionObjectWrapper* b0, const btCollisionObjectWrapper* b1,
              double closest_point_threshold)
      : btManifoldResult(b0, b1) {
    m_closestPointDistanceThreshold = closest_point_threshold;
  }
  void addContactPoint(const btVector3& normal_on_b, const btVector3& point_on_b,
                       btScalar depth) override {
    if (depth <= m_manifoldPtr->getContactBreakingThreshold()) {
      points_.push_back({normal_on_b, point_on_b, depth});
    }
  }

  // Bullet clips faces only when the two shapes penetrate; for shapes that touch or nearly
  // do (every body set down at its assembled pose), GJK's single point is replaced by the
  // clipped patch here, so that a body set down flat is held flat from the first step.
  void ClipIfTouching(const btCollisionObjectWrapper* b0, const btCollisionObjectWrapper* b1) {
    if (points_.size() != 1 || points_[0].depth < 0) return;
    const btCollisionShape* s0 = b0->getCollisionShape();
    const btCollisionShape* s1 = b1->getCollisionShape();
    if (!s0->isPolyhedral() || !s1->isPolyhedral()) return;
    const btConvexPolyhedron* p0 =
        static_cast<const btPolyhedralConvexShape*>(s0)->getConvexPolyhedron();
    const btConvexPolyhedron* p1 =
        static_cast<const btPolyhedralConvexShape*>(s1)->getConvexPolyhedron();
    if (p0 == nullptr || p1 == nullptr) return;
    const PatchPoint gjk = points_[0];
    const double threshold = m_manifoldPtr->getContactBreakingThreshold();
    btVertexArray scratch0, scratch1;
    points_.clear();
    btPolyhedralContactClipping::clipHullAgainstHull(
        gjk.normal_on_b, *p0, *p1, b0->getWorldTransform(), b1->getWorldTransform(),
        gjk.depth - threshold, threshold, scratch0, scratch1, *this);
    if (points_.empty()) points_.push_back(gjk);
  }

  // Adds the reduced patch to `out` (whose shape identifiers are the caller's); returns the
  // points it added, in order.
  std::vector<PatchPoint> Flush(btManifoldResult& out) const {
    btPersistentManifold& manifold = *m_manifoldPtr;
    if (points_.size() < 2) {  // one point from GJK: the manifold accumulates them
      AddPoints(points_, manifold, out);
      return points_;
    }
    const double reach2 =
        manifold.getContactBreakingThreshold() * manifold.getContactBreakingThreshold();
    std::vector<btVector3> held_W;
    for (int i = 0; i < manifold.getNumContacts(); ++i) {
      held_W.push_back(manifold.getContactPoint(i).getPositionWorldOnB());
    }
    const std::vector<int> keep = ChoosePatch(points_, held_W, reach2);
    for (int i = manifold.getNumContacts() - 1; i >= 0; --i) {
      const btManifoldPoint& old = manifold.getContactPoint(i);
      bool replaced = false;
      for (int k : keep) {
        replaced = replaced ||
                   (old.getPositionWorldOnB() - points_[k].point_on_b).length2() < reach2 ||
                   (old.getPositionWorldOnA() - points_[k].point_on_b).length2() < reach2;
      }
      if (!replaced) manifold.removeContactPoint(i);
    }
    // Clipped points lie on a face: its normal (towards A, like GJK's) is the contact
    // normal. GJK's own is off by its tolerance, and a tilted normal pushes sideways.
    const auto at = [this](int i) -> const btVector3& { return points_[i].point_on_b; };
    btVector3 normal = points_[keep[0]].normal_on_b;
    if (keep.size() >= 3) {
      const btVector3 face = (at(keep[1]) - at(keep[0])).cross(at(keep[2]) - at(keep[0]));
      if (face.length2() >
          1e-6 * (at(keep[1]) - at(keep[0])).length2() * (at(keep[2]) - at(keep[0])).length2()) {
        normal = face.normalized();
        if (normal.dot(points_[keep[0]].normal_on_b) < 0) normal = -normal;
      }
    }
    std::vector<PatchPoint> added;
    for (int k : keep) added.push_back({normal, points_[k].point_on_b, points_[k].depth});
    AddPoints(added, manifold, out);
    return added;
  }

  // Adds `points` to `manifold` through `out`, as a patch is added.
  static void AddPoints(const std::vector<PatchPoint>& points, btPersistentManifold& manifold,
                        btManifoldResult& out) {
    out.setPersistentManifold(&manifold);
    for (const PatchPoint& p : points) out.addContactPoint(p.normal_on_b, p.point_on_b, p.depth);
  }

 private:
  std::vector<PatchPoint> points_;
};

// Child pairs that are apart. A body made of many convex pieces meets every piece of another
// body whose bounding box overlaps one of its own, and most of those pairs are farther apart
// than the contact breaking threshold: GJK finds nothing for them, step after step. A pair
// found apart keeps a separating axis, the gap between the shapes along it (from their
// support points: a lower bound of their distance) and the relative pose it held at. While
// shape 1, seen from shape 0, has moved by less than that gap minus the reach of a contact,
// the pair is still beyond reach and the test, whose outcome (no contact) is known, is
// skipped; when it has moved more (MotionBetween), the gap along the same axis is measured
// again (two support points), and only when that is within reach does the full test run.
// How far shape 1, seen from shape 0, has moved between two of their relative poses X_01:
// a point c + y of it (c the centre of its bounding sphere, |y| <= r) moves by at most
// `distance_mm` = |(R - R0) c + p - p0| + |R - R0|_F r, and the rotation is bounded by
// `turn` = |R - R0|_F (rad, to first order).
struct Motion {
  double distance_mm = 0;
  double turn = 0;
};
// The bounding sphere of a shape in its own frame (mm), found once per shape.
struct BoundingSphere {
  const btCollisionShape* of = nullptr;
  btVector3 centre;
  btScalar radius = 0;

  const BoundingSphere& For(const btCollisionShape& shape) {
    if (of != &shape) {
      shape.getBoundingSphere(centre, radius);
      of = &shape;
    }
    return *this;
  }
};
Motion MotionBetween(const btTransform& X_01_then, const btTransform& X_01_now,
                     const BoundingSphere& sphere1) {
  const btVector3& centre = sphere1.centre;
  const btScalar radius = sphere1.radius;
  const btMatrix3x3 dR = X_01_now.getBasis() - X_01_then.getBasis();
  double frobenius2 = 0;
  for (int r = 0; r < 3; ++r) frobenius2 += dR[r].length2();
  Motion m;
  m.turn = std::sqrt(frobenius2);
  m.distance_mm =
      (dR * centre + X_01_now.getOrigin() - X_01_then.getOrigin()).length() + m.turn * radius;
  return m;
}

class Separation {
 public:
  // True when the shapes at X_W0 and X_W1 are provably more than `reach` mm apart (`sphere1`:
  // shape 1's bounding sphere).
  bool Apart(const btConvexShape& s0, const btTransform& X_W0, const btConvexShape& s1,
             const btTransform& X_W1, const BoundingSphere& sphere1, double reach) {
    slack_ = 0;
    if (!known_) return false;
    const btTransform X_01 = X_W0.inverseTimes(X_W1);
    const double beyond = gap_ - MotionBetween(X_01_, X_01, sphere1).distance_mm - reach;
    if (beyond > 0) {
      slack_ = beyond;
      return true;
    }
    const double gap = Gap(s0, X_W0, s1, X_W1, X_W0.getBasis() * axis0_);
    if (gap > reach) {
      gap_ = gap;
      X_01_ = X_01;
      slack_ = gap - reach;
      return true;
    }
    known_ = false;
    return false;
  }

  // After Apart or Update: how far (mm) the shapes may move relative to each other from their
  // present poses and still be beyond reach; 0 when that is not known.
  double slack() const { return known_ ? slack_ : 0.0; }

  // After a test that found no contact: a separating axis from GJK and the gap along it,
  // kept when it is beyond `reach`. A pair found within reach is measured again only after a
  // few steps, so that pairs that stay close cost a GJK query only now and then.
  void Update(const btConvexShape& s0, const btTransform& X_W0, const btConvexShape& s1,
              const btTransform& X_W1, double reach) {
    known_ = false;
    slack_ = 0;
    if (wait_ > 0) {
      --wait_;
      return;
    }
    btVoronoiSimplexSolver simplex;
    btGjkPairDetector gjk(&s0, &s1, &simplex, nullptr);
    btGjkPairDetector::ClosestPointInput input;
    input.m_transformA = X_W0;
    input.m_transformB = X_W1;
    input.m_maximumDistanceSquared = BT_LARGE_FLOAT;
    btPointCollector closest;
    gjk.getClosestPoints(input, closest, nullptr);
    const btVector3 n = closest.m_normalOnBInWorld;  // from shape 1 towards shape 0
    const bool unit = std::abs(n.length2() - 1) < 1e-6;
    gap_ = closest.m_hasResult && unit ? Gap(s0, X_W0, s1, X_W1, n) : 0;
    if (gap_ > reach) {
      known_ = true;
      slack_ = gap_ - reach;
      axis0_ = n * X_W0.getBasis();
      X_01_ = X_W0.inverseTimes(X_W1);
      backoff_ = 0;
    } else {
      backoff_ = std::min(2 * backoff_ + 1, kMaxBackoffSteps);
      wait_ = backoff_;
    }
  }

  void Forget() { known_ = false; }

 private:
  static constexpr int kMaxBackoffSteps = 15;

  // The gap between the shapes along unit axis n (from shape 1 towards shape 0), margins
  // included: a lower bound of their distance.
  static double Gap(const btConvexShape& s0, const btTransform& X_W0, const btConvexShape& s1,
                    const btTransform& X_W1, const btVector3& n) {
    const btVector3 nearest0 = X_W0(s0.localGetSupportingVertex(-n * X_W0.getBasis()));
    const btVector3 farthest1 = X_W1(s1.localGetSupportingVertex(n * X_W1.getBasis()));
    return n.dot(nearest0) - n.dot(farthest1);
  }

  bool known_ = false;
  double gap_ = 0;
  double slack_ = 0;
  btVector3 axis0_;  // the separating axis in shape 0's frame
  btTransform X_01_;
  int backoff_ = 0;
  int wait_ = 0;
};

}  // namespace

// What a pair of convex pieces made when PatchAlgorithm first tested it, at a world's first
// step: the contact points it added, and the gap it measured when it found none. By the pieces
// (those of the cache's compounds, by address, or boxes, by their size and margin) and the exact
// bits of their poses and of the distance at which a point is kept: the test (GJK, EPA, clipping;
// GJK again for the gap of a pair apart) depends on nothing else, but for the world's dispatch
// settings, which every world leaves at Bullet's defaults. Every settle of a validation run
// starts from the assembled poses, so the pieces of two parts first meet at the same poses in
// every subassembly that holds both; with this they are tested once per run instead of once
// per settle, and the contacts are the same bits. It grows by the pairs of pieces that touch or
// nearly do at the assembled poses (636 for the pendulum scene).
struct ConvexPieceCache::Impl::FirstContacts {
  struct Key {
    // Two poses (a basis and an origin each), two thresholds and two shapes' sizes.
    static constexpr size_t kWords = 2 * 12 + 2 + 2 * 5;
    std::array<std::uintptr_t, 2> pieces;  // 0 for a box
    std::array<std::uint64_t, kWords> bits;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    size_t operator()(const Key& key) const {
      std::uint64_t h = 0;
      const auto mix = [&h](std::uint64_t word) {
        h = (h ^ word) * 0x9e3779b97f4a7c15ull;
        h ^= h >> 29;
      };
      for (std::uintptr_t piece : key.pieces) mix(piece);
      for (std::uint64_t word : key.bits) mix(word);
      return static_cast<size_t>(h);
    }
  };
  struct Made {
    std::vector<PatchPoint> added;
    Separation separation;
  };
  std::unordered_map<Key, Made, KeyHash> made;  // guarded by Impl::mutex
};

ConvexPieceCache::Impl::~Impl() = default;

std::size_t ConvexPieceCache::FirstContactCount() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->first_contacts ? impl_->first_contacts->made.size() : 0;
}

namespace {

class PatchAlgorithm : public btCollisionAlgorithm {
 public:
  struct CreateFunc;
  PatchAlgorithm(const btCollisionAlgorithmConstructionInfo& ci, const CreateFunc& shared)
      : btCollisionAlgorithm(ci), shared_(shared) {
    ASMV_CHECK(ci.m_manifold == nullptr);  // the manifold is this algorithm's own
  }
  ~PatchAlgorithm() override {
    if (manifold_ != nullptr) m_dispatcher->releaseManifold(manifold_);
  }

  void processCollision(const btCollisionObjectWrapper* b0, const btCollisionObjectWrapper* b1,
                        const btDispatcherInfo& info, btManifoldResult* out) override {
    const auto& s0 = *static_cast<const btConvexShape*>(b0->getCollisionShape());
    const auto& s1 = *static_cast<const btConvexShape*>(b1->getCollisionShape());
    // How far apart the shapes may be for the test to make a contact point (GJK's largest
    // distance in btConvexConvexAlgorithm, margins included), with room for rounding.
    const auto reach = [&] {
      constexpr double kRoundingMm = 1e-9;
      return manifold_->getContactBreakingThreshold() + out->m_closestPointDistanceThreshold +
             s0.getMargin() + s1.getMargin() + kRoundingMm;
    };
    reuse_ = {};
    const btTransform X_01 = b0->getWorldTransform().inverseTimes(b1->getWorldTransform());
    std::optional<ConvexPieceCache::Impl::FirstContacts::Key> first;
    if (manifold_ == nullptr) {
      // The manifold is made where Bullet's algorithm (inner_) would make it, at its first
      // test; it is this algorithm's, so that a test that is not run still leaves one.
      manifold_ = m_dispatcher->getNewManifold(b0->getCollisionObject(), b1->getCollisionObject());
      inner_.emplace(manifold_, btCollisionAlgorithmConstructionInfo(m_dispatcher, 0), b0, b1,
                     shared_.depth_solver, 0, 3);
      first = FirstKey(b0, b1, *out);
      if (first && TakeFirst(first, *out)) {
        PatchMade(X_01);
        return;
      }
    }
    if (manifold_->getNumContacts() == 0 &&
        separation_.Apart(s0, b0->getWorldTransform(), s1, b1->getWorldTransform(),
                          sphere1_.For(s1), reach())) {
      return;
    }
    // A patch the pair has barely moved from stands (kPatchReuseMm): its points are only
    // refreshed. One that lost a point to the refresh is recomputed.
    if (patch_points_ > 0 && manifold_->getNumContacts() == patch_points_) {
      const Motion motion = MotionBetween(patch_X_01_, X_01, sphere1_.For(s1));
      if (motion.distance_mm < kPatchReuseMm && motion.turn < kPatchReuseRad) {
        reuse_ = {kPatchReuseMm - motion.distance_mm, kPatchReuseRad - motion.turn};
        // A pair of pieces of a compound has been refreshed already this step: the compound
        // algorithms (CompoundPairAlgorithm; Bullet's against a triangle mesh) refresh every
        // child manifold before they process the child, and a second refresh at the same
        // poses changes nothing.
        const bool refreshed =
            b0->getCollisionShape() != b0->getCollisionObject()->getCollisionShape() ||
            b1->getCollisionShape() != b1->getCollisionObject()->getCollisionShape();
        if (!refreshed) {
          out->setPersistentManifold(manifold_);
          out->refreshContactPoints();
        }
        if (manifold_->getNumContacts() != patch_points_) patch_points_ = 0;
        return;
      }
    }
    PatchResult patch(b0, b1, out->m_closestPointDistanceThreshold);
    inner_->processCollision(b0, b1, info, &patch);
    patch.refreshContactPoints();  // as inner_ does when the manifold is its own
    patch.ClipIfTouching(b0, b1);
    std::vector<PatchPoint> added = patch.Flush(*out);
    if (manifold_->getNumContacts() == 0) {
      separation_.Update(s0, b0->getWorldTransform(), s1, b1->getWorldTransform(), reach());
    } else {
      separation_.Forget();
    }
    PatchMade(X_01);
    if (first) {
      ConvexPieceCache::Impl& c = shared_.cache->impl();
      const std::lock_guard<std::mutex> lock(c.mutex);
      c.first_contacts->made.try_emplace(*first, std::move(added), separation_);
    }
  }
  // Only for Bullet's continuous dispatch, which btDiscreteDynamicsWorld never uses (its CCD
  // sweeps spheres): 1, no impact, before the first test.
  btScalar calculateTimeOfImpact(btCollisionObject* b0, btCollisionObject* b1,
                                 const btDispatcherInfo& info, btManifoldResult* out) override {
    return inner_ ? inner_->calculateTimeOfImpact(b0, b1, info, out) : btScalar(1);
  }

  // What the last processCollision left, as room for motion (shape 1 seen from shape 0, as
  // MotionBetween bounds it over shape 1's bounding sphere) before a call can do more than
  // nothing at all: the pair is known apart while it moves less than apart_mm (shape 1 or
  // shape 0, seen from the other); its patch stands while it moves less than reuse_mm and turns
  // less than reuse_rad, and has kept all its points. Zero when not known.
  double apart_mm() const { return separation_.slack(); }
  double reuse_mm() const { return PatchIntact() ? reuse_.distance_mm : 0.0; }
  double reuse_rad() const { return PatchIntact() ? reuse_.turn : 0.0; }
  // True while the patch holds all the points it was made with (a refresh can drop some).
  bool PatchIntact() const {
    return manifold_ != nullptr && patch_points_ > 0 &&
           manifold_->getNumContacts() == patch_points_;
  }
  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (manifold_ != nullptr) manifolds.push_back(manifold_);
  }

  // What the world's pairs share: the depth solver, the cache of first contacts and whether
  // the world is at its start (before its first step is done).
  struct CreateFunc : btCollisionAlgorithmCreateFunc {
    CreateFunc(btConvexPenetrationDepthSolver* solver, ConvexPieceCache* cache)
        : depth_solver(solver), cache(cache) {}
    btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                   const btCollisionObjectWrapper*,
                                                   const btCollisionObjectWrapper*) override {
      void* memory = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(PatchAlgorithm));
      return new (memory) PatchAlgorithm(ci, *this);
    }
    btConvexPenetrationDepthSolver* depth_solver;
    ConvexPieceCache* cache;  // null: none
    bool at_start = true;
  };

 private:
  using FirstKeyType = ConvexPieceCache::Impl::FirstContacts::Key;

  // The key of this pair's first test in the cache: none without a cache, or after the
  // world's first step (where its bodies are rarely again, in this world or another: the
  // cache would only grow).
  std::optional<FirstKeyType> FirstKey(const btCollisionObjectWrapper* b0,
                                       const btCollisionObjectWrapper* b1,
                                       const btManifoldResult& out) const {
    if (shared_.cache == nullptr || !shared_.at_start) return std::nullopt;
    FirstKeyType key;
    size_t k = 0;
    const auto add = [&key, &k](double v) { key.bits[k++] = std::bit_cast<std::uint64_t>(v); };
    for (const btCollisionObjectWrapper* b : {b0, b1}) {
      const btTransform& X = b->getWorldTransform();
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) add(X.getBasis()[r][c]);
        add(X.getOrigin()[r]);
      }
    }
    add(out.m_closestPointDistanceThreshold);
    add(manifold_->getContactBreakingThreshold());
    const btCollisionShape* shapes[2] = {b0->getCollisionShape(), b1->getCollisionShape()};
    for (int i = 0; i < 2; ++i) {
      if (shapes[i]->getShapeType() == BOX_SHAPE_PROXYTYPE) {
        const auto& box = *static_cast<const btBoxShape*>(shapes[i]);
        const btVector3 half = box.getHalfExtentsWithoutMargin();
        add(half.x()), add(half.y()), add(half.z()), add(box.getMargin());
        add(box.getConvexPolyhedron() != nullptr);
        key.pieces[i] = 0;
      } else {
        for (int j = 0; j < 5; ++j) add(0);
        key.pieces[i] = reinterpret_cast<std::uintptr_t>(shapes[i]);
      }
    }
    ASMV_CHECK(k == FirstKeyType::kWords);
    return key;
  }

  // Adds what the pair made at its first test in another world when the cache holds it
  // (true). Resets `key` when a piece is neither one of the cache's compounds' (whose
  // addresses stay theirs while the cache lives) nor a box: such a test is not kept.
  bool TakeFirst(std::optional<FirstKeyType>& key, btManifoldResult& out) {
    ConvexPieceCache::Impl& c = shared_.cache->impl();
    std::vector<PatchPoint> added;
    {
      const std::lock_guard<std::mutex> lock(c.mutex);
      for (std::uintptr_t piece : key->pieces) {
        if (piece != 0 && !c.pieces.count(reinterpret_cast<const btCollisionShape*>(piece))) {
          key.reset();
          return false;
        }
      }
      if (!c.first_contacts) {
        c.first_contacts = std::make_unique<ConvexPieceCache::Impl::FirstContacts>();
      }
      const auto found = c.first_contacts->made.find(*key);
      if (found == c.first_contacts->made.end()) return false;
      added = found->second.added;
      separation_ = found->second.separation;
    }
    PatchResult::AddPoints(added, *manifold_, out);
    return true;
  }

  // After a test: the patch made at X_01.
  void PatchMade(const btTransform& X_01) {
    patch_points_ = manifold_->getNumContacts();
    patch_X_01_ = X_01;
    if (patch_points_ > 0) reuse_ = {kPatchReuseMm, kPatchReuseRad};
  }

  const CreateFunc& shared_;
  std::optional<btConvexConvexAlgorithm> inner_;  // made with manifold_, at the first test
  btPersistentManifold* manifold_ = nullptr;      // from the first test on
  int patch_points_ = 0;                      // points of the last patch computed
  btTransform patch_X_01_;                    // the relative pose it was computed at
  Separation separation_;
  BoundingSphere sphere1_;  // of shape 1
  Motion reuse_;            // room left for the patch's reuse after the last call
};

// The pairs of shape types that PatchAlgorithm handles.
constexpr std::array<std::pair<int, int>, 3> kPatchShapePairs = {
    std::pair{CONVEX_HULL_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE},
    std::pair{CONVEX_HULL_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE},
    std::pair{BOX_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE}};

// The algorithm for shapes s0 and s1 as a PatchAlgorithm, or null when it is another.
PatchAlgorithm* AsPatch(btCollisionAlgorithm* algorithm, const btCollisionShape& s0,
                        const btCollisionShape& s1) {
  if (!kPolyhedralContacts) return nullptr;
  const std::pair<int, int> types{s0.getShapeType(), s1.getShapeType()};
  const bool patch =
      std::find(kPatchShapePairs.begin(), kPatchShapePairs.end(), types) != kPatchShapePairs.end();
  return patch ? static_cast<PatchAlgorithm*>(algorithm) : nullptr;
}

// A sphere about a body (its frame, mm) that holds the bounding sphere of each of its pieces,
// so that a bound of the motion of its points (MotionBetween) bounds that of every piece's.
struct CoveringSphere {
  const btCollisionShape* of = nullptr;
  BoundingSphere sphere;

  const BoundingSphere& For(const btCollisionShape& shape) {
    if (of == &shape) return sphere;
    of = &shape;
    shape.getBoundingSphere(sphere.centre, sphere.radius);
    sphere.of = &shape;
    if (shape.isCompound()) {
      const auto& compound = static_cast<const btCompoundShape&>(shape);
      for (int i = 0; i < compound.getNumChildShapes(); ++i) {
        btVector3 centre;
        btScalar radius;
        compound.getChildShape(i)->getBoundingSphere(centre, radius);
        const btVector3 centre_B = compound.getChildTransform(i) * centre;
        sphere.radius = std::max(sphere.radius, (centre_B - sphere.centre).length() + radius);
      }
    }
    return sphere;
  }
};

// One side of a pair of bodies: the pieces of a compound (with its tree of piece bounds) or a
// single convex shape.
struct PairSide {
  const btCollisionObjectWrapper* wrap = nullptr;
  const btCompoundShape* compound = nullptr;  // null for a single shape

  int NumPieces() const { return compound ? compound->getNumChildShapes() : 1; }
  const btCollisionShape* Piece(int i) const {
    return compound ? compound->getChildShape(i) : wrap->getCollisionShape();
  }
};

// Contacts between the pieces of two bodies, at least one of them a compound (Bullet's
// compound-compound and compound-convex algorithms replaced). Bullet's walk the trees of piece
// bounds at every step, bound every piece in the world, look each pair up in a hash table and
// drop the pairs whose bounds no longer overlap: for a base plate of 178 pieces under parts of
// dozens, a third of the collision stage. Here the pairs that can touch are listed from the
// trees with the bounds grown by kPieceListMarginMm beyond the reach of a contact, in the
// order Bullet's walk finds them, and the list stands while the bodies have moved less than
// that margin relative to each other (MotionBetween over a sphere holding every piece): a
// pair left out was farther apart than the margin plus the reach, so it cannot make a contact
// before the list is made again. A pair dropped from the list loses its algorithm and manifold.
//
// At every step a listed pair has its manifold refreshed (as Bullet's compound algorithms do)
// and is processed by its own algorithm, except when its PatchAlgorithm's last call left room
// the bodies have not used since: a pair known apart (Separation) while the body pair has
// moved less than the pair's gap beyond reach, a patch that stands (kPatchReuseMm,
// kPatchReuseRad) while it has moved and turned less than the patch's room. The body pair's
// motion is summed from call to call over spheres that hold every piece, so it bounds every
// pair's own motion: a pair is skipped only when its own test would do nothing, and the
// contacts are the same, bit for bit, as when every listed pair is processed.
class CompoundPairAlgorithm : public btCollisionAlgorithm {
 public:
  explicit CompoundPairAlgorithm(const btCollisionAlgorithmConstructionInfo& ci)
      : btCollisionAlgorithm(ci) {}
  ~CompoundPairAlgorithm() override {
    for (PiecePair& p : pairs_) Free(p.algorithm);
  }

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo& info,
                        btManifoldResult* out) override {
    // As Bullet's compound algorithm does, a compound's piece comes first against a single
    // shape, whichever body the pair has first: body 0 here is a compound.
    const bool swapped = !body0->getCollisionShape()->isCompound();
    const btCollisionObjectWrapper* b0 = swapped ? body1 : body0;
    const btCollisionObjectWrapper* b1 = swapped ? body0 : body1;
    const PairSide side0 = Side(b0), side1 = Side(b1);
    const btTransform& X_W0 = b0->getWorldTransform();
    const btTransform& X_W1 = b1->getWorldTransform();
    const btTransform X_01 = X_W0.inverseTimes(X_W1);
    if (listed_) {
      const Motion seen0 = MotionBetween(X_01_last_, X_01, sphere1_.For(*b1->getCollisionShape()));
      const Motion seen1 = MotionBetween(X_01_last_.inverse(), X_01.inverse(),
                                         sphere0_.For(*b0->getCollisionShape()));
      travel_mm_ += std::min(seen0.distance_mm, seen1.distance_mm);
      travel_1_from_0_mm_ += seen0.distance_mm;
      turned_rad_ += seen0.turn;
    }
    X_01_last_ = X_01;
    if (!listed_ || Moved(side0, side1, X_01) >= kPieceListMarginMm) List(side0, side1, X_01);
    const btCollisionObjectWrapper* wrap0 = out->getBody0Wrap();
    const btCollisionObjectWrapper* wrap1 = out->getBody1Wrap();
    for (PiecePair& p : pairs_) {
      if (p.patch != nullptr && travel_mm_ < p.apart_until_mm) continue;  // known apart
      const btCollisionShape* s0 = side0.Piece(p.i);
      const btCollisionShape* s1 = side1.Piece(p.j);
      const btTransform X_W0i =
          side0.compound ? X_W0 * side0.compound->getChildTransform(p.i) : X_W0;
      const btTransform X_W1j =
          side1.compound ? X_W1 * side1.compound->getChildTransform(p.j) : X_W1;
      const btCollisionObjectWrapper piece0(b0, s0, b0->getCollisionObject(), X_W0i, -1, p.i);
      const btCollisionObjectWrapper piece1(b1, s1, b1->getCollisionObject(), X_W1j, -1, p.j);
      const btCollisionObjectWrapper* w0 = side0.compound ? &piece0 : b0;
      const btCollisionObjectWrapper* w1 = side1.compound ? &piece1 : b1;
      // The result's bodies in the pair's order, as the pieces' algorithms and refresh see them.
      out->setBody0Wrap(swapped ? w1 : w0);
      out->setBody1Wrap(swapped ? w0 : w1);
      out->setShapeIdentifiersA(-1, swapped ? p.j : p.i);
      out->setShapeIdentifiersB(-1, swapped ? p.i : p.j);
      if (p.algorithm == nullptr) {
        p.algorithm = m_dispatcher->findAlgorithm(w0, w1, nullptr, BT_CONTACT_POINT_ALGORITHMS);
        p.patch = AsPatch(p.algorithm, *s0, *s1);
      } else {
        manifolds_.resize(0);
        p.algorithm->getAllContactManifolds(manifolds_);
        for (int m = 0; m < manifolds_.size(); ++m) {
          if (manifolds_[m]->getNumContacts() == 0) continue;
          out->setPersistentManifold(manifolds_[m]);
          out->refreshContactPoints();
        }
      }
      // A patch that stands is only refreshed (above).
      if (p.patch != nullptr && p.patch->PatchIntact() && travel_1_from_0_mm_ < p.reuse_until_mm &&
          turned_rad_ < p.reuse_until_rad) {
        continue;
      }
      p.algorithm->processCollision(w0, w1, info, out);
      if (p.patch != nullptr) {
        // Room in this pair's own bounds, counted from here in the body pair's (which hold
        // every piece's); less a rounding allowance, so that a skip never decides otherwise
        // than the pair's own test.
        constexpr double kRoundingMm = 1e-9, kRoundingRad = 1e-12;
        const double apart = p.patch->apart_mm();
        p.apart_until_mm = apart > 0 ? travel_mm_ + apart - kRoundingMm : 0.0;
        p.reuse_until_mm = travel_1_from_0_mm_ + p.patch->reuse_mm() - kRoundingMm;
        p.reuse_until_rad = turned_rad_ + p.patch->reuse_rad() - kRoundingRad;
      }
    }
    out->setBody0Wrap(wrap0);
    out->setBody1Wrap(wrap1);
  }

  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return 1;  // the world's CCD sweeps spheres (btDiscreteDynamicsWorld), never this
  }
  void getAllContactManifolds(btManifoldArray& manifolds) override {
    for (PiecePair& p : pairs_) {
      if (p.algorithm != nullptr) p.algorithm->getAllContactManifolds(manifolds);
    }
  }

  struct CreateFunc : btCollisionAlgorithmCreateFunc {
    btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                   const btCollisionObjectWrapper*,
                                                   const btCollisionObjectWrapper*) override {
      void* memory = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(CompoundPairAlgorithm));
      return new (memory) CompoundPairAlgorithm(ci);
    }
  };

 private:
  struct PiecePair {
    int i = 0;  // piece of body 0
    int j = 0;  // piece of body 1
    btCollisionAlgorithm* algorithm = nullptr;
    PatchAlgorithm* patch = nullptr;  // the same, when it is one
    // While the body pair's travel (travel_mm_, travel_1_from_0_mm_, turned_rad_) stays below
    // these, the pair is known apart, or its patch stands (PatchAlgorithm's slacks).
    double apart_until_mm = 0;
    double reuse_until_mm = 0;
    double reuse_until_rad = 0;
  };

  static PairSide Side(const btCollisionObjectWrapper* wrap) {
    PairSide side;
    side.wrap = wrap;
    if (wrap->getCollisionShape()->isCompound()) {
      side.compound = static_cast<const btCompoundShape*>(wrap->getCollisionShape());
    }
    return side;
  }

  void Free(btCollisionAlgorithm* algorithm) {
    if (algorithm == nullptr) return;
    algorithm->~btCollisionAlgorithm();
    m_dispatcher->freeCollisionAlgorithm(algorithm);
  }

  // How far any point of either body has moved relative to the other since the list was made
  // (mm): the smaller of the bounds over body 1's bounding sphere seen from body 0 and over
  // body 0's seen from body 1.
  double Moved(const PairSide& side0, const PairSide& side1, const btTransform& X_01) {
    const double moved1 =
        MotionBetween(X_01_, X_01, sphere1_.For(*side1.wrap->getCollisionShape())).distance_mm;
    const double moved0 = MotionBetween(X_01_.inverse(), X_01.inverse(),
                                        sphere0_.For(*side0.wrap->getCollisionShape()))
                              .distance_mm;
    return std::min(moved0, moved1);
  }

  // The bounds of a single shape in its own frame (the side of a pair that is not a compound).
  static btDbvtVolume Bounds(const PairSide& side) {
    btVector3 lo, hi;
    side.wrap->getCollisionShape()->getAabb(btTransform::getIdentity(), lo, hi);
    return btDbvtVolume::FromMM(lo, hi);
  }

  // Lists the pairs of pieces whose bounds, body 1's seen from body 0 at X_01, come within the
  // margin and the reach of a contact, keeping the algorithms of pairs listed before.
  void List(const PairSide& side0, const PairSide& side1, const btTransform& X_01) {
    constexpr double kRoundingMm = 1e-9;
    const double grow = kPieceListMarginMm + kContactBreakingMm + kRoundingMm;
    listing_.clear();
    const btDbvt* tree0 = side0.compound ? side0.compound->getDynamicAabbTree() : nullptr;
    const btDbvt* tree1 = side1.compound ? side1.compound->getDynamicAabbTree() : nullptr;
    const btDbvtVolume single0 = Bounds(side0), single1 = Bounds(side1);
    const auto overlap = [&](const btDbvtVolume& a, const btDbvtVolume& b) {
      btVector3 lo, hi;
      btTransformAabb(b.Mins(), b.Maxs(), 0, X_01, lo, hi);
      const btVector3 g(grow, grow, grow);
      return Intersect(a, btDbvtVolume::FromMM(lo - g, hi + g));
    };
    if ((side0.compound && tree0 == nullptr) || (side1.compound && tree1 == nullptr)) {
      // A compound without a tree: every pair of pieces (not made by this world).
      for (int i = 0; i < side0.NumPieces(); ++i) {
        for (int j = 0; j < side1.NumPieces(); ++j) listing_.push_back({i, j, nullptr});
      }
    } else {
      // Both trees walked together; a single shape is a tree of one leaf (null).
      const auto leaf = [](const btDbvtNode* n) { return n == nullptr || n->isleaf(); };
      const auto index = [](const btDbvtNode* n) { return n ? n->dataAsInt : 0; };
      stack_.clear();
      stack_.push_back({tree0 ? tree0->m_root : nullptr, tree1 ? tree1->m_root : nullptr});
      while (!stack_.empty()) {
        const auto [a, b] = stack_.back();
        stack_.pop_back();
        if (!overlap(a ? a->volume : single0, b ? b->volume : single1)) continue;
        // Bullet's order (btCompoundCompoundCollisionAlgorithm): the solver meets the points
        // of the pieces in the order their pairs are first found.
        if (leaf(a) && leaf(b)) {
          listing_.push_back({index(a), index(b), nullptr});
        } else if (!leaf(a) && !leaf(b)) {
          stack_.push_back({a->childs[0], b->childs[0]});
          stack_.push_back({a->childs[1], b->childs[0]});
          stack_.push_back({a->childs[0], b->childs[1]});
          stack_.push_back({a->childs[1], b->childs[1]});
        } else if (!leaf(a)) {
          stack_.push_back({a->childs[0], b});
          stack_.push_back({a->childs[1], b});
        } else {
          stack_.push_back({a, b->childs[0]});
          stack_.push_back({a, b->childs[1]});
        }
      }
    }
    // Keep the state of pairs listed again (found through both lists in the order of their
    // piece indices), free the algorithms of pairs left out.
    const auto order = [](std::vector<int>& positions, const std::vector<PiecePair>& pieces) {
      positions.resize(pieces.size());
      for (size_t k = 0; k < pieces.size(); ++k) positions[k] = static_cast<int>(k);
      std::sort(positions.begin(), positions.end(), [&pieces](int p, int q) {
        return std::pair(pieces[p].i, pieces[p].j) < std::pair(pieces[q].i, pieces[q].j);
      });
    };
    order(old_order_, pairs_);
    order(new_order_, listing_);
    size_t k = 0;
    for (int n : new_order_) {
      PiecePair& p = listing_[n];
      const auto before = [&](int o) {
        return std::pair(pairs_[o].i, pairs_[o].j) < std::pair(p.i, p.j);
      };
      while (k < old_order_.size() && before(old_order_[k])) {
        Free(pairs_[old_order_[k++]].algorithm);
      }
      if (k < old_order_.size() && pairs_[old_order_[k]].i == p.i &&
          pairs_[old_order_[k]].j == p.j) {
        p = pairs_[old_order_[k++]];
      }
    }
    while (k < old_order_.size()) Free(pairs_[old_order_[k++]].algorithm);
    pairs_.swap(listing_);
    X_01_ = X_01;
    listed_ = true;
  }

  bool listed_ = false;
  btTransform X_01_;       // body 1 seen from body 0 when the list was made
  btTransform X_01_last_;  // and at the last call
  // Sums over calls of the bounds of the bodies' relative motion from call to call: of the
  // points of either body seen from the other (the smaller), of body 1's seen from body 0
  // (mm), and of the turn (rad). A pair's own motion over any span of calls is below the
  // difference of a sum's values.
  double travel_mm_ = 0;
  double travel_1_from_0_mm_ = 0;
  double turned_rad_ = 0;
  std::vector<PiecePair> pairs_;    // the listed pairs, in the order the trees' walk found them
  std::vector<PiecePair> listing_;  // reused by List, as are the next two
  std::vector<int> old_order_, new_order_;
  std::vector<std::pair<const btDbvtNode*, const btDbvtNode*>> stack_;  // reused by List
  btManifoldArray manifolds_;
  CoveringSphere sphere0_, sphere1_;
};

// Gives every contact manifold the same breaking threshold (Bullet's is relative to the
// shapes' sizes), and skips the pairs of bodies whose contacts are turned off. Bullet asks
// needsCollision of every overlapping pair at every step, and of every candidate of a
// continuous (CCD) sweep, so a pair left out here neither touches nor is swept against.
class Dispatcher : public btCollisionDispatcher {
 public:
  using btCollisionDispatcher::btCollisionDispatcher;
  btPersistentManifold* getNewManifold(const btCollisionObject* b0,
                                       const btCollisionObject* b1) override {
    btPersistentManifold* manifold = btCollisionDispatcher::getNewManifold(b0, b1);
    manifold->setContactBreakingThreshold(kContactBreakingMm);
    return manifold;
  }
  bool needsCollision(const btCollisionObject* b0, const btCollisionObject* b1) override {
    if (!disabled.empty() && disabled.count(PairOf(b0->getUserIndex(), b1->getUserIndex()))) {
      return false;
    }
    return btCollisionDispatcher::needsCollision(b0, b1);
  }

  static std::pair<int, int> PairOf(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

  // Body id pairs (lower first) whose contacts are off.
  std::set<std::pair<int, int>> disabled;
};

// Bullet's scalar solver rows (btSequentialImpulseConstraintSolver.cpp, the ones it uses in
// double precision), for the solver below to run without an indirect call per row and
// iteration: the same operations in the same order, so the same bits, but for the bodies'
// linear and angular factors, which are left out: they are 1 in this world (no axis is locked;
// the solver checks), and a product with 1 changes no bit. Each applies the change
// of impulse that row `c` needs between bodies `a` and `b`, within the row's limits (the lower
// one only for a contact's normal, kUpperLimit false), and returns it as a change of velocity
// (mm/s or rad/s). kPush: the split impulse's row, the push that removes the contact's
// penetration (its own velocities, none when there is no penetration to remove).
template <bool kPush, bool kUpperLimit>
btScalar SolveRow(btSolverBody& a, btSolverBody& b, const btSolverConstraint& c) {
  btSimdScalar& applied = kPush ? c.m_appliedPushImpulse : c.m_appliedImpulse;
  const btScalar rhs = kPush ? c.m_rhsPenetration : c.m_rhs;
  btScalar delta = 0;
  if (!kPush || rhs) {
    delta = rhs - btScalar(applied) * c.m_cfm;
    const auto along = [&c](btSolverBody& body, const btVector3& normal,
                            const btVector3& relpos_cross_normal) {
      return normal.dot(kPush ? body.internalGetPushVelocity()
                              : body.internalGetDeltaLinearVelocity()) +
             relpos_cross_normal.dot(kPush ? body.internalGetTurnVelocity()
                                           : body.internalGetDeltaAngularVelocity());
    };
    const btScalar v1 = along(a, c.m_contactNormal1, c.m_relpos1CrossNormal);
    const btScalar v2 = along(b, c.m_contactNormal2, c.m_relpos2CrossNormal);
    delta -= v1 * c.m_jacDiagABInv;
    delta -= v2 * c.m_jacDiagABInv;
    const btScalar sum = btScalar(applied) + delta;
    if (sum < c.m_lowerLimit) {
      delta = c.m_lowerLimit - applied;
      applied = c.m_lowerLimit;
    } else if (kUpperLimit && sum > c.m_upperLimit) {
      delta = c.m_upperLimit - applied;
      applied = c.m_upperLimit;
    } else {
      applied = sum;
    }
    const auto apply = [delta](btSolverBody& body, const btVector3& normal,
                               const btVector3& angular) {
      if (body.m_originalBody == nullptr) return;  // a static body, as Bullet's rows
      btVector3& linear =
          kPush ? body.internalGetPushVelocity() : body.internalGetDeltaLinearVelocity();
      btVector3& turn =
          kPush ? body.internalGetTurnVelocity() : body.internalGetDeltaAngularVelocity();
      linear += normal * body.internalGetInvMass() * delta;
      turn += angular * delta;
    };
    apply(a, c.m_contactNormal1, c.m_angularComponentA);
    apply(b, c.m_contactNormal2, c.m_angularComponentB);
  }
  return delta * (1. / c.m_jacDiagABInv);
}

// The solver over merged patches. A pair of bodies made of many convex pieces touches at a
// patch per pair of pieces, up to four points each: the pendulum's largest subassemblies
// hold about 2,000 points in one island, and the solver's cost grows with them. What holds
// one body on another is the hull of all those points, which a few of them span as well.
// Before each solve the points of every body pair with more than one manifold are grouped
// by their normal (within kMergeNormalRad), and a group of more than four is reduced to four
// as one patch is (ChoosePatch: spanning the group, held while they still span it); the
// solver gets those in a manifold of its own per group, the pair's other points not at all.
// The impulses it finds are written back to the points they came from (Bullet starts the
// next step from them), and the points left out start from none when they are chosen.
class MergingSolver : public btSequentialImpulseConstraintSolver {
 public:
  btScalar solveGroup(btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds,
                      int num_manifolds, btTypedConstraint** constraints, int num_constraints,
                      const btContactSolverInfo& info, btIDebugDraw* debug,
                      btDispatcher* dispatcher) override {
    Merge(manifolds, num_manifolds);
    const btScalar residual = btSequentialImpulseConstraintSolver::solveGroup(
        bodies, num_bodies, solved_.data(), static_cast<int>(solved_.size()), constraints,
        num_constraints, info, debug, dispatcher);
    for (const auto& [source, copy] : copies_) {
      source->m_appliedImpulse = copy->m_appliedImpulse;
      source->m_appliedImpulseLateral1 = copy->m_appliedImpulseLateral1;
      source->m_appliedImpulseLateral2 = copy->m_appliedImpulseLateral2;
    }
    for (btManifoldPoint* left_out : left_out_) {
      left_out->m_appliedImpulse = 0;
      left_out->m_appliedImpulseLateral1 = 0;
      left_out->m_appliedImpulseLateral2 = 0;
    }
    return residual;
  }

  // Bullet's split impulse iterations (solveGroupCacheFriendlySplitImpulseIterations), its
  // rows inlined (SolveRow<true, false>).
  void solveGroupCacheFriendlySplitImpulseIterations(
      btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds,
      int num_manifolds, btTypedConstraint** constraints, int num_constraints,
      const btContactSolverInfo& info, btIDebugDraw* debug) override {
    if (!inline_rows_) {
      btSequentialImpulseConstraintSolver::solveGroupCacheFriendlySplitImpulseIterations(
          bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug);
      return;
    }
    if (!info.m_splitImpulse) return;
    const int num_contacts = m_tmpSolverContactConstraintPool.size();
    for (int iteration = 0; iteration < info.m_numIterations; ++iteration) {
      btScalar residual = 0;
      for (int j = 0; j < num_contacts; ++j) {
        const btSolverConstraint& c = m_tmpSolverContactConstraintPool[m_orderTmpConstraintPool[j]];
        const btScalar r = SolveRow<true, false>(m_tmpSolverBodyPool[c.m_solverBodyIdA],
                                                 m_tmpSolverBodyPool[c.m_solverBodyIdB], c);
        residual = btMax(residual, r * r);
      }
      if (residual <= info.m_leastSquaresResidualThreshold) break;
    }
  }

  // One of Bullet's iterations (solveSingleIteration: joints, contacts, then friction within
  // the contacts' impulses), its rows inlined (SolveRow). Orders Bullet shuffles or interleaves
  // are left to Bullet.
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                btPersistentManifold** manifolds, int num_manifolds,
                                btTypedConstraint** constraints, int num_constraints,
                                const btContactSolverInfo& info, btIDebugDraw* debug) override {
    if (!inline_rows_ ||
        (info.m_solverMode &
         (SOLVER_RANDMIZE_ORDER | SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS))) {
      return btSequentialImpulseConstraintSolver::solveSingleIteration(
          iteration, bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints,
          info, debug);
    }
    btScalar residual = 0;
    const auto solve = [&](auto row, const btSolverConstraint& c) {
      const btScalar r =
          row(m_tmpSolverBodyPool[c.m_solverBodyIdA], m_tmpSolverBodyPool[c.m_solverBodyIdB], c);
      residual = btMax(residual, r * r);
    };
    for (int j = 0; j < m_tmpSolverNonContactConstraintPool.size(); ++j) {
      const btSolverConstraint& c =
          m_tmpSolverNonContactConstraintPool[m_orderNonContactConstraintPool[j]];
      if (iteration < c.m_overrideNumSolverIterations) solve(SolveRow<false, true>, c);
    }
    if (iteration >= info.m_numIterations) return residual;
    for (int j = 0; j < num_constraints; ++j) {
      if (!constraints[j]->isEnabled()) continue;
      const int a = getOrInitSolverBody(constraints[j]->getRigidBodyA(), info.m_timeStep);
      const int b = getOrInitSolverBody(constraints[j]->getRigidBodyB(), info.m_timeStep);
      constraints[j]->solveConstraintObsolete(m_tmpSolverBodyPool[a], m_tmpSolverBodyPool[b],
                                              info.m_timeStep);
    }
    for (int j = 0; j < m_tmpSolverContactConstraintPool.size(); ++j) {
      solve(SolveRow<false, false>, m_tmpSolverContactConstraintPool[m_orderTmpConstraintPool[j]]);
    }
    const auto within_friction = [&](btSolverConstraint& c, btScalar normal_impulse) {
      if (!(normal_impulse > btScalar(0))) return;
      c.m_lowerLimit = -(c.m_friction * normal_impulse);
      c.m_upperLimit = c.m_friction * normal_impulse;
      solve(SolveRow<false, true>, c);
    };
    for (int j = 0; j < m_tmpSolverContactFrictionConstraintPool.size(); ++j) {
      btSolverConstraint& c =
          m_tmpSolverContactFrictionConstraintPool[m_orderFrictionConstraintPool[j]];
      within_friction(c, m_tmpSolverContactConstraintPool[c.m_frictionIndex].m_appliedImpulse);
    }
    for (int j = 0; j < m_tmpSolverContactRollingFrictionConstraintPool.size(); ++j) {
      btSolverConstraint& c = m_tmpSolverContactRollingFrictionConstraintPool[j];
      const btScalar normal_impulse =
          m_tmpSolverContactConstraintPool[c.m_frictionIndex].m_appliedImpulse;
      if (!(normal_impulse > btScalar(0))) continue;
      btScalar magnitude = c.m_friction * normal_impulse;
      if (magnitude > c.m_friction) magnitude = c.m_friction;
      c.m_lowerLimit = -magnitude;
      c.m_upperLimit = magnitude;
      solve(SolveRow<false, true>, c);
    }
    return residual;
  }

  // Forgets the points held for body pairs that no longer touch (no point of theirs within
  // the contact processing threshold in any of `dispatcher`'s manifolds), after a step.
  void ForgetApart(const btCollisionDispatcher& dispatcher) {
    if (held_.empty()) return;
    std::vector<std::pair<int, int>>& touching = touching_;
    touching.clear();
    for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
      const btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(i);
      const std::pair<int, int> pair{m->getBody0()->getUserIndex(), m->getBody1()->getUserIndex()};
      // A body pair's manifolds are mostly next to each other: one found touching is not
      // looked up again for the next.
      if (!touching.empty() && touching.back() == pair) continue;
      if (!held_.count(pair)) continue;
      for (int k = 0; k < m->getNumContacts(); ++k) {
        if (m->getContactPoint(k).getDistance() <= m->getContactProcessingThreshold()) {
          touching.push_back(pair);
          break;
        }
      }
    }
    std::sort(touching.begin(), touching.end());
    for (auto it = held_.begin(); it != held_.end();) {
      it = std::binary_search(touching.begin(), touching.end(), it->first) ? std::next(it)
                                                                           : held_.erase(it);
    }
  }

 private:
  // Bullet's setup of a solve (its bodies and rows), then whether SolveRow may solve its rows:
  // when Bullet solves them with the scalar functions SolveRow copies (always in double
  // precision; SIMD rows are single precision only) and no body has an axis locked.
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies,
                                        btPersistentManifold** manifolds, int num_manifolds,
                                        btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info,
                                        btIDebugDraw* debug) override {
    const btScalar result = btSequentialImpulseConstraintSolver::solveGroupCacheFriendlySetup(
        bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug);
    inline_rows_ =
        m_resolveSingleConstraintRowGeneric == getScalarConstraintRowSolverGeneric() &&
        m_resolveSingleConstraintRowLowerLimit == getScalarConstraintRowSolverLowerLimit();
    const btVector3 one(1, 1, 1);
    for (int i = 0; i < m_tmpSolverBodyPool.size() && inline_rows_; ++i) {
      const btSolverBody& b = m_tmpSolverBodyPool[i];
      inline_rows_ =
          b.m_originalBody == nullptr || (b.m_linearFactor == one && b.m_angularFactor == one);
    }
    return result;
  }

  // A point a merged patch keeps, on body 1 (its Bullet frame, mm; the normal as a unit
  // vector in that frame).
  struct Kept {
    btVector3 p_B;
    btVector3 n_B;
  };

  // Fills solved_ with the manifolds the solver gets for `manifolds`.
  void Merge(btPersistentManifold** manifolds, int num_manifolds) {
    solved_.clear();
    copies_.clear();
    left_out_.clear();
    // Manifolds by body pair, the pairs in the order they first appear (an island has few
    // body pairs: a linear search).
    size_t num_pairs = 0;
    for (int i = 0; i < num_manifolds; ++i) {
      btPersistentManifold* m = manifolds[i];
      size_t p = 0;
      while (p < num_pairs && (pairs_[p][0]->getBody0() != m->getBody0() ||
                               pairs_[p][0]->getBody1() != m->getBody1())) {
        ++p;
      }
      if (p == num_pairs) {
        if (num_pairs == pairs_.size()) pairs_.emplace_back();
        pairs_[num_pairs++].clear();
      }
      pairs_[p].push_back(m);
    }
    size_t used = 0;
    for (size_t p = 0; p < num_pairs; ++p) {
      const std::vector<btPersistentManifold*>& pair = pairs_[p];
      if (pair.size() == 1 || !MergePair(pair, used)) {
        solved_.insert(solved_.end(), pair.begin(), pair.end());
      }
    }
  }

  // Adds the merged patches of one body pair's manifolds to solved_, from pool_[used] on;
  // false, adding nothing, when no group of points has more than four.
  bool MergePair(const std::vector<btPersistentManifold*>& pair, size_t& used) {
    const btCollisionObject* body0 = pair[0]->getBody0();
    const btCollisionObject* body1 = pair[0]->getBody1();
    const std::pair<int, int> key{body0->getUserIndex(), body1->getUserIndex()};
    // No group can have more than four points when the pair has no more in all.
    size_t num_points = 0;
    for (const btPersistentManifold* m : pair) num_points += m->getNumContacts();
    if (num_points <= kMergedPatchPoints) {
      held_.erase(key);
      return false;
    }
    // The points the solver would use (Bullet's condition), grouped by normal.
    std::vector<btManifoldPoint*>& sources = sources_;
    sources.clear();
    size_t num_groups = 0;  // groups_[0, num_groups) and group_points_ alike are in use
    bool reduce = false;
    for (btPersistentManifold* m : pair) {
      for (int k = 0; k < m->getNumContacts(); ++k) {
        btManifoldPoint& cp = m->getContactPoint(k);
        if (cp.getDistance() > m->getContactProcessingThreshold()) continue;
        const int i = static_cast<int>(sources.size());
        sources.push_back(&cp);
        size_t g = 0;
        while (g < num_groups && group_points_[g][0].normal_on_b.dot(cp.m_normalWorldOnB) <
                                     std::cos(kMergeNormalRad)) {
          ++g;
        }
        if (g == num_groups) {
          if (num_groups == groups_.size()) {
            groups_.emplace_back();
            group_points_.emplace_back();
          }
          groups_[g].clear();
          group_points_[g].clear();
          ++num_groups;
        }
        groups_[g].push_back(i);
        group_points_[g].push_back(
            {cp.m_normalWorldOnB, cp.getPositionWorldOnB(), cp.getDistance()});
        reduce = reduce || groups_[g].size() > kMergedPatchPoints;
      }
    }
    if (!reduce) {
      held_.erase(key);
      return false;
    }
    const btTransform& X_WB = body1->getWorldTransform();
    const double reach2 =
        pair[0]->getContactBreakingThreshold() * pair[0]->getContactBreakingThreshold();
    // The points held last step (before_), and this step's in their place.
    std::vector<Kept>& kept = held_[key];
    std::vector<Kept>& before = before_;
    before.swap(kept);
    kept.clear();
    std::vector<char>& chosen = chosen_;
    chosen.assign(sources.size(), 0);
    std::vector<int>& keep = keep_;
    for (size_t g = 0; g < num_groups; ++g) {
      const std::vector<PatchPoint>& points = group_points_[g];
      keep.clear();
      if (points.size() <= kMergedPatchPoints) {
        for (int k = 0; k < static_cast<int>(points.size()); ++k) keep.push_back(k);
      } else {
        std::vector<btVector3>& held_W = held_W_;
        held_W.clear();
        for (const Kept& p : before) {
          if ((X_WB.getBasis() * p.n_B).dot(points[0].normal_on_b) >= std::cos(kMergeNormalRad)) {
            held_W.push_back(X_WB(p.p_B));
          }
        }
        keep = ChoosePatch(points, held_W, reach2);
      }
      if (used == pool_.size()) pool_.push_back(std::make_unique<btPersistentManifold>());
      btPersistentManifold& merged = *pool_[used++];
      merged.clearManifold();
      merged.setBodies(body0, body1);
      merged.setContactBreakingThreshold(pair[0]->getContactBreakingThreshold());
      merged.setContactProcessingThreshold(pair[0]->getContactProcessingThreshold());
      for (int k : keep) {
        btManifoldPoint* source = sources[groups_[g][k]];
        chosen[groups_[g][k]] = 1;
        const int slot = merged.addManifoldPoint(*source, /*isPredictive=*/true);
        copies_.emplace_back(source, &merged.getContactPoint(slot));
        kept.push_back({X_WB.invXform(points[k].point_on_b),
                        X_WB.getBasis().transpose() * points[k].normal_on_b});
      }
      solved_.push_back(&merged);
    }
    for (size_t i = 0; i < sources.size(); ++i) {
      if (!chosen[i]) left_out_.push_back(sources[i]);
    }
    return true;
  }

  // Lists reused from call to call: manifolds by body pair, and one pair's points the solver
  // would use, their groups (indices into sources_) and the groups' points.
  std::vector<std::vector<btPersistentManifold*>> pairs_;
  std::vector<btManifoldPoint*> sources_;
  std::vector<std::vector<int>> groups_;
  std::vector<std::vector<PatchPoint>> group_points_;
  std::vector<btPersistentManifold*> solved_;                          // what the solver gets
  std::vector<std::unique_ptr<btPersistentManifold>> pool_;            // merged patches, reused
  std::vector<std::pair<btManifoldPoint*, btManifoldPoint*>> copies_;  // source, merged
  std::vector<btManifoldPoint*> left_out_;
  bool inline_rows_ = false;  // for this solve (solveGroupCacheFriendlySetup)
  // Scratch of MergePair and ForgetApart, kept for its capacity.
  std::vector<Kept> before_;
  std::vector<char> chosen_;
  std::vector<int> keep_;
  std::vector<btVector3> held_W_;
  std::vector<std::pair<int, int>> touching_;
  std::map<std::pair<int, int>, std::vector<Kept>> held_;  // by body ids (body 0, body 1)
};

// The collision configuration's pool of algorithms must hold PatchAlgorithm, which is larger
// than Bullet's own (the dispatcher's pool does not check the size it hands out). Its pools
// of manifolds and algorithms hold kCollisionPoolSize each; Bullet takes more from the heap
// when they run out, so the size only trades a world's start against allocations. Bullet's
// 4096 (6.4 MB of manifolds, written through when the world is made) cost about 0.7 ms for
// each of the pendulum's 61 settles: 2.2% of a `validate --all` run's CPU, about 4% of its
// settles'. Its largest world holds 636 manifolds at most.
constexpr int kCollisionPoolSize = 1024;
btDefaultCollisionConstructionInfo CollisionConfigurationInfo() {
  btDefaultCollisionConstructionInfo info;
  info.m_customCollisionAlgorithmMaxElementSize =
      std::max(sizeof(PatchAlgorithm), sizeof(CompoundPairAlgorithm));
  info.m_defaultMaxPersistentManifoldPoolSize = kCollisionPoolSize;
  info.m_defaultMaxCollisionAlgorithmPoolSize = kCollisionPoolSize;
  return info;
}

struct Body {
  std::string name;
  RigidBodyKind kind = RigidBodyKind::kStatic;
  double mass_kg = 0;
  // Bullet's frame B of the body in the body's own frame P (centre of mass and principal
  // axes for dynamic bodies, identity otherwise).
  Eigen::Isometry3d X_PB = Eigen::Isometry3d::Identity();
  std::shared_ptr<Compound> compound;  // dynamic and kinematic bodies; read only, maybe shared
  std::unique_ptr<btCollisionShape> static_shape;  // static bodies
  std::unique_ptr<btTriangleMesh> mesh;            // static meshes
  std::unique_ptr<btDefaultMotionState> motion;    // kinematic bodies
  std::unique_ptr<btRigidBody> rigid;
};

struct GraspConstraint {
  std::unique_ptr<btFixedConstraint> constraint;  // null once released
};

}  // namespace

const char* DivergenceKindName(DivergenceKind kind) {
  switch (kind) {
    case DivergenceKind::kNonFinite:
      return "non-finite state";
    case DivergenceKind::kLeftWorkspace:
      return "left the workspace";
    case DivergenceKind::kEnergyGrowth:
      return "energy growth";
  }
  return "?";
}

struct DynamicsWorld::Impl {
  DynamicsSettings settings;
  btGjkEpaPenetrationDepthSolver depth_solver;
  PatchAlgorithm::CreateFunc patch_algorithm{&depth_solver, settings.piece_cache.get()};
  CompoundPairAlgorithm::CreateFunc compound_pair_algorithm;
  btDefaultCollisionConfiguration configuration{CollisionConfigurationInfo()};
  Dispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  MergingSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  std::vector<Body> bodies;
  std::vector<GraspConstraint> grasps;
  std::int64_t steps = 0;

  explicit Impl(const DynamicsSettings& s) : settings(s) {
    if (kPolyhedralContacts) {
      for (const auto& [a, b] : kPatchShapePairs) {
        dispatcher.registerCollisionCreateFunc(a, b, &patch_algorithm);
      }
    }
    for (const auto& [a, b] : {std::pair{COMPOUND_SHAPE_PROXYTYPE, COMPOUND_SHAPE_PROXYTYPE},
                               std::pair{COMPOUND_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE},
                               std::pair{BOX_SHAPE_PROXYTYPE, COMPOUND_SHAPE_PROXYTYPE}}) {
      dispatcher.registerCollisionCreateFunc(a, b, &compound_pair_algorithm);
    }
    world.setGravity(ToBtMm(settings.gravity_m_s2));
    btContactSolverInfo& info = world.getSolverInfo();
    info.m_numIterations = kSolverIterations;
    info.m_solverMode |= kSolverModeFlags;
    info.m_linearSlop = kLinearSlopMm;
    info.m_splitImpulse = kSplitImpulse;
    info.m_splitImpulsePenetrationThreshold = kSplitImpulsePenetrationThresholdMm;
    info.m_erp2 = kSplitImpulseErp;
    info.m_restitution = 0;
    info.m_leastSquaresResidualThreshold = kSolverResidualMm2PerS2;
    world.getDispatchInfo().m_deterministicOverlappingPairs = kDeterministicOverlappingPairs;
  }

  ~Impl() {
    for (GraspConstraint& g : grasps) {
      if (g.constraint) world.removeConstraint(g.constraint.get());
    }
    for (Body& b : bodies) world.removeRigidBody(b.rigid.get());
  }

  Body& body(RigidBodyId id) {
    ASMV_CHECK(id >= 0 && id < static_cast<int>(bodies.size()));
    return bodies[id];
  }
  const Body& body(RigidBodyId id) const {
    ASMV_CHECK(id >= 0 && id < static_cast<int>(bodies.size()));
    return bodies[id];
  }

  RigidBodyId Add(Body b) {
    const RigidBodyId id = static_cast<RigidBodyId>(bodies.size());
    b.rigid->setUserIndex(id);
    if (b.kind == RigidBodyKind::kDynamic && !settings.allow_sleeping) {
      b.rigid->setActivationState(DISABLE_DEACTIVATION);
    }
    if (b.kind == RigidBodyKind::kKinematic && b.compound->children.empty()) {
      // A frame without shapes: its filter mask matches no body, so it never pairs.
      world.addRigidBody(b.rigid.get(), btBroadphaseProxy::StaticFilter, 0);
    } else {
      world.addRigidBody(b.rigid.get());
    }
    bodies.push_back(std::move(b));
    return id;
  }

  // A body that has rested for kSleepTime_s is given a deactivation timer past Bullet's
  // global one, so Bullet lets its island fall asleep at the next step.
  void UpdateSleeping() {
    if (!settings.allow_sleeping) return;
    for (Body& b : bodies) {
      if (b.kind != RigidBodyKind::kDynamic) continue;
      btRigidBody& r = *b.rigid;
      if (r.getActivationState() == ACTIVE_TAG && r.getDeactivationTime() >= kSleepTime_s) {
        r.setDeactivationTime(std::max<double>(r.getDeactivationTime(), 2 * gDeactivationTime));
      }
    }
  }
};

DynamicsWorld::DynamicsWorld(const DynamicsSettings& settings) {
  if (!(settings.time_step_s > 0) || !std::isfinite(settings.time_step_s)) {
    throw Error("dynamics settings: time step must be positive, got " +
                Shortest(settings.time_step_s) + " s");
  }
  if (!settings.gravity_m_s2.allFinite()) throw Error("dynamics settings: non-finite gravity");
  impl_ = std::make_unique<Impl>(settings);
}

DynamicsWorld::~DynamicsWorld() = default;

RigidBodyId DynamicsWorld::AddStaticBody(const StaticBodySpec& spec) {
  const std::string what = Named("static body", spec.name);
  CheckFriction(spec.friction, what);
  Body b;
  b.name = spec.name;
  b.kind = RigidBodyKind::kStatic;
  if (!spec.box_size_m.isZero()) {
    const Eigen::Vector3d& size = spec.box_size_m;
    if (!AllPositive({size.x(), size.y(), size.z()}))
      throw Error(what + ": box size must be positive");
    b.static_shape = MakeBox(0.5 * spec.box_size_m);
  } else {
    const parts::TriangleMesh& mesh = spec.mesh_T;
    if (mesh.triangles.empty()) throw Error(what + ": mesh has no triangles");
    for (const Eigen::Vector3d& v : mesh.vertices) {
      if (!v.allFinite()) throw Error(what + ": non-finite coordinate");
    }
    b.mesh = std::make_unique<btTriangleMesh>();
    const int n = static_cast<int>(mesh.vertices.size());
    for (const Eigen::Vector3i& t : mesh.triangles) {
      if (t.minCoeff() < 0 || t.maxCoeff() >= n) {
        throw Error(what + ": triangle index out of range");
      }
      b.mesh->addTriangle(ToBtMm(mesh.vertices[t[0]]), ToBtMm(mesh.vertices[t[1]]),
                          ToBtMm(mesh.vertices[t[2]]), false);
    }
    auto shape = std::make_unique<btBvhTriangleMeshShape>(b.mesh.get(), true);
    shape->setMargin(0);  // the convex side brings its margin; the surface stays in place
    b.static_shape = std::move(shape);
  }
  btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, b.static_shape.get());
  info.m_startWorldTransform = ToBtMm(spec.X_WT);
  b.rigid = std::make_unique<btRigidBody>(info);
  ConfigureBody(*b.rigid, spec.friction, 0);
  return impl_->Add(std::move(b));
}

RigidBodyId DynamicsWorld::AddDynamicBody(const DynamicBodySpec& spec) {
  const std::string what = Named("dynamic body", spec.name);
  CheckFriction(spec.friction, what);
  const parts::MassProperties& m = spec.mass;
  if (!(m.mass_kg > 0) || !std::isfinite(m.mass_kg)) {
    throw Error(what + ": mass must be positive, got " + Shortest(m.mass_kg) + " kg");
  }
  if (!m.I_Cm_P.allFinite() || !m.p_PCm.allFinite() ||
      (m.I_Cm_P - m.I_Cm_P.transpose()).norm() > 1e-9 * m.I_Cm_P.norm()) {
    throw Error(what + ": inertia must be a finite symmetric matrix");
  }
  // Principal axes: I_Cm_P = R_PB diag(I) R_PB^T, with R_PB a proper rotation.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(m.I_Cm_P);
  const Eigen::Vector3d principal = eigen.eigenvalues();
  if (eigen.info() != Eigen::Success || !(principal.minCoeff() > 0)) {
    throw Error(what + ": inertia must be positive definite (smallest principal moment " +
                Significant(principal.minCoeff(), 6) + " kg m^2)");
  }
  Eigen::Matrix3d R_PB = eigen.eigenvectors();
  if (R_PB.determinant() < 0) R_PB.col(2) = -R_PB.col(2);
  Body b;
  b.name = spec.name;
  b.kind = RigidBodyKind::kDynamic;
  b.mass_kg = m.mass_kg;
  b.X_PB.linear() = R_PB;
  b.X_PB.translation() = m.p_PCm;
  b.compound =
      SharedCompound(spec.shapes_P, b.X_PB.inverse(), what, impl_->settings.piece_cache.get());
  const btVector3 inertia_kg_mm2(principal.x() * kMmPerM * kMmPerM,
                                 principal.y() * kMmPerM * kMmPerM,
                                 principal.z() * kMmPerM * kMmPerM);
  btRigidBody::btRigidBodyConstructionInfo info(m.mass_kg, nullptr, b.compound->shape.get(),
                                                inertia_kg_mm2);
  info.m_startWorldTransform = ToBtMm(spec.X_WP * b.X_PB);
  b.rigid = std::make_unique<btRigidBody>(info);
  ConfigureBody(*b.rigid, spec.friction, b.compound->min_half_size_mm);
  return impl_->Add(std::move(b));
}

RigidBodyId DynamicsWorld::AddKinematicBody(const std::string& name,
                                            const std::vector<parts::CollisionShape>& shapes_L,
                                            const Eigen::Isometry3d& X_WL, double friction) {
  const std::string what = Named("kinematic body", name);
  CheckFriction(friction, what);
  Body b;
  b.name = name;
  b.kind = RigidBodyKind::kKinematic;
  b.compound = shapes_L.empty() ? std::make_shared<Compound>()
                                : SharedCompound(shapes_L, Eigen::Isometry3d::Identity(), what,
                                                 impl_->settings.piece_cache.get());
  b.motion = std::make_unique<btDefaultMotionState>(ToBtMm(X_WL));
  btRigidBody::btRigidBodyConstructionInfo info(0, b.motion.get(), b.compound->shape.get());
  b.rigid = std::make_unique<btRigidBody>(info);
  b.rigid->setCollisionFlags(b.rigid->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  b.rigid->setActivationState(DISABLE_DEACTIVATION);
  ConfigureBody(*b.rigid, friction, 0);
  return impl_->Add(std::move(b));
}

void DynamicsWorld::SetKinematicPose(RigidBodyId id, const Eigen::Isometry3d& X_WL) {
  Body& b = impl_->body(id);
  ASMV_CHECK(b.kind == RigidBodyKind::kKinematic);
  // Bullet reads the motion state at the start of the next step and moves the body there,
  // with the velocity that covers the difference in one step.
  b.motion->setWorldTransform(ToBtMm(X_WL));
}

void DynamicsWorld::SetPose(RigidBodyId id, const Eigen::Isometry3d& X_WP) {
  Body& b = impl_->body(id);
  ASMV_CHECK(b.kind != RigidBodyKind::kStatic);
  const btTransform X_WB = ToBtMm(X_WP * b.X_PB);
  btRigidBody& r = *b.rigid;
  // A kinematic body's velocity over a step is the motion from its interpolation transform
  // to its motion state's: both at the new pose, it stands still.
  if (b.motion) b.motion->setWorldTransform(X_WB);
  r.setWorldTransform(X_WB);
  r.setInterpolationWorldTransform(X_WB);
  const btVector3 zero(0, 0, 0);
  r.setLinearVelocity(zero);
  r.setAngularVelocity(zero);
  r.setInterpolationLinearVelocity(zero);
  r.setInterpolationAngularVelocity(zero);
  r.clearForces();
  if (b.kind == RigidBodyKind::kDynamic) r.activate(true);  // also restarts its rest time
  impl_->world.updateSingleAabb(&r);
}

void DynamicsWorld::SetPairCollision(RigidBodyId a, RigidBodyId b, bool collide) {
  ASMV_CHECK(a != b);
  impl_->body(a);
  impl_->body(b);
  const std::pair<int, int> pair = Dispatcher::PairOf(a, b);
  if (collide) {
    impl_->dispatcher.disabled.erase(pair);
    return;
  }
  impl_->dispatcher.disabled.insert(pair);
  // The pair's manifolds (one per pair of child shapes) are no longer refreshed: empty them,
  // or the solver would go on using their last points.
  for (int i = 0; i < impl_->dispatcher.getNumManifolds(); ++i) {
    btPersistentManifold* manifold = impl_->dispatcher.getManifoldByIndexInternal(i);
    if (Dispatcher::PairOf(manifold->getBody0()->getUserIndex(),
                           manifold->getBody1()->getUserIndex()) == pair) {
      manifold->clearManifold();
    }
  }
}

GraspId DynamicsWorld::Grasp(RigidBodyId body, RigidBodyId holder) {
  Body& part = impl_->body(body);
  Body& hand = impl_->body(holder);
  ASMV_CHECK(part.kind == RigidBodyKind::kDynamic && hand.kind == RigidBodyKind::kKinematic);
  // Constraint frames: the body's own frame, and the same frame seen from the holder.
  const btTransform frame_in_part = btTransform::getIdentity();
  const btTransform frame_in_hand =
      hand.rigid->getWorldTransform().inverse() * part.rigid->getWorldTransform();
  auto constraint =
      std::make_unique<btFixedConstraint>(*part.rigid, *hand.rigid, frame_in_part, frame_in_hand);
  impl_->world.addConstraint(constraint.get(), /*disableCollisionsBetweenLinkedBodies=*/true);
  part.rigid->activate(true);
  impl_->grasps.push_back({std::move(constraint)});
  return static_cast<GraspId>(impl_->grasps.size() - 1);
}

void DynamicsWorld::Release(GraspId grasp) {
  ASMV_CHECK(grasp >= 0 && grasp < static_cast<int>(impl_->grasps.size()));
  auto& constraint = impl_->grasps[grasp].constraint;
  ASMV_CHECK(constraint != nullptr);
  btRigidBody& part = constraint->getRigidBodyA();
  impl_->world.removeConstraint(constraint.get());
  constraint.reset();
  part.activate(true);
}

void DynamicsWorld::Step() {
  // maxSubSteps 0: exactly one step of exactly time_step_s (no accumulator, no
  // interpolation of motion states).
  impl_->world.stepSimulation(impl_->settings.time_step_s, 0);
  impl_->patch_algorithm.at_start = false;
  impl_->solver.ForgetApart(impl_->dispatcher);
  ++impl_->steps;
  impl_->UpdateSleeping();
}

std::int64_t DynamicsWorld::step_count() const { return impl_->steps; }
double DynamicsWorld::time_s() const {
  return static_cast<double>(impl_->steps) * impl_->settings.time_step_s;
}
const DynamicsSettings& DynamicsWorld::settings() const { return impl_->settings; }

int DynamicsWorld::BodyCount() const { return static_cast<int>(impl_->bodies.size()); }
const std::string& DynamicsWorld::Name(RigidBodyId id) const { return impl_->body(id).name; }
RigidBodyKind DynamicsWorld::Kind(RigidBodyId id) const { return impl_->body(id).kind; }
double DynamicsWorld::Mass(RigidBodyId id) const { return impl_->body(id).mass_kg; }

Eigen::AlignedBox3d DynamicsWorld::Bounds(RigidBodyId id) const {
  btVector3 lo, hi;
  impl_->body(id).rigid->getAabb(lo, hi);
  return Eigen::AlignedBox3d(FromBt(lo) / kMmPerM, FromBt(hi) / kMmPerM);
}

RigidBodyState DynamicsWorld::State(RigidBodyId id) const {
  const Body& b = impl_->body(id);
  const btRigidBody& r = *b.rigid;
  RigidBodyState s;
  const Eigen::Isometry3d X_WB_m = FromBtMm(r.getWorldTransform());
  s.X_WP = X_WB_m * b.X_PB.inverse();
  s.p_WCm = X_WB_m.translation();
  s.v_WCm = FromBt(r.getLinearVelocity()) / kMmPerM;
  s.w_WP = FromBt(r.getAngularVelocity());
  s.sleeping = b.kind == RigidBodyKind::kDynamic && r.getActivationState() == ISLAND_SLEEPING;
  return s;
}

std::vector<BodyContact> DynamicsWorld::Contacts() const {
  // A pair of compound bodies has one manifold per pair of child shapes: merged by pair.
  std::map<std::pair<int, int>, BodyContact> pairs;
  const Dispatcher& dispatcher = impl_->dispatcher;
  for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(i);
    const std::pair<int, int> pair = Dispatcher::PairOf(manifold->getBody0()->getUserIndex(),
                                                        manifold->getBody1()->getUserIndex());
    for (int k = 0; k < manifold->getNumContacts(); ++k) {
      const btManifoldPoint& point = manifold->getContactPoint(k);
      if (point.getDistance() > 0) continue;  // speculative: not touching yet
      BodyContact& contact = pairs[pair];
      contact.a = pair.first;
      contact.b = pair.second;
      contact.points.push_back(
          {(FromBt(point.getPositionWorldOnA()) + FromBt(point.getPositionWorldOnB())) /
               (2 * kMmPerM),
           -point.getDistance() / kMmPerM});
    }
  }
  std::vector<BodyContact> contacts;
  for (auto& [pair, contact] : pairs) {
    std::stable_sort(
        contact.points.begin(), contact.points.end(),
        [](const ContactPoint& p, const ContactPoint& q) { return p.depth_m > q.depth_m; });
    contacts.push_back(std::move(contact));
  }
  return contacts;
}

bool DynamicsWorld::AllAsleep() const {
  bool any = false;
  for (const Body& b : impl_->bodies) {
    if (b.kind != RigidBodyKind::kDynamic) continue;
    if (b.rigid->getActivationState() != ISLAND_SLEEPING) return false;
    any = true;
  }
  return any;
}

double DynamicsWorld::MechanicalEnergy() const {
  const Eigen::Vector3d g = impl_->settings.gravity_m_s2;
  double energy = 0;
  for (int id = 0; id < BodyCount(); ++id) {
    const Body& b = impl_->bodies[id];
    if (b.kind != RigidBodyKind::kDynamic) continue;
    const RigidBodyState s = State(id);
    // Rotational energy 1/2 w^T I w, in the body frame where I is diagonal.
    const btVector3 w_B =
        b.rigid->getWorldTransform().getBasis().transpose() * b.rigid->getAngularVelocity();
    const btVector3 inv = b.rigid->getInvInertiaDiagLocal();
    double rotation = 0;
    for (int k = 0; k < 3; ++k) {
      if (inv[k] > 0) rotation += w_B[k] * w_B[k] / (inv[k] * kMmPerM * kMmPerM);
    }
    energy += 0.5 * b.mass_kg * s.v_WCm.squaredNorm() + 0.5 * rotation - b.mass_kg * g.dot(s.p_WCm);
  }
  return energy;
}

std::optional<Divergence> DynamicsWorld::CheckDivergence(const DivergenceLimits& limits) const {
  for (int id = 0; id < BodyCount(); ++id) {
    if (impl_->bodies[id].kind != RigidBodyKind::kDynamic) continue;
    const RigidBodyState s = State(id);
    const std::string what = Named("body", Name(id));
    if (!s.X_WP.matrix().allFinite() || !s.v_WCm.allFinite() || !s.w_WP.allFinite()) {
      return Divergence{DivergenceKind::kNonFinite, id, what + " has a non-finite pose or speed"};
    }
    if (!limits.workspace_W.isEmpty() && !limits.workspace_W.contains(s.p_WCm)) {
      const Eigen::Vector3d& p = s.p_WCm;
      return Divergence{DivergenceKind::kLeftWorkspace, id,
                        what + " left the workspace box: centre of mass at (" +
                            Significant(p.x(), 6) + ", " + Significant(p.y(), 6) + ", " +
                            Significant(p.z(), 6) + ") m"};
    }
  }
  if (limits.max_energy_J) {
    const double energy = MechanicalEnergy();
    if (!(energy <= *limits.max_energy_J)) {
      return Divergence{DivergenceKind::kEnergyGrowth, -1,
                        "mechanical energy grew to " + Significant(energy, 6) +
                            " J, above the limit of " + Significant(*limits.max_energy_J, 6) +
                            " J"};
    }
  }
  return std::nullopt;
}

}  // namespace asmv::sim
