#include "tools/scenegen/shipped_scenes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>
#include <variant>

#include "parts/mesh_check.h"
#include "parts/shapes.h"
#include "sim/scene.h"
#include "sim/scene_writer.h"
#include "tools/base/atomic_file.h"
#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"
#include "tools/scenegen/design_internal.h"

namespace asmv::scenegen {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using parts::FrameRole;
using parts::MateFrame;
using parts::Polygon2d;
using parts::TriangleMesh;

// Every dimension below is written in millimetres and converted by Mm (design_internal.h).
Vector2d Mm2(double u, double v) { return Vector2d(Mm(u), Mm(v)); }

// Fits: 0.25 mm radial clearance for spigots, pins and the punch (a loose locating fit, which
// a hand with a millimetre of tremor fades to within the touch tolerance), 0.3 mm for the
// pendulum's hub on its pin. Round features: enough segments that the clearance stays open
// between a polygonal peg and hole of the same phase (r (1 - cos(pi/n)) is 0.02 mm at
// r = 12.5, n = 48).
constexpr int kRoundSegments = 48;
constexpr int kPinSegments = 32;

// ---- meshes ------------------------------------------------------------------------------

TriangleMesh Revolved(const std::vector<std::pair<double, double>>& profile_rz_mm) {
  std::vector<Vector2d> profile;
  for (const auto& [r, z] : profile_rz_mm) profile.push_back(Mm2(r, z));
  return parts::MakeRevolvedProfile(profile, kRoundSegments);
}

Polygon2d Rectangle(double u0, double v0, double u1, double v1) {
  return {Mm2(u0, v0), Mm2(u1, v0), Mm2(u1, v1), Mm2(u0, v1)};
}

Polygon2d Circle(double r_mm, double u_mm, double v_mm, int segments = kRoundSegments) {
  return parts::MakeCirclePolygon(Mm(r_mm), segments, Mm2(u_mm, v_mm));
}

// The convex pieces of a stepped round part (Revolved() of a profile made of radial and
// axial segments only): one prism per axial segment, the kRoundSegments-gon of the mesh at
// both ends. Their union is exactly the mesh. A stepped part's decomposition cuts it into
// thin slabs and wedges (the shoulder rings are reflex edges all round), whose contacts keep
// a loaded post rocking in the dynamics world; prisms give whole ring faces.
std::vector<parts::CollisionShape> RevolvedPieces(
    const std::vector<std::pair<double, double>>& profile_rz_mm) {
  std::vector<parts::CollisionShape> pieces;
  for (size_t i = 0; i + 1 < profile_rz_mm.size(); ++i) {
    const auto [r, z0] = profile_rz_mm[i];
    const auto [r1, z1] = profile_rz_mm[i + 1];
    if (r != r1 || r == 0) continue;  // a radial segment, or the axis
    parts::ConvexPiece piece;
    for (const double z : {z0, z1}) {
      for (const Vector2d& p : Circle(r, 0, 0))
        piece.points_P.push_back(Vector3d(p.x(), p.y(), Mm(z)));
    }
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

// Appends the points of the arc of radius r about (cu, cv) from angle a0 to a1 (degrees,
// either direction), both ends included, in steps of at most 7.5 degrees.
void AppendArc(double cu, double cv, double r, double a0_deg, double a1_deg, Polygon2d& out) {
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(a1_deg - a0_deg) / 7.5)));
  for (int k = 0; k <= steps; ++k) {
    const double a = (a0_deg + (a1_deg - a0_deg) * k / steps) * kPi / 180.0;
    out.push_back(Mm2(cu + r * std::cos(a), cv + r * std::sin(a)));
  }
}

// Linear map (u, v, w) -> (x, y, z) of an extrusion made in the uv plane along w.
TriangleMesh MapExtrusion(const TriangleMesh& mesh_uvw, const Eigen::Matrix3d& R,
                          const Vector3d& offset_m) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = R;
  X.translation() = offset_m;
  return parts::TransformMesh(X, mesh_uvw);
}
// Exact rotations (entries 0 and +-1) so that mapped vertices stay bit-identical.
Eigen::Matrix3d UvwToXzMinusY() {  // u -> x, v -> z, w -> -y
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return R;
}
Eigen::Matrix3d UvwToYzX() {  // u -> y, v -> z, w -> x
  Eigen::Matrix3d R;
  R << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  return R;
}

TriangleMesh Scaled(const TriangleMesh& mesh, double factor) {
  TriangleMesh out = mesh;
  for (Vector3d& v : out.vertices) v *= factor;
  return out;
}

