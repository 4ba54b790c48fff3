#pragma once
// Snapshots of a scene for the renderer (sim/render/render.h): the workstation, parts at
// given poses and the robot at a joint configuration, as triangle meshes in the world frame
// W, with a colour per part from a fixed palette and ids that say what each object is.
//
// Frames: W world, P a part, R the robot base, L a robot link, S a URDF shape in its link.
// Lengths in metres, joint values in radians (metres for prismatic joints).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "parts/convex_decomposition.h"
#include "parts/mesh.h"
#include "robots/kinematics.h"
#include "sim/render/render.h"
#include "sim/scene.h"

namespace asmv::render {

/// Ids of a snapshot's objects: a part's is its index in Scene::parts (below
/// kWorkstationId), the workstation's kWorkstationId, robot link l's kRobotLinkId + l (l
/// indexes RobotModel::links()).
inline constexpr int kWorkstationId = 1 << 22;
inline constexpr int kRobotLinkId = 1 << 23;

/// Colours: parts cycle through a fixed palette of nine (Tableau's, without its orange) by
/// their index in Scene::parts; a highlighted part is orange; the workstation light grey,
/// the robot mid grey.
Rgb PartColour(int scene_part);
inline constexpr Rgb kHighlightColour{255, 127, 14};
inline constexpr Rgb kWorkstationColour{214, 214, 208};
inline constexpr Rgb kRobotColour{150, 156, 162};

/// A robot's drawable geometry, made once for any number of configurations: the chain from
/// the model's root link R to the scene's TCP link, and every link with geometry as one mesh
/// in its link frame L: its visual shapes, or its collision shapes where it has no visual
/// shape or a visual mesh file was not found.
struct RobotGeometry {
  std::shared_ptr<const robots::KinematicChain> chain;
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();  ///< the base in W
  struct LinkMesh {
    int link = 0;  ///< index into RobotModel::links()
    std::string name;
    parts::TriangleMesh mesh_L;
  };
  std::vector<LinkMesh> links;
};

/// The geometry of the scene's robot (its model, or the URDF read again when the scene holds
/// none). Boxes are exact, cylinders and spheres tessellated. Throws asmv::Error naming the
/// URDF when it or a mesh cannot be read, or the TCP link is unknown.
RobotGeometry MakeRobotGeometry(const sim::SceneRobot& robot);

/// The robot's links at chain joint values q (base to TCP, KinematicChain order), the other
/// joints at their defaults; each link one object (id kRobotLinkId + link, colour
/// kRobotColour). Throws asmv::Error naming the URDF when q has the wrong size or a
/// non-finite value.
std::vector<RenderObject> RobotObjects(const RobotGeometry& robot, const Eigen::VectorXd& q);

/// What a snapshot shows.
struct SceneView {
  /// X_WP of each part, in Scene::parts order; a part without a pose is left out. Empty:
  /// no part.
  std::vector<std::optional<Eigen::Isometry3d>> X_WP;
  /// Index into Scene::parts of the part drawn in kHighlightColour, or -1.
  int highlight = -1;
  bool workstation = true;
  /// Drawn at `q` when set (MakeRobotGeometry of the scene's robot).
  std::shared_ptr<const RobotGeometry> robot;
  Eigen::VectorXd q;
};

/// The snapshot: the workstation (its table box or mesh), then the parts with a pose in
/// Scene::parts order (each part's mesh, loaded with the scene), then the robot's links.
/// Throws asmv::Error naming the scene when X_WP has neither zero nor one entry per part,
/// when the highlight is not a part with a pose, when a posed part's mesh was not loaded,
/// and as RobotObjects does.
RenderScene SceneSnapshot(const sim::Scene& scene, const SceneView& view);

/// The camera of pictures showing `box_W`: `given` (a scene's `camera`; a direction frames
/// the box) when set, else FrameBox along kDefaultViewDirection_W; `vertical_fov_rad` unless
/// `given` has one.
Camera SceneCameraFraming(const std::optional<sim::SceneCamera>& given,
                          const Eigen::AlignedBox3d& box_W, const ImageSize& size,
                          double vertical_fov_rad);

/// Where each part stands once assembled, in Scene::parts order.
struct AssembledPoses {
  std::vector<Eigen::Isometry3d> X_WP;
  /// The poses come from the replay of the scene's trace (its final, snapped poses), because
  /// the scene does not give an assembled pose for every part.
  bool from_replay = false;
};

/// The scene's assembled poses when it gives one for every part; otherwise the final poses
/// of the replay of its trace (sim::RunPlanPipeline, with `decomposition` for the parts'
/// collision shapes). Throws asmv::Error as RunPlanPipeline does (a scene without a trace,
/// an unusable replay).
AssembledPoses FindAssembledPoses(const std::shared_ptr<const sim::Scene>& scene,
                                  const parts::DecompositionOptions& decomposition = {});

}  // namespace asmv::render
