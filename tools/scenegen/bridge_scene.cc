// The bridge scene (scenes/bridge/README.md explains the design): two posts, a beam resting
// on both but located by the first only, and a tower standing beside the second post.

#include <string>
#include <utility>
#include <vector>

#include "parts/shapes.h"
#include "tools/base/number_format.h"
#include "tools/scenegen/design_internal.h"
#include "tools/scenegen/shipped_scenes.h"

namespace asmv::scenegen {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using parts::FrameRole;
using parts::MateFrame;

constexpr double kAluminium_kg_m3 = 2700;

// An aluminium box of `size_mm` standing on its bottom face, the part frame at the bottom
// centre; its collision shape is the same box, exactly. Start and goal keep the world's
// axes; the taught order (paper_name) and the keyframes are filled in later.
ScenePartDesign AluminiumBox(const std::string& id, const std::string& description,
                             const Vector3d& size_mm, const Isometry3d& X_WP_start,
                             const Isometry3d& X_WP_assembled, std::vector<MateFrame> frames,
                             const Isometry3d& X_PG) {
  return ScenePartDesign{
      .id = id,
      .paper_name = {},
      .description = description,
      .mesh_P =
          parts::TransformMesh(At(0, 0, size_mm.z() / 2),
                               parts::MakeBox(MmPoint(size_mm.x(), size_mm.y(), size_mm.z()))),
      .collision_shapes = {parts::BoxShape{
          MmPoint(size_mm.x() / 2, size_mm.y() / 2, size_mm.z() / 2), At(0, 0, size_mm.z() / 2)}},
      .density_kg_m3 = kAluminium_kg_m3,
      .X_WP_start = X_WP_start,
      .X_WP_assembled = X_WP_assembled,
      .frames = std::move(frames),
      .X_PG = X_PG,
      .keyframes = {},
  };
}

}  // namespace

SceneDesign MakeBridge() {
  SceneDesign design;
  PlaceWorkstation(design);
  design.name = "bridge";
  // A: on the table midway between the posts, 500 mm in front of the robot base.
  design.workstation_frames = {
      Frame("post_a_seat", FrameRole::kReference, -100, kAssemblyY_mm, 0),
      Frame("post_b_seat", FrameRole::kReference, 100, kAssemblyY_mm, 0),
      Frame("tower_seat", FrameRole::kReference, 100, kAssemblyY_mm + 50, 0)};
  // The second post slides in standing on the table, its top flush under where the beam
  // will lie: a turn about the slide direction by the default 2 degrees would lift a top
  // edge 20 mm x sin(2 deg) = 0.7 mm, past the touch tolerance; 0.5 degrees lifts it 0.17.
  design.release_angle_deg = 0.5;

  // Columns 40 x 40 mm, gripped from above 10 mm below their tops. The posts' grasp closes
  // along y: the fingertips are 25 mm below the top, and the palm (45 to 95 mm above the
  // TCP, 200 mm along the closing direction) is at 135..185 mm above the table.
  ScenePartDesign post_a =
      AluminiumBox("post_a", "column 40 x 40 x 100; the beam is located on its top", {40, 40, 100},
                   At(-250, 300, 0), InAssembly(-100, 0, 0),
                   {Frame("foot", FrameRole::kAlignment, 0, 0, 0),
                    Frame("beam_seat", FrameRole::kReference, 0, 0, 100)},
                   GraspClosingAlongY(0, 0, 90));
  // The same column 200 mm to the right, with no frame for the beam: the beam only rests
  // on it.
  ScenePartDesign post_b =
      AluminiumBox("post_b", "the same column 200 mm to the right; the beam rests on it",
                   {40, 40, 100}, At(240, 300, 0), InAssembly(100, 0, 0),
                   {Frame("foot", FrameRole::kAlignment, 0, 0, 0)}, GraspClosingAlongY(0, 0, 90));
  // The beam lies on both posts' tops, centred between them (x -130..130 in A), located by
  // post_a's top. On post_a alone its centre of mass is 80 mm past post_a's inner edge.
  // Fingertips 1 mm above the table at the pick.
  ScenePartDesign beam = AluminiumBox(
      "beam", "beam 260 x 40 x 20 on both posts' tops, located by post_a's", {260, 40, 20},
      At(-300, 420, 0), InAssembly(0, 0, 100),
      {Frame("on_post_a", FrameRole::kAlignment, -100, 0, 0)}, GraspClosingAlongY(0, 0, 16));
  // The tower stands behind post_b, 10 mm from it along y (the direction the gripper closes
  // on post_b; a finger is 15 mm thick) and 10 mm behind the beam, and rises 60 mm above
  // the beam. Its grasp closes along x, so that its fingers open away from post_b and the
  // beam.
  ScenePartDesign tower =
      AluminiumBox("tower", "column 40 x 40 x 180 standing 10 mm behind post_b", {40, 40, 180},
                   At(330, 430, 0), InAssembly(100, 50, 0),
                   {Frame("foot", FrameRole::kAlignment, 0, 0, 0)}, GraspClosingAlongX(0, 0, 170));

  // Taught motion: every part travels with its lowest point 200 mm above the table, above
  // the finished bridge (the tower's top is at 180 mm).
  constexpr double kTravelBottom_mm = 200;
  post_a.keyframes = VerticalInsertion(post_a, 0, Mm(kTravelBottom_mm));
  beam.keyframes = VerticalInsertion(beam, 0, Mm(kTravelBottom_mm));
  tower.keyframes = VerticalInsertion(tower, 0, Mm(kTravelBottom_mm));
  {
    // Set down on the table 70 mm to the right of its goal (the post 20 mm clear of the
    // beam's end, the palm 20 mm clear of the tower), then slid 70 mm to the left along the
    // table: its path stays under the beam's underside, so a beam already in place would
    // not be in the way of post_b (the gripper holding it from above would).
    const Vector3d goal = post_b.X_WP_assembled.translation();
    const Vector3d slide_start = goal + MmPoint(70, 0, 0);
    const Vector3d start = post_b.X_WP_start.translation();
    Motion motion(post_b.X_WP_start);
    motion.To(WithZ(start, Mm(kTravelBottom_mm)), kTransferSpeed_m_s)
        .To(WithZ(slide_start, Mm(kTravelBottom_mm)), kTransferSpeed_m_s)
        .To(WithZ(slide_start, Mm(kInsertStretch_mm)), kTransferSpeed_m_s)
        .To(slide_start, kInsertSpeed_m_s)
        .To(goal, kInsertSpeed_m_s);
    post_b.keyframes = motion.Done(post_b.X_WP_assembled);
  }
  design.parts = {post_a, post_b, beam, tower};
  for (size_t k = 0; k < design.parts.size(); ++k) {
    design.parts[k].paper_name = "P" + std::to_string(k + 1);
  }
  return design;
}

}  // namespace asmv::scenegen