// A post on a foot (an L in side view): a box column x in [-a, a], y in [-b, b], z in [t, h] on a
// foot x in [-a, a], y in [-b - f, b], z in [0, t] that reaches f in front of the column (-y), with
// a round pin of radius r coming out of the column's -y face along -y for `pin_length`, its axis at
// height zp. One closed surface: the column's -y face is the cap of an extruded rectangle with a
// round hole, the pin's side joins the hole's edge, and the two x faces are the L-shaped profile.
TriangleMesh PostOnFootWithSidePin(double a, double b, double h, double f, double t, double r,
                                   double pin_length, double zp) {
  const Polygon2d hole = Circle(r, 0, zp, kPinSegments);
  const TriangleMesh plate =
      parts::MakeExtrusion(Rectangle(-a, t, a, h), {hole}, Mm(b));  // w in [0, b]
  TriangleMesh mesh;
  std::map<std::tuple<double, double, double>, int> index;
  auto vertex = [&](const Vector3d& p) {
    const auto key = std::make_tuple(p.x(), p.y(), p.z());
    const auto [it, inserted] = index.emplace(key, static_cast<int>(mesh.vertices.size()));
    if (inserted) mesh.vertices.push_back(p);
    return it->second;
  };
  // Adds triangle (p, q, s) turned so that its normal points along `outward`.
  auto triangle = [&](const Vector3d& p, const Vector3d& q, const Vector3d& s,
                      const Vector3d& outward) {
    const bool flip = (q - p).cross(s - p).dot(outward) < 0;
    const int i = vertex(p), j = vertex(q), k = vertex(s);
    mesh.triangles.emplace_back(i, flip ? k : j, flip ? j : k);
  };
  auto quad = [&](const Vector3d& p, const Vector3d& q, const Vector3d& s, const Vector3d& u,
                  const Vector3d& outward) {
    triangle(p, q, s, outward);
    triangle(p, s, u, outward);
  };
  // The column's -y face: the top cap (w = b) of the plate, mapped by u -> x, v -> z, w -> -y.
  const Eigen::Matrix3d R = UvwToXzMinusY();
  for (const Eigen::Vector3i& tri : plate.triangles) {
    const Vector3d p = plate.vertices[tri[0]], q = plate.vertices[tri[1]],
                   s = plate.vertices[tri[2]];
    if (p.z() != Mm(b) || q.z() != Mm(b) || s.z() != Mm(b)) continue;
    triangle(R * p, R * q, R * s, -Vector3d::UnitY());
  }
  const double A = Mm(a), B = Mm(b), H = Mm(h), T = Mm(t), F = -Mm(b + f);  // F: foot's front
  const Vector3d ex = Vector3d::UnitX(), ey = Vector3d::UnitY(), ez = Vector3d::UnitZ();
  auto at = [](double x, double y, double z) { return Vector3d(x, y, z); };
  quad(at(-A, B, 0), at(A, B, 0), at(A, B, H), at(-A, B, H), ey);    // back
  quad(at(-A, -B, H), at(A, -B, H), at(A, B, H), at(-A, B, H), ez);  // top
  quad(at(-A, F, T), at(A, F, T), at(A, -B, T), at(-A, -B, T), ez);  // foot's top
  quad(at(-A, F, 0), at(A, F, 0), at(A, F, T), at(-A, F, T), -ey);   // foot's front
  quad(at(-A, F, 0), at(A, F, 0), at(A, B, 0), at(-A, B, 0), -ez);   // bottom
  for (const double x : {-A, A}) {
    // The L profile in (y, z), fanned from its back bottom corner, which sees every corner.
    const std::vector<Vector3d> l = {at(x, B, 0),  at(x, B, H), at(x, -B, H),
                                     at(x, -B, T), at(x, F, T), at(x, F, 0)};
    for (size_t k = 1; k + 1 < l.size(); ++k) triangle(l[0], l[k], l[k + 1], x * ex);
  }
  // The pin: side bands from the hole's edge out to y = -b - pin_length, and an end cap fan.
  const double y_end = -B - Mm(pin_length);
  const Vector3d centre_end(0, y_end, Mm(zp));
  for (size_t i = 0; i < hole.size(); ++i) {
    const Vector2d& u0 = hole[i];
    const Vector2d& u1 = hole[(i + 1) % hole.size()];
    const Vector3d p0(u0.x(), -B, u0.y()), p1(u1.x(), -B, u1.y());
    const Vector3d e0(u0.x(), y_end, u0.y()), e1(u1.x(), y_end, u1.y());
    const Vector3d radial = Vector3d(u0.x() + u1.x(), 0, u0.y() + u1.y() - 2 * Mm(zp));
    quad(p0, p1, e1, e0, radial);
    triangle(e0, e1, centre_end, -ey);
  }
  return mesh;
}

