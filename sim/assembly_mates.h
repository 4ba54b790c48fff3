#pragma once
// Mates of a scene from its assembled model: the assembled poses of exported parts read from
// a file (format: docs/formats.md, "Assembled poses file"), and the mate frames that contact
// inference (parts/mate_inference.h) finds between parts at their assembled poses.
//
// Frames: W world, A the assembly frame of a poses file, P a part, F a mate frame.

#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "parts/mate_inference.h"
#include "sim/scene.h"

namespace asmv::sim {

/// Reads an assembled poses file (YAML or JSON): a map from a part id or a mesh file name to
/// the part's pose X_AP in the assembly frame, as a scene pose ({position, rpy_deg} or
/// {position, quaternion}), as [x, y, z, rx, ry, rz] (radians, R = Rz(rz) Ry(ry) Rx(rx)), or
/// as a map with `final_state` in that form (ASAP's config.json; other keys are ignored).
/// Positions are in units of `metres_per_unit` metres. Throws asmv::Error with
/// file:line:column for a file that is not such a map, a malformed pose, a key given twice.
std::map<std::string, Eigen::Isometry3d> LoadAssembledPoses(const std::string& path,
                                                             double metres_per_unit);

/// One inferred mate as written into a scene.
struct SceneMate {
  parts::InferredMate mate;  ///< indices are Scene::parts indices; X_AF is X_WF
  std::string carrier;       ///< part ids
  std::string placed;
  std::string reference_frame;  ///< frame names: on the carrier, and on the placed part
  std::string alignment_frame;
};

/// Infers the mates of the scene's parts at their assembled poses (parts without one take no
/// part) and adds their frames: a reference frame `mate_<placed>` on the carrier and an
/// alignment frame `on_<carrier>` on the placed part, both at the mate frame, so that they
/// coincide at the assembled poses. Returns the mates in pair order. Throws asmv::Error
/// naming the part when a frame of that name is there already.
std::vector<SceneMate> AddInferredMates(Scene& scene,
                                        const parts::MateInferenceOptions& options = {});

/// One line of evidence: "carrier -> placed: coaxial, contact 12.3 cm^2, axis [0, 0, 1] at
/// [x, y, z] mm, gap max 0.05 mean 0.05 mm, radius 4 mm", lengths in `unit`; a clearance fit
/// ends "clearance fit: shaft radius 4.5, bore radius 5, clearance 0.5, axis offset 0.001 mm,
/// facing 2.8 cm^2" (a fit with no contact within the gap has contact 0).
std::string DescribeMate(const SceneMate& mate, LengthUnit unit);

}  // namespace asmv::sim
