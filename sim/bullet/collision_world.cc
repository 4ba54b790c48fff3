// The Bullet side of CollisionWorld. Everything here is in millimetres (Bullet's unit) and
// converted at the public functions.

#include "sim/bullet/collision_world.h"

#include <btBulletCollisionCommon.h>


#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "parts/convex_hull.h"
#include "tools/base/error.h"

namespace asmv::sim {
namespace {

constexpr double kMmPerM = 1000.0;
// A segment shorter than this is given this length along x: Bullet's sweep divides by the
// segment length, and a pure rotation would make it 0/0. One nanometre changes no result.
constexpr double kMinSegmentMm = 1e-6;

btVector3 ToBtMm(const Eigen::Vector3d& p_m) {
  return btVector3(p_m.x() * kMmPerM, p_m.y() * kMmPerM, p_m.z() * kMmPerM);
}
Eigen::Vector3d FromBtMm(const btVector3& p_mm) {
  return Eigen::Vector3d(p_mm.x(), p_mm.y(), p_mm.z()) / kMmPerM;
}
btTransform ToBtMm(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                    R(2, 2));
  return btTransform(basis, ToBtMm(Eigen::Vector3d(X.translation())));
}

// Bullet's sweep against a triangle mesh asks the mesh for triangles near the cast shape's
// bounding box at one orientation only, so a shape that also rotates during the segment can
// reach triangles outside that box. Padding the box by (rotation angle x shape radius)
// during the cast keeps every reachable triangle in the query; the cast itself handles the
// rotation exactly.
template <typename Base>
class PaddedShape : public Base {
 public:
  using Base::Base;
  void set_pad_mm(double pad_mm) { pad_mm_ = pad_mm; }
  void getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const override {
    Base::getAabb(t, aabb_min, aabb_max);
    const btVector3 pad(pad_mm_, pad_mm_, pad_mm_);
    aabb_min -= pad;
    aabb_max += pad;
  }

 private:
  double pad_mm_ = 0;
};
using PaddedHull = PaddedShape<btConvexHullShape>;
using PaddedCylinder = PaddedShape<btCylinderShapeZ>;
using PaddedSphere = PaddedShape<btSphereShape>;

// One convex shape of a moving body, placed at X_BS in the body frame.
struct Piece {
  std::unique_ptr<btConvexShape> shape;
  std::function<void(double)> set_pad_mm;
  Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();
  double radius_mm = 0;  // largest distance of the shape from its frame's origin
  std::unique_ptr<btCollisionObject> object;  // for overlap tests; never in the world
};

void CheckFinite(const Eigen::Vector3d& p, const std::string& what) {
  if (!p.allFinite()) throw Error(what + ": non-finite coordinate");
}

// A convex hull shape from points in the body frame, centred at their mean so that the
// rotation pad stays small.
Piece MakeHullPiece(const std::vector<Eigen::Vector3d>& points_B, const std::string& what) {
  if (points_B.size() < 4) {
    throw Error(what + ": a convex piece needs at least 4 points, got " +
                std::to_string(points_B.size()));
  }
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points_B) {
    CheckFinite(p, what);
    center += p;
  }
  center /= static_cast<double>(points_B.size());
  // A flat or degenerate piece has no volume: GJK on it gives meaningless depths.
  if (!parts::SpansVolume(points_B)) {
    throw Error(what + ": convex piece is flat (its points span no volume)");
  }
  auto hull = std::make_unique<PaddedHull>();
  Piece piece;
  for (const Eigen::Vector3d& p : points_B) {
    const btVector3 q = ToBtMm(Eigen::Vector3d(p - center));
    hull->addPoint(q, false);
    piece.radius_mm = std::max(piece.radius_mm, static_cast<double>(q.length()));
  }
  hull->recalcLocalAabb();
  hull->setMargin(0);  // the default margin grows the hull outward (dependency-notes.md)
  PaddedHull* raw = hull.get();
  piece.set_pad_mm = [raw](double pad) { raw->set_pad_mm(pad); };
  piece.shape = std::move(hull);
  piece.X_BS = Eigen::Translation3d(center) * Eigen::Isometry3d::Identity();
  return piece;
}