// The convex pieces of PostOnFootWithSidePin(a, b, h, f, t, r, pin_length, zp), whose union
// is exactly its mesh: the foot and the column (boxes, as their eight corners) and the pin
// (the prism of its kPinSegments-gon). A cylinder for the pin would touch the pendulum's
// polygonal bore at one point per step and let it roll; the polygons of pin and bore, in
// phase, seat the pendulum on two faces.
std::vector<parts::CollisionShape> PostOnFootPieces(double a, double b, double h, double f,
                                                    double t, double r, double pin_length,
                                                    double zp) {
  auto box = [](double x0, double x1, double y0, double y1, double z0, double z1) {
    parts::ConvexPiece piece;
    for (const double x : {x0, x1}) {
      for (const double y : {y0, y1}) {
        for (const double z : {z0, z1}) piece.points_P.push_back(MmPoint(x, y, z));
      }
    }
    return piece;
  };
  parts::ConvexPiece pin;
  for (const double y : {-b, -b - pin_length}) {
    for (const Vector2d& p : Circle(r, 0, zp, kPinSegments)) {
      pin.points_P.push_back(Vector3d(p.x(), Mm(y), p.y()));
    }
  }
  return {box(-a, a, -b - f, b, 0, t), box(-a, a, -b, b, t, h), pin};
}

void RequireClosed(const ScenePartDesign& part) {
  const parts::MeshReport report = parts::CheckMesh(part.mesh_P);
  if (!report.usable_for_dynamics()) {
    std::string message = "scenegen: part '" + part.id + "': generated mesh is not usable:";
    for (const std::string& p : report.problems) message += " " + p + ";";
    throw Error(message);
  }
}

// ---- taught motion -----------------------------------------------------------------------

// The first part: lifted only `lift` above the table and carried low, so that its path
// stays under the parts that later stand high above it.
std::vector<PartKeyframe> LowPlacement(const ScenePartDesign& part, double lift) {
  const Vector3d start = part.X_WP_start.translation();
  const Vector3d goal = part.X_WP_assembled.translation();
  Motion motion(part.X_WP_start);
  motion.To(start + Vector3d(0, 0, lift), kInsertSpeed_m_s)
      .To(goal + Vector3d(0, 0, lift), kTransferSpeed_m_s)
      .To(goal, kInsertSpeed_m_s);
  return motion.Done(part.X_WP_assembled);
}

// ---- scene files -------------------------------------------------------------------------

// What every shipped scene shares: the UR5e with its gripper (160 mm opening), the keyframe
// and trace files next to the scene file, and a 2 ms time step; the other physics settings
// are the defaults, written out.
constexpr char kRobotUrdf[] = "../../robots/ur5e/ur5e_gripper.urdf";  // from a scene folder
constexpr double kGripperOpening_m = 0.16;
constexpr double kTimeStep_s = 0.002;
// Lengths in the scene files to 0.1 um (4 decimals in mm).
constexpr double kSceneLengthResolution_m = 1e-7;

// The scene `design` describes, as written into `directory`.
sim::Scene SceneOf(const SceneDesign& design, const std::string& directory) {
  const std::filesystem::path folder(directory);
  sim::Scene scene;
  scene.path = (folder / "scene.yaml").string();
  scene.directory = directory;
  scene.units = sim::LengthUnit::kMillimetre;
  scene.workstation.table_size_m = design.table_size_m;
  scene.workstation.X_WT = design.X_WT;
  scene.workstation.frames = design.workstation_frames;
  sim::SceneRobot& robot = scene.robot.emplace();
  robot.urdf_path = (folder / kRobotUrdf).string();
  robot.X_WR = design.X_WR;
  robot.tcp_link = "tcp";
  robot.gripper_opening_m = kGripperOpening_m;
  scene.keyframes_path = (folder / "keyframes.yaml").string();
  scene.trace_path = (folder / "trace.yaml").string();
  scene.physics.time_step_s = kTimeStep_s;
  for (const ScenePartDesign& designed : design.parts) {
    sim::ScenePart& part = scene.parts.emplace_back();
    part.id = designed.id;
    part.mesh_path = (folder / "meshes" / (designed.id + ".stl")).string();
    if (!designed.collision_shapes.empty()) {
      const bool pieces = std::holds_alternative<parts::ConvexPiece>(designed.collision_shapes[0]);
      part.collision_source =
          pieces ? sim::CollisionSource::kPieces : sim::CollisionSource::kPrimitives;
      part.collision_shapes = designed.collision_shapes;
    }
    part.density_kg_m3 = designed.density_kg_m3;
    part.friction = designed.friction;
    part.X_WP_start = designed.X_WP_start;
    part.X_WP_assembled = designed.X_WP_assembled;
    part.frames = designed.frames;
  }
  return scene;
}

