#pragma once
// Named mate frames on a part or on the workstation.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>

namespace asmv::parts {

/// What a mate frame is for. At release, an alignment frame of the released part is
/// snapped onto a reference frame (of the workstation or of a part already placed) that
/// it lines up with.
enum class FrameRole {
  kReference,  ///< something mates onto it (a hole's axis, a seat)
  kAlignment,  ///< it mates onto a reference (a peg's axis)
};

/// A named frame F on a part (or workstation) P.
struct MateFrame {
  std::string name;
  FrameRole role = FrameRole::kReference;
  /// Pose of F in the part frame P (metres).
  Eigen::Isometry3d X_PF = Eigen::Isometry3d::Identity();
};

/// "reference" or "alignment", as written in scene files.
inline std::string_view FrameRoleName(FrameRole role) {
  return role == FrameRole::kReference ? "reference" : "alignment";
}

/// The role named `name` ("reference" or "alignment"), or nullopt for any other text.
inline std::optional<FrameRole> ParseFrameRole(std::string_view name) {
  if (name == "reference") return FrameRole::kReference;
  if (name == "alignment") return FrameRole::kAlignment;
  return std::nullopt;
}

}  // namespace asmv::parts