Piece MakePiece(const parts::CollisionShape& shape, const std::string& what) {
  return std::visit(
      [&what](const auto& s) -> Piece {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, parts::ConvexPiece>) {
          return MakeHullPiece(s.points_P, what);
        } else if constexpr (std::is_same_v<T, parts::BoxShape>) {
          const Eigen::Vector3d h = s.half_extents_m;
          if (!(h.minCoeff() > 0) || !h.allFinite()) throw Error(what + ": box size must be positive");
          std::vector<Eigen::Vector3d> corners;
          for (int i = 0; i < 8; ++i) {
            const Eigen::Vector3d c((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                    (i & 4) ? h.z() : -h.z());
            corners.push_back(s.X_PS * c);
          }
          return MakeHullPiece(corners, what);
        } else if constexpr (std::is_same_v<T, parts::CylinderShape>) {
          if (!(s.radius_m > 0) || !(s.length_m > 0) || !std::isfinite(s.radius_m) ||
              !std::isfinite(s.length_m)) {
            throw Error(what + ": cylinder radius and length must be positive");
          }
          const double r = s.radius_m * kMmPerM, half = 0.5 * s.length_m * kMmPerM;
          auto cylinder = std::make_unique<PaddedCylinder>(btVector3(r, r, half));
          cylinder->setMargin(0);
          Piece piece;
          PaddedCylinder* raw = cylinder.get();
          piece.set_pad_mm = [raw](double pad) { raw->set_pad_mm(pad); };
          piece.shape = std::move(cylinder);
          piece.X_BS = s.X_PS;
          piece.radius_mm = std::sqrt(r * r + half * half);
          return piece;
        } else {
          static_assert(std::is_same_v<T, parts::SphereShape>);
          if (!(s.radius_m > 0) || !std::isfinite(s.radius_m)) {
            throw Error(what + ": sphere radius must be positive");
          }
          auto sphere = std::make_unique<PaddedSphere>(s.radius_m * kMmPerM);
          Piece piece;
          PaddedSphere* raw = sphere.get();
          piece.set_pad_mm = [raw](double pad) { raw->set_pad_mm(pad); };
          piece.shape = std::move(sphere);
          piece.X_BS = s.X_PS;
          piece.radius_mm = s.radius_m * kMmPerM;
          return piece;
        }
      },
      shape);
}

struct Obstacle {
  std::string name;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::unique_ptr<btTriangleMesh> mesh;
  std::unique_ptr<btBvhTriangleMeshShape> shape;
  std::unique_ptr<btCollisionObject> object;
};

struct Body {
  std::string name;
  std::vector<Piece> pieces;
};

// Earliest contact per obstacle along one cast.
struct EarliestContact {
  double fraction = 2;
  btVector3 point_mm{0, 0, 0};
};
using ContactsById = std::map<ObstacleId, EarliestContact>;

// Visits every object along a cast (the unchanged closest fraction keeps Bullet from
// pruning later objects) and keeps the earliest hit of each.
struct AllHitsCallback : btCollisionWorld::ConvexResultCallback {
  AllHitsCallback(const std::set<ObstacleId>& ignore, ContactsById& earliest)
      : ignore_(ignore), earliest_(earliest) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    const auto* object = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    return ConvexResultCallback::needsCollision(proxy) && !ignore_.count(object->getUserIndex());
  }
  btScalar addSingleResult(btCollisionWorld::LocalConvexResult& result, bool) override {
    EarliestContact& e = earliest_[result.m_hitCollisionObject->getUserIndex()];
    if (result.m_hitFraction < e.fraction) {
      e.fraction = result.m_hitFraction;
      e.point_mm = result.m_hitPointLocal;  // world space for mesh and convex targets
    }
    return m_closestHitFraction;
  }
  const std::set<ObstacleId>& ignore_;
  ContactsById& earliest_;
};