std::string SceneYaml(const SceneDesign& design, const std::string& directory) {
  sim::SceneWriteOptions options;
  options.header_comments = {
      "The " + design.name + " scene. Generated by scenegen (tools/scenegen): change the",
      "geometry there and regenerate; README.md explains the design. Lengths in mm."};
  for (const ScenePartDesign& part : design.parts) {
    options.part_comments.push_back(part.paper_name + ": " + part.description);
  }
  options.length_resolution_m = kSceneLengthResolution_m;
  options.write_part_defaults = true;
  return sim::FormatSceneYaml(SceneOf(design, directory), options);
}

std::string KeyframesYaml(const SceneDesign& design) {
  std::ostringstream out;
  out << "# Taught motion of the " << design.name << " scene (part poses in the world,\n"
      << "# metres and degrees). Generated by scenegen (tools/scenegen).\n"
      << "version: 1\n"
      << "rate_hz: 90\n"
      << "seed: 1\n";
  if (design.release_angle_deg) out << "noise: {release_angle_deg: " << Trimmed(*design.release_angle_deg, 3) << "}\n";
  out << "tasks:\n";
  for (const ScenePartDesign& part : design.parts) {
    out << "  - part: " << part.id << "   # " << part.paper_name << "\n"
        << "    grasp: " << sim::FormatYamlPose(part.X_PG, 1.0, 6) << "\n"
        << "    keyframes:\n";
    for (const PartKeyframe& k : part.keyframes) {
      out << "      - {t: " << Trimmed(k.t_s, 3)
          << ", position: " << sim::FormatYamlTriple(k.X_WP.translation(), 6) << ", rpy_deg: "
          << sim::FormatYamlTriple(sim::RollPitchYawOf(k.X_WP.linear()) * kDegPerRad, 6) << "}\n";
    }
  }
  return out.str();
}

}  // namespace

