#pragma once
// Offscreen rendering of a snapshot: triangle meshes in the world frame, each with a colour
// and an id, seen by a pinhole camera. Two outputs: a shaded RGB image (headlight Lambert
// shading plus ambient, feature and silhouette edges) and an id buffer (each object in one
// flat colour that decodes back to its id). The rasterizer behind it (OSMesa, in
// sim/render/osmesa/) is hidden: nothing here names OpenGL.
//
// Frames: W world; C the camera (x right, y up in the image, looking along +z of C, which is
// the direction from the eye to the target). Lengths in metres, angles in radians.
//
// Pixels: (x, y) with x from the left and y from the top of the image, pixel (x, y) covering
// [x, x + 1) x [y, y + 1). A point with camera coordinates (x_C, y_C, z_C), z_C > 0, lands at
//   u = width / 2 + f * x_C / z_C,   v = height / 2 - f * y_C / z_C,
//   f = (height / 2) / tan(vertical_fov / 2)
// (square pixels, the horizontal field of view follows from the aspect ratio).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "parts/mesh.h"
#include "tools/base/constants.h"

namespace asmv::render {

/// An 8-bit sRGB colour.
struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

/// Ids an object may have: 0 <= id < kMaxObjectId (the id buffer holds 24 bits).
inline constexpr int kMaxObjectId = (1 << 24) - 1;

/// One object of a snapshot.
struct RenderObject {
  int id = 0;        ///< what the id buffer says where the object is seen, in [0, kMaxObjectId)
  std::string name;  ///< for messages (a part id, "workstation", a link name)
  Rgb colour;
  /// Triangles in W, metres. Counter-clockwise seen from outside for closed meshes; open or
  /// inconsistently oriented meshes are drawn too (both sides are lit).
  parts::TriangleMesh mesh_W;
};

/// What is drawn: a list of objects in W and the colour behind them.
struct RenderScene {
  std::vector<RenderObject> objects;
  Rgb background{255, 255, 255};
};

/// A pinhole camera in W.
struct Camera {
  Eigen::Vector3d eye_W = Eigen::Vector3d(1, 1, 1);    ///< the centre of projection
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();  ///< seen at the image centre
  /// The image's up direction is the part of this perpendicular to the viewing direction.
  Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();
  double vertical_fov_rad = 40.0 * kRadPerDeg;  ///< full angle, in (0, pi)
};

/// The direction the camera looks along when it frames a box on its own: from the front
/// right (+x, +y) and above, down towards -x, -y, -z. In the shipped scenes the robot
/// stands at the world origin and the product about 0.5 m along +y, so the product is seen
/// from the side away from the robot.
/// The vertical field of view of pictures unless one is given, rad.
inline constexpr double kDefaultVerticalFovRad = 40.0 * kRadPerDeg;

inline const Eigen::Vector3d kDefaultViewDirection_W = Eigen::Vector3d(-0.6, -1.0, -0.8);

/// Image width and height in pixels.
struct ImageSize {
  int width = 640;
  int height = 480;
};

/// The camera that looks along `direction_W` at the centre of `box_W` from far enough that
/// the box's bounding sphere fits the image of `size` (both fields of view), with
/// `vertical_fov_rad`. Up is +z of W, or +y of W when the direction is within 1 degree of
/// vertical. An empty box frames the unit cube at the origin. Throws asmv::Error for a zero
/// or non-finite direction, a field of view outside (0, pi) or a non-positive size.
Camera FrameBox(const Eigen::AlignedBox3d& box_W, const Eigen::Vector3d& direction_W,
                const ImageSize& size, double vertical_fov_rad = kDefaultVerticalFovRad);

/// The bounding box of every vertex of the scene's objects (empty for no vertices).
Eigen::AlignedBox3d BoundingBox(const RenderScene& scene);

/// How the shaded image is drawn.
struct ShadeOptions {
  /// Intensity = ambient + diffuse * |cos(angle between the normal and the line of sight)|:
  /// a headlight at the eye, both sides of a face lit alike.
  double ambient = 0.35;
  double diffuse = 0.65;
  /// Draw edges: every open or non-manifold edge, every edge whose faces meet at more than
  /// feature_angle_rad, and every silhouette edge (one face towards the eye, one away).
  bool edges = true;
  /// Also the crease angle: across smaller angles the shading is smooth.
  double feature_angle_rad = 30.0 * kRadPerDeg;
  Rgb edge_colour{40, 40, 40};
  /// Each pixel is the mean of supersample x supersample samples (antialiasing), 1 for none;
  /// reduced as needed to stay within the rasterizer's largest image. In [1, 4].
  int supersample = 2;
};

/// An RGB image, 8 bits per channel: rgb[3 * (y * width + x) + c], row 0 at the top.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  Rgb At(int x, int y) const;
};

/// The object seen at each pixel: ids[y * width + x], row 0 at the top; kNoObject where only
/// the background is seen.
struct IdImage {
  static constexpr int kNoObject = -1;
  int width = 0;
  int height = 0;
  std::vector<int> ids;
  int At(int x, int y) const { return ids[static_cast<size_t>(y) * width + x]; }
};

namespace internal {
class Rasterizer;
}

/// Renders snapshots offscreen. Holds the rasterizer's context, so a sequence of frames is
/// cheaper with one Renderer than with one per frame; use one from one thread at a time. The
/// same input gives the same pixels on the same machine.
class Renderer {
 public:
  /// Makes the offscreen context (OSMesa). Throws asmv::Error when it cannot be made.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// The largest image the rasterizer draws in one pass, in pixels.
  ImageSize max_size() const;
  /// Throws asmv::Error when the width or height is outside [1, max_size()].
  void CheckSize(const ImageSize& size) const;

  /// The shaded image. Throws asmv::Error for a size outside [1, max_size()], an invalid
  /// camera (eye at the target, up along the viewing direction, a field of view outside
  /// (0, pi), a non-finite value), a non-finite vertex, an object id outside
  /// [0, kMaxObjectId) or a triangle index outside its mesh.
  Image Render(const RenderScene& scene, const Camera& camera, const ImageSize& size,
               const ShadeOptions& options = {});

  /// The id buffer: each object in one flat colour (no lighting, edges or antialiasing),
  /// decoded back to RenderObject::id per pixel. Throws as Render does.
  IdImage RenderIds(const RenderScene& scene, const Camera& camera, const ImageSize& size);

 private:
  std::unique_ptr<internal::Rasterizer> rasterizer_;
};

/// The colour an id buffer is drawn with for an object id: id + 1 as 24 bits, red the high
/// byte (the background, black, is kNoObject).
Rgb IdColour(int id);
/// The inverse of IdColour; kNoObject for black.
int IdOfColour(const Rgb& colour);

}  // namespace asmv::render