// Deepest contact per obstacle at one pose, counting only depths beyond the tolerance.
struct DeepestContact {
  double depth_mm = 0;
  btVector3 point_mm{0, 0, 0};
};
struct DeepestContactCallback : btCollisionWorld::ContactResultCallback {
  DeepestContactCallback(const btCollisionObject* self, const std::set<ObstacleId>& ignore,
                         double tolerance_mm, std::map<ObstacleId, DeepestContact>& deepest)
      : self_(self), ignore_(ignore), tolerance_mm_(tolerance_mm), deepest_(deepest) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    const auto* object = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    return ContactResultCallback::needsCollision(proxy) && !ignore_.count(object->getUserIndex());
  }
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* wrap0, int, int,
                           const btCollisionObjectWrapper* wrap1, int, int) override {
    const btCollisionObject* other = wrap0->getCollisionObject() == self_
                                         ? wrap1->getCollisionObject()
                                         : wrap0->getCollisionObject();
    const double depth = -cp.getDistance();
    if (depth <= tolerance_mm_) return 0;
    DeepestContact& d = deepest_[other->getUserIndex()];
    if (depth > d.depth_mm) {
      d.depth_mm = depth;
      d.point_mm = (cp.getPositionWorldOnA() + cp.getPositionWorldOnB()) * 0.5;
    }
    return 0;
  }
  const btCollisionObject* self_;
  const std::set<ObstacleId>& ignore_;
  double tolerance_mm_;
  std::map<ObstacleId, DeepestContact>& deepest_;
};

Eigen::Isometry3d Interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = qa.slerp(s, qb).toRotationMatrix();
  X.translation() = (1 - s) * a.translation() + s * b.translation();
  return X;
}

double RotationAngle(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
  return Eigen::AngleAxisd(Ra.transpose() * Rb).angle();
}

// Bullet's pools of manifolds and collision algorithms hold 4096 each by default (6.4 MB of
// manifolds, written through when a world is made; `asmv plan` on the pendulum makes one for
// the replay and one per sweep worker, and took 5-10% more CPU with them, two interleaved
// runs of five); the contact tests here hold a few at a time, and Bullet takes more from the
// heap when a pool runs out.
btDefaultCollisionConstructionInfo PoolSizes() {
  constexpr int kPoolSize = 256;
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = kPoolSize;
  info.m_defaultMaxCollisionAlgorithmPoolSize = kPoolSize;
  return info;
}

}  // namespace

struct CollisionWorld::Impl {
  btDefaultCollisionConfiguration configuration{PoolSizes()};
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &configuration};
  std::vector<Obstacle> obstacles;
  std::vector<Body> bodies;

  const Body& body(BodyId id) const {
    ASMV_CHECK(id >= 0 && id < static_cast<int>(bodies.size()));
    return bodies[id];
  }

  // Deepest penetration of each obstacle by any piece of `body` at X_WB.
  std::map<ObstacleId, DeepestContact> Overlaps(const Body& body, const Eigen::Isometry3d& X_WB,
                                                const std::set<ObstacleId>& ignore,
                                                double tolerance_mm, ObstacleId only = -1) {
    std::map<ObstacleId, DeepestContact> deepest;
    for (const Piece& piece : body.pieces) {
      piece.object->setWorldTransform(ToBtMm(X_WB * piece.X_BS));
      DeepestContactCallback callback(piece.object.get(), ignore, tolerance_mm, deepest);
      if (only >= 0) {
        world.contactPairTest(piece.object.get(), obstacles[only].object.get(), callback);
      } else {
        world.contactTest(piece.object.get(), callback);
      }
    }
    return deepest;
  }

  // Earliest contact of each obstacle with any piece moving from `from` to `to`.
  ContactsById Cast(const Body& body, const Eigen::Isometry3d& from, const Eigen::Isometry3d& to,
                    const std::set<ObstacleId>& ignore, double tolerance_mm, int& casts) {
    ContactsById earliest;
    const double angle = RotationAngle(from.linear(), to.linear());
    for (const Piece& piece : body.pieces) {
      btTransform from_bt = ToBtMm(from * piece.X_BS);
      btTransform to_bt = ToBtMm(to * piece.X_BS);
      if ((to_bt.getOrigin() - from_bt.getOrigin()).length() < kMinSegmentMm) {
        to_bt.setOrigin(from_bt.getOrigin() + btVector3(kMinSegmentMm, 0, 0));
      }
      piece.set_pad_mm(angle * piece.radius_mm);
      AllHitsCallback callback(ignore, earliest);
      world.convexSweepTest(piece.shape.get(), from_bt, to_bt, callback, tolerance_mm);
      piece.set_pad_mm(0);
      ++casts;
    }
    for (auto it = earliest.begin(); it != earliest.end();) {
      it = it->second.fraction <= 1 ? std::next(it) : earliest.erase(it);
    }
    return earliest;
  }
};