SceneDesign MakeDieSet() {
  SceneDesign design;
  design.name = "die-set";
  // The punch holder is released with its corner holes already on the two pins, which hold
  // it square: a hand cannot turn it there by the default 2 degrees (3.4 mm at the holes, 96 mm
  // from the hand).
  design.release_angle_deg = 0.3;
  PlaceWorkstation(design);
  design.workstation_frames.push_back(Frame("die_holder_seat", FrameRole::kReference, 0, kAssemblyY_mm, 0));
  // Aluminium holders (a steel die holder of this size would exceed the UR5e's 5 kg payload),
  // steel posts, punch and strip.
  constexpr double kSteel = 7850, kAluminium = 2700;

  ScenePartDesign holder;
  holder.id = "die_holder";
  holder.paper_name = "P1";
  holder.description = "die holder: plate with two guide holes and a half-open hole";
  {
    // 240 x 150 x 30 plate; the half-open hole is a 30 mm wide slot from its right edge to
    // 15 mm past the centre, square-ended (a round end decomposes into a fan of thin wedges
    // whose contacts with the 3 mm strip never come to rest); guide holes of 20.5 mm at
    // diagonal corners, (-85, 45) and (85, -45) (a diagonal-post die set: the line between
    // the posts passes under the punch, so the punch holder stands on the two shoulders).
    const Polygon2d outline = {Mm2(-120, -75), Mm2(120, -75), Mm2(120, -15), Mm2(-15, -15),
                               Mm2(-15, 15),   Mm2(120, 15),  Mm2(120, 75),  Mm2(-120, 75)};
    holder.mesh_P =
        parts::MakeExtrusion(outline, {Circle(10.25, -85, 45), Circle(10.25, 85, -45)}, Mm(30));
  }
  holder.density_kg_m3 = kAluminium;
  holder.X_WP_start = At(-320, 240, 0);
  holder.X_WP_assembled = InAssembly(0, 0, 0);
  holder.frames = {Frame("seat", FrameRole::kAlignment, 0, 0, 0),
                   Frame("guide_hole_a", FrameRole::kReference, -85, 45, 30),
                   Frame("guide_hole_b", FrameRole::kReference, 85, -45, 30),
                   Frame("strip_seat", FrameRole::kReference, 0, 0, 30)};
  holder.X_PG = GraspClosingAlongY(0, 0, 20);

  // Guideposts: a 20 mm spigot in the guide hole, a 25 mm shaft standing 100 mm above the
  // holder, and a 16 mm pin that enters the punch holder's corner hole; the punch holder
  // rests on the shaft's shoulder.
  const std::vector<std::pair<double, double>> post_profile = {
      {0, 0}, {10, 0}, {10, 20}, {12.5, 20}, {12.5, 120}, {8, 120}, {8, 145}, {0, 145}};
  ScenePartDesign post_a;
  post_a.id = "guidepost_a";
  post_a.paper_name = "P2";
  post_a.description = "guidepost in guide hole a; the punch holder is located on its pin";
  post_a.mesh_P = Revolved(post_profile);
  post_a.collision_shapes = RevolvedPieces(post_profile);
  post_a.density_kg_m3 = kSteel;
  post_a.X_WP_start = At(240, 260, 0);
  post_a.X_WP_assembled = InAssembly(-85, 45, 10);
  post_a.frames = {Frame("foot", FrameRole::kAlignment, 0, 0, 20),
                   Frame("top", FrameRole::kReference, 0, 0, 120)};
  post_a.X_PG = GraspClosingAlongY(0, 0, 110);

  ScenePartDesign post_b = post_a;
  post_b.id = "guidepost_b";
  post_b.paper_name = "P3";
  post_b.description = "guidepost in guide hole b; passes through the punch holder's second hole";
  post_b.X_WP_start = At(300, 260, 0);
  post_b.X_WP_assembled = InAssembly(85, -45, 10);
  post_b.frames = {Frame("foot", FrameRole::kAlignment, 0, 0, 20)};

  ScenePartDesign punch_holder;
  punch_holder.id = "punch_holder";
  punch_holder.paper_name = "P4";
  punch_holder.description = "punch holder: corner holes on the guidepost pins, bigger central hole";
  // The die holder's footprint, 240 x 150, with the corner holes over the guide holes: the
  // plate and its holes are symmetric about the punch axis, so its centre of mass lies on
  // the line between the two shoulders it rests on.
  punch_holder.mesh_P = parts::MakeExtrusion(
      Rectangle(-120, -75, 120, 75),
      {Circle(8.25, -85, 45), Circle(8.25, 85, -45), Circle(12.75, 0, 0)}, Mm(30));
  punch_holder.density_kg_m3 = kAluminium;
  punch_holder.X_WP_start = At(360, 400, 0);
  punch_holder.X_WP_assembled = InAssembly(0, 0, 130);
  punch_holder.frames = {Frame("post_hole", FrameRole::kAlignment, -85, 45, 0),
                         Frame("punch_hole", FrameRole::kReference, 0, 0, 30)};
  punch_holder.X_PG = GraspClosingAlongY(0, 0, 17);

  ScenePartDesign punch;
  punch.id = "punch";
  punch.paper_name = "P5";
  punch.description = "stamping punch: 25 mm shank half-way through the punch holder, 45 mm head";
  const std::vector<std::pair<double, double>> punch_profile = {{0, 0},     {12.5, 0},  {12.5, 60},
                                                                {22.5, 60}, {22.5, 80}, {0, 80}};
  punch.mesh_P = Revolved(punch_profile);
  punch.collision_shapes = RevolvedPieces(punch_profile);
  punch.density_kg_m3 = kSteel;
  punch.X_WP_start = At(360, 260, 0);
  punch.X_WP_assembled = InAssembly(0, 0, 100);
  punch.frames = {Frame("head", FrameRole::kAlignment, 0, 0, 60)};
  punch.X_PG = GraspClosingAlongY(0, 0, 80);

  ScenePartDesign strip;
  strip.id = "metal_strip";
  strip.paper_name = "P6";
  strip.description = "metal plate (strip) slid along the half-open hole, under the punch";
  strip.mesh_P = parts::TransformMesh(At(0, 0, 1.5), parts::MakeBox(MmPoint(210, 40, 3)));
  strip.density_kg_m3 = kSteel;
  strip.X_WP_start = At(-330, 440, 0);
  strip.X_WP_assembled = InAssembly(75, 0, 30);
  strip.frames = {Frame("on_hole", FrameRole::kAlignment, -75, 0, 0)};
  // The fingertips reach 15 mm below the TCP: 1 mm above the table at the pick, the pads
  // pinching the strip's 3 mm edges.
  strip.X_PG = GraspClosingAlongY(95, 0, 16);

  // Taught motion. Everything travels with its lowest point 200 mm above the table, above
  // the finished die-set (the punch head's top is at 180 mm).
  constexpr double kTravelBottom_mm = 200;
  holder.keyframes = LowPlacement(holder, Mm(20));
  post_a.keyframes = VerticalInsertion(post_a, 0, Mm(kTravelBottom_mm));
  post_b.keyframes = VerticalInsertion(post_b, 0, Mm(kTravelBottom_mm));
  // The punch holder turns a little with the hand (a 240 mm plate), and its corner holes meet
  // both pins 25 mm above the goal: it comes down slowly over 100 mm, from higher up.
  punch_holder.keyframes = VerticalInsertion(punch_holder, 0, Mm(kTravelBottom_mm + 40), Mm(100));
  // The punch's shank is in the punch holder for its last 60 mm: it travels higher and
  // comes down slowly over 150 mm.
  punch.keyframes = VerticalInsertion(punch, 0, Mm(kTravelBottom_mm + 50), Mm(150));
  {
    // Down beside the die-set (the strip's left end 10 mm right of the holders), 2 mm above
    // the die holder, slid 160 mm to the left along the slot, set down.
    const Vector3d goal = strip.X_WP_assembled.translation();
    const Vector3d slide_start = goal + MmPoint(160, 0, 2);
    Motion motion(strip.X_WP_start);
    motion.To(WithZ(strip.X_WP_start.translation(), Mm(kTravelBottom_mm)), kTransferSpeed_m_s)
        .To(WithZ(slide_start, Mm(kTravelBottom_mm)), kTransferSpeed_m_s)
        .To(slide_start, kTransferSpeed_m_s)
        .To(goal + MmPoint(0, 0, 2), kInsertSpeed_m_s)
        .To(goal, kInsertSpeed_m_s);
    strip.keyframes = motion.Done(strip.X_WP_assembled);
  }
  design.parts = {holder, post_a, post_b, punch_holder, punch, strip};
  for (const ScenePartDesign& part : design.parts) RequireClosed(part);
  return design;
}