CollisionWorld::CollisionWorld() : impl_(std::make_unique<Impl>()) {}
CollisionWorld::~CollisionWorld() {
  for (Obstacle& o : impl_->obstacles) impl_->world.removeCollisionObject(o.object.get());
}

ObstacleId CollisionWorld::AddObstacle(const std::string& name, const parts::TriangleMesh& mesh_O,
                                       const Eigen::Isometry3d& X_WO) {
  const std::string what = "obstacle '" + name + "'";
  if (mesh_O.triangles.empty()) throw Error(what + ": mesh has no triangles");
  Obstacle o;
  o.name = name;
  o.X_WO = X_WO;
  o.mesh = std::make_unique<btTriangleMesh>();
  const int vertex_count = static_cast<int>(mesh_O.vertices.size());
  for (const Eigen::Vector3d& v : mesh_O.vertices) CheckFinite(v, what);
  for (const Eigen::Vector3i& t : mesh_O.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= vertex_count) throw Error(what + ": triangle index out of range");
    }
    o.mesh->addTriangle(ToBtMm(mesh_O.vertices[t[0]]), ToBtMm(mesh_O.vertices[t[1]]),
                        ToBtMm(mesh_O.vertices[t[2]]), false);
  }
  o.shape = std::make_unique<btBvhTriangleMeshShape>(o.mesh.get(), true);
  o.shape->setMargin(0);
  o.object = std::make_unique<btCollisionObject>();
  o.object->setCollisionShape(o.shape.get());
  o.object->setWorldTransform(ToBtMm(X_WO));
  o.object->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
  const ObstacleId id = static_cast<ObstacleId>(impl_->obstacles.size());
  o.object->setUserIndex(id);
  impl_->world.addCollisionObject(o.object.get());
  impl_->obstacles.push_back(std::move(o));
  return id;
}

void CollisionWorld::SetObstaclePose(ObstacleId id, const Eigen::Isometry3d& X_WO) {
  ASMV_CHECK(id >= 0 && id < ObstacleCount());
  Obstacle& o = impl_->obstacles[id];
  o.X_WO = X_WO;
  o.object->setWorldTransform(ToBtMm(X_WO));
  impl_->world.updateSingleAabb(o.object.get());
}

const Eigen::Isometry3d& CollisionWorld::ObstaclePose(ObstacleId id) const {
  ASMV_CHECK(id >= 0 && id < ObstacleCount());
  return impl_->obstacles[id].X_WO;
}

const std::string& CollisionWorld::ObstacleName(ObstacleId id) const {
  ASMV_CHECK(id >= 0 && id < ObstacleCount());
  return impl_->obstacles[id].name;
}

int CollisionWorld::ObstacleCount() const { return static_cast<int>(impl_->obstacles.size()); }

BodyId CollisionWorld::AddMovingBody(const std::string& name,
                                     const std::vector<parts::CollisionShape>& shapes_B) {
  if (shapes_B.empty()) throw Error("moving body '" + name + "': no collision shapes");
  Body body;
  body.name = name;
  for (size_t k = 0; k < shapes_B.size(); ++k) {
    Piece piece =
        MakePiece(shapes_B[k], "moving body '" + name + "' shape " + std::to_string(k));
    piece.object = std::make_unique<btCollisionObject>();
    piece.object->setCollisionShape(piece.shape.get());
    body.pieces.push_back(std::move(piece));
  }
  impl_->bodies.push_back(std::move(body));
  return static_cast<BodyId>(impl_->bodies.size() - 1);
}

const std::string& CollisionWorld::BodyName(BodyId id) const { return impl_->body(id).name; }