SceneDesign MakePendulum() {
  SceneDesign design;
  design.name = "pendulum";
  PlaceWorkstation(design);
  design.workstation_frames.push_back(Frame("base_seat", FrameRole::kReference, 0, kAssemblyY_mm, 0));
  constexpr double kSteel = 7850, kAluminium = 2700, kBrass = 8500;

  ScenePartDesign base;
  base.id = "base_plate";
  base.paper_name = "P1";
  base.description = "base plate with holes for the two back pillars and the two front posts";
  base.mesh_P = parts::MakeExtrusion(
      Rectangle(-130, -75, 130, 75),
      {Circle(8.25, -100, 50), Circle(8.25, 100, 50), Circle(6.25, -100, -50), Circle(6.25, 100, -50)},
      Mm(20));
  base.density_kg_m3 = kAluminium;
  base.X_WP_start = At(-340, 260, 0);
  base.X_WP_assembled = InAssembly(0, 0, 0);
  base.frames = {Frame("seat", FrameRole::kAlignment, 0, 0, 0),
                 Frame("pillar_hole_left", FrameRole::kReference, -100, 50, 20),
                 Frame("pillar_hole_right", FrameRole::kReference, 100, 50, 20),
                 Frame("post_hole_left", FrameRole::kReference, -100, -50, 20),
                 Frame("post_hole_right", FrameRole::kReference, 100, -50, 20),
                 Frame("pivot_seat", FrameRole::kReference, 0, 10, 20)};
  base.X_PG = GraspClosingAlongY(0, 0, 17);

  // Back pillars: a 16 mm spigot in the base, a 24 mm column to 170 mm above the table.
  const std::vector<std::pair<double, double>> pillar_profile = {
      {0, 0}, {8, 0}, {8, 15}, {12, 15}, {12, 165}, {0, 165}};
  ScenePartDesign pillar_left;
  pillar_left.id = "pillar_left";
  pillar_left.paper_name = "P2";
  pillar_left.description = "back pillar, left; the crossbar is located on its top";
  pillar_left.mesh_P = Revolved(pillar_profile);
  pillar_left.collision_shapes = RevolvedPieces(pillar_profile);
  pillar_left.density_kg_m3 = kAluminium;
  pillar_left.X_WP_start = At(250, 250, 0);
  pillar_left.X_WP_assembled = InAssembly(-100, 50, 5);
  pillar_left.frames = {Frame("foot", FrameRole::kAlignment, 0, 0, 15),
                        Frame("top", FrameRole::kReference, 0, 0, 165)};
  pillar_left.X_PG = GraspClosingAlongY(0, 0, 160);

  ScenePartDesign pillar_right = pillar_left;
  pillar_right.id = "pillar_right";
  pillar_right.paper_name = "P3";
  pillar_right.description = "back pillar, right; the crossbar rests on it";
  pillar_right.X_WP_start = At(310, 250, 0);
  pillar_right.X_WP_assembled = InAssembly(100, 50, 5);
  pillar_right.frames = {Frame("foot", FrameRole::kAlignment, 0, 0, 15)};

  // Front posts: a 12 mm spigot, a 20 mm column to 185 mm (the cover's underside).
  const std::vector<std::pair<double, double>> post_profile = {
      {0, 0}, {6, 0}, {6, 15}, {10, 15}, {10, 180}, {0, 180}};
  ScenePartDesign post_left;
  post_left.id = "post_left";
  post_left.paper_name = "P4";
  post_left.description = "front post, left corner; carries the cover";
  post_left.mesh_P = Revolved(post_profile);
  post_left.collision_shapes = RevolvedPieces(post_profile);
  post_left.density_kg_m3 = kAluminium;
  post_left.X_WP_start = At(370, 250, 0);
  post_left.X_WP_assembled = InAssembly(-100, -50, 5);
  post_left.frames = {Frame("foot", FrameRole::kAlignment, 0, 0, 15),
                      Frame("top", FrameRole::kReference, 0, 0, 180)};
  post_left.X_PG = GraspClosingAlongY(0, 0, 175);

  ScenePartDesign post_right = post_left;
  post_right.id = "post_right";
  post_right.paper_name = "P5";
  post_right.description = "front post, right corner; carries the cover";
  post_right.X_WP_start = At(430, 250, 0);
  post_right.X_WP_assembled = InAssembly(100, -50, 5);

  ScenePartDesign pivot;
  pivot.id = "pivot_post";
  pivot.paper_name = "P6";
  pivot.description =
      "pivot post on a foot on the base, with a 10 mm horizontal pin pointing forward";
  // A 30 x 20 column to 130 mm on an 8 mm foot that reaches 40 mm forward, under the
  // pendulum's bob (7 mm below it): the pendulum hangs in front of the column, and the foot
  // keeps the centre of mass of post and pendulum over the post's footprint.
  pivot.mesh_P = PostOnFootWithSidePin(15, 10, 130, 40, 8, 5, 40, 110);  // mm, as the pieces
  pivot.collision_shapes = PostOnFootPieces(15, 10, 130, 40, 8, 5, 40, 110);
  pivot.density_kg_m3 = kSteel;
  pivot.X_WP_start = At(200, 340, 0);
  pivot.X_WP_assembled = InAssembly(0, 10, 20);
  pivot.frames = {Frame("foot", FrameRole::kAlignment, 0, 0, 0),
                  Frame("pin_seat", FrameRole::kReference, 0, -25, 110)};
  pivot.X_PG = GraspClosingAlongX(0, 0, 125);

  ScenePartDesign bar;
  bar.id = "crossbar";
  bar.paper_name = "P7";
  bar.description = "crossbar laid on the two pillars' tops";
  bar.mesh_P = parts::TransformMesh(At(0, 0, 7.5), parts::MakeBox(MmPoint(240, 30, 15)));
  bar.density_kg_m3 = kAluminium;
  bar.X_WP_start = At(-350, 80, 0);
  bar.X_WP_assembled = InAssembly(0, 50, 170);
  bar.frames = {Frame("on_pillar", FrameRole::kAlignment, -100, 0, 0),
                Frame("top", FrameRole::kReference, 0, 0, 15)};
  bar.X_PG = GraspClosingAlongY(0, 0, 16);  // fingertips 1 mm above the table at the pick

  ScenePartDesign pendulum;
  pendulum.id = "pendulum";
  pendulum.paper_name = "P8";
  pendulum.description = "pendulum: 12 mm plate, hub slid onto the pin, rod, bob, grip tab";
  {
    // Outline in the plate's plane (u = x, v = z, part frame at the bob's bottom centre):
    // bob 60 x 30, rod 10 wide, hub of radius 15 about (0, 95), grip tab 20 wide to z = 130.
    Polygon2d outline = {Mm2(-30, 0), Mm2(30, 0), Mm2(30, 30), Mm2(5, 30)};
    const double rod_angle = std::asin(5.0 / 15.0) * 180.0 / kPi;   // 19.47
    const double tab_angle = std::acos(10.0 / 15.0) * 180.0 / kPi;   // 48.19
    AppendArc(0, 95, 15, -90 + rod_angle, tab_angle, outline);
    outline.push_back(Mm2(10, 130));
    outline.push_back(Mm2(-10, 130));
    AppendArc(0, 95, 15, 180 - tab_angle, 270 - rod_angle, outline);
    outline.push_back(Mm2(-5, 30));
    outline.push_back(Mm2(-30, 30));
    // Extruded along w -> -y from y = +6 to y = -6.
    pendulum.mesh_P = MapExtrusion(
        parts::MakeExtrusion(outline, {Circle(5.3, 0, 95, kPinSegments)}, Mm(12)),
        UvwToXzMinusY(), MmPoint(0, 6, 0));
  }
  pendulum.density_kg_m3 = kBrass;
  pendulum.X_WP_start = At(120, 340, 0);
  pendulum.X_WP_assembled = InAssembly(0, -21, 35);
  pendulum.frames = {Frame("hub", FrameRole::kAlignment, 0, 6, 95)};
  pendulum.X_PG = GraspClosingAlongX(0, 0, 130);

  ScenePartDesign cover;
  cover.id = "cover";
  cover.paper_name = "P9";
  cover.description = "cover: top plate on the front posts and the crossbar, front and back panels";
  {
    // Profile in the (y, z) plane of the part frame (origin at the top plate's underside),
    // extruded along x over 240 mm: top plate 10 mm, front panel y in [-75, -67] and back
    // panel y in [71, 79] down to z = -85, and a 10 mm grip rib on top.
    const Polygon2d profile = {Mm2(-75, -85), Mm2(-67, -85), Mm2(-67, 0),  Mm2(71, 0),
                               Mm2(71, -85),  Mm2(79, -85),  Mm2(79, 10),  Mm2(5, 10),
                               Mm2(5, 35),    Mm2(-5, 35),   Mm2(-5, 10),  Mm2(-75, 10)};
    cover.mesh_P = MapExtrusion(parts::MakeExtrusion(profile, {}, Mm(240)), UvwToYzX(),
                                MmPoint(-120, 0, 0));
  }
  cover.density_kg_m3 = kAluminium;
  cover.X_WP_start = At(400, 460, 85);  // standing on its two panels
  cover.X_WP_assembled = InAssembly(0, 0, 185);
  cover.frames = {Frame("on_post_left", FrameRole::kAlignment, -100, -50, 0),
                  Frame("on_post_right", FrameRole::kAlignment, 100, -50, 0),
                  Frame("on_crossbar", FrameRole::kAlignment, 0, 50, 0)};
  cover.X_PG = GraspClosingAlongY(0, 0, 35);

  // Taught motion: vertical insertions travel with the part's lowest point 200 mm above the
  // table, above every finished part but the cover (the posts' tops are at 185 mm).
  constexpr double kTravelBottom_mm = 200;
  base.keyframes = LowPlacement(base, Mm(6));  // under the pendulum's bob (35 mm)
  for (ScenePartDesign* part : {&pillar_left, &pillar_right, &post_left, &post_right, &pivot, &bar}) {
    part->keyframes = VerticalInsertion(*part, 0, Mm(kTravelBottom_mm));
  }
  cover.keyframes = VerticalInsertion(cover, Mm(-85), Mm(kTravelBottom_mm));
  {
    // Lifted to the pin's height, carried to 70 mm in front of its goal (in front of the
    // cover's front panel), slid backwards onto the pin.
    const Vector3d goal = pendulum.X_WP_assembled.translation();
    const Vector3d staging = goal - MmPoint(0, 70, 0);
    Motion motion(pendulum.X_WP_start);
    motion.To(WithZ(pendulum.X_WP_start.translation(), goal.z()), kInsertSpeed_m_s)
        .To(staging, kTransferSpeed_m_s)
        .To(goal, kInsertSpeed_m_s);
    pendulum.keyframes = motion.Done(pendulum.X_WP_assembled);
  }
  design.parts = {base, pillar_left, pillar_right, post_left, post_right, pivot, bar, pendulum, cover};
  for (const ScenePartDesign& part : design.parts) RequireClosed(part);
  return design;
}

void WriteSceneFolder(const SceneDesign& design, const std::string& directory) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(fs::path(directory) / "meshes", error);
  if (error) throw Error(directory + ": cannot create folder: " + error.message());
  for (const ScenePartDesign& part : design.parts) {
    RequireClosed(part);
    parts::WriteBinaryStl(Scaled(part.mesh_P, kMmPerM),
                          (fs::path(directory) / "meshes" / (part.id + ".stl")).string());
  }
  WriteFileAtomically((fs::path(directory) / "scene.yaml").string(), SceneYaml(design, directory));
  WriteFileAtomically((fs::path(directory) / "keyframes.yaml").string(), KeyframesYaml(design));
}

}  // namespace asmv::scenegen