std::vector<Penetration> CollisionWorld::Penetrations(BodyId body, const Eigen::Isometry3d& X_WB,
                                                      const std::set<ObstacleId>& ignore,
                                                      const SweepOptions& options) const {
  std::vector<Penetration> result;
  for (const auto& [id, deepest] : impl_->Overlaps(impl_->body(body), X_WB, ignore,
                                                   options.touch_tolerance_m * kMmPerM)) {
    result.push_back({id, impl_->obstacles[id].name, FromBtMm(deepest.point_mm),
                      deepest.depth_mm / kMmPerM});
  }
  return result;
}

SweepResult CollisionWorld::Sweep(const SweepRequest& request, const SweepOptions& options) const {
  const Body& body = impl_->body(request.body);
  const std::vector<Eigen::Isometry3d>& X = request.X_WB;
  ASMV_CHECK(!X.empty());
  ASMV_CHECK(request.time_s.empty() || request.time_s.size() == X.size());
  const auto time_at = [&request](int k) {
    return request.time_s.empty() ? static_cast<double>(k) : request.time_s[k];
  };
  const double tolerance_mm = options.touch_tolerance_m * kMmPerM;
  const int last = static_cast<int>(X.size()) - 1;

  SweepResult result;
  std::set<ObstacleId> done = request.ignore;  // ignored, or already hit
  std::map<ObstacleId, ObstacleHit> hits;
  const auto record_overlaps = [&](int k) {
    for (const auto& [id, deepest] : impl_->Overlaps(body, X[k], done, tolerance_mm)) {
      hits[id] = {id, impl_->obstacles[id].name, k, 0.0, time_at(k), FromBtMm(deepest.point_mm),
                  deepest.depth_mm / kMmPerM};
      done.insert(id);
    }
  };

  record_overlaps(0);  // a cast that starts inside an obstacle is unreliable
  for (int k = 0; k < last && static_cast<int>(done.size()) < ObstacleCount(); ++k) {
    const ContactsById earliest = impl_->Cast(body, X[k], X[k + 1], done, tolerance_mm, result.casts);
    for (const auto& [id, contact] : earliest) {
      // Depth: at the segment's end if it ends inside; else halfway between entry and the
      // exit found by casting back from the end.
      double depth_mm = 0;
      auto end_overlap = impl_->Overlaps(body, X[k + 1], {}, tolerance_mm, id);
      if (auto it = end_overlap.find(id); it != end_overlap.end()) {
        depth_mm = it->second.depth_mm;
      } else {
        std::set<ObstacleId> others;
        for (ObstacleId o = 0; o < ObstacleCount(); ++o) {
          if (o != id) others.insert(o);
        }
        const ContactsById back = impl_->Cast(body, X[k + 1], X[k], others, tolerance_mm, result.casts);
        const double exit = back.count(id) ? 1 - back.at(id).fraction : 1.0;
        const double middle = 0.5 * (contact.fraction + std::max(exit, contact.fraction));
        auto mid_overlap = impl_->Overlaps(body, Interpolate(X[k], X[k + 1], middle), {}, 0.0, id);
        if (auto m = mid_overlap.find(id); m != mid_overlap.end()) depth_mm = m->second.depth_mm;
      }
      // The deepest it gets: also at later samples, for as long as it stays inside. Up to
      // kDepthProbes samples spread over the rest of the path: deep overlaps of big meshes
      // are the most expensive contact tests there are.
      constexpr int kDepthProbes = 8;
      const int stride = std::max(1, (last - (k + 1) + kDepthProbes - 1) / kDepthProbes);
      for (int later = k + 1 + stride; later <= last; later += stride) {
        const auto overlap = impl_->Overlaps(body, X[later], {}, tolerance_mm, id);
        const auto it = overlap.find(id);
        if (it == overlap.end()) break;
        depth_mm = std::max(depth_mm, it->second.depth_mm);
      }
      const double t = time_at(k) + contact.fraction * (time_at(k + 1) - time_at(k));
      hits[id] = {id, impl_->obstacles[id].name, k, contact.fraction, t,
                  FromBtMm(contact.point_mm), depth_mm / kMmPerM};
      done.insert(id);
    }
  }
  if (last > 0) record_overlaps(last);
  for (auto& [id, hit] : hits) result.hits.push_back(std::move(hit));
  return result;
}

}  // namespace asmv::sim
