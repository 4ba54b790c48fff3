// The renderer's own part: camera, projection, lighting, edges, supersampling and id colours,
// in double precision; the rasterizer (sim/render/osmesa/) only fills pixels.

#include "sim/render/render.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "sim/render/osmesa/osmesa_rasterizer.h"
#include "sim/render/rasterizer.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"

namespace asmv::render {
namespace {

using internal::DrawList;

// The near plane is at least this fraction of the far one: the depth buffer's 24 bits then
// resolve far * 2^-24 * 1000, about 0.1 mm at 2 m.
constexpr double kNearOverFar = 1e-3;
// The far plane lies this much (as a fraction) behind the farthest vertex, the near plane as
// much in front of the nearest, so that no vertex is clipped by rounding.
constexpr double kDepthMargin = 0.01;
// An up direction within this sine of the viewing direction leaves the image's up undefined.
constexpr double kMinUpSine = 1e-6;
// A box framed by FrameBox is taken at least this radius (metres), so that a single point
// still gives a camera away from it.
constexpr double kMinFramedRadius_m = 1e-3;
// FrameBox switches its up direction from +z to +y this close (1 degree) to vertical.
constexpr double kVerticalCosine = 0.99984769515639127;  // cos(1 deg)

// The camera frame C of the header: x right, y up, z along the line of sight; rows of R_CW.
struct CameraFrame {
  Eigen::Matrix3d R_CW;
  Eigen::Vector3d p_WE_W;  // the eye
  double focal = 0;        // tan(vertical_fov / 2)^-1
  Eigen::Vector3d ToCamera(const Eigen::Vector3d& p_W) const { return R_CW * (p_W - p_WE_W); }
};

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

std::string Triple(const Eigen::Vector3d& v) {
  return "(" + Shortest(v.x()) + ", " + Shortest(v.y()) + ", " + Shortest(v.z()) + ")";
}

void CheckFov(double vertical_fov_rad) {
  if (!(vertical_fov_rad > 0 && vertical_fov_rad < kPi)) {
    throw Error("render: vertical field of view " + Shortest(vertical_fov_rad * kDegPerRad) +
                " degrees: expected more than 0 and less than 180");
  }
}

CameraFrame FrameOf(const Camera& camera) {
  if (!Finite(camera.eye_W) || !Finite(camera.target_W) || !Finite(camera.up_W)) {
    throw Error("render: camera eye " + Triple(camera.eye_W) + ", target " +
                Triple(camera.target_W) + ", up " + Triple(camera.up_W) +
                ": every value must be finite");
  }
  CheckFov(camera.vertical_fov_rad);
  const Eigen::Vector3d forward = camera.target_W - camera.eye_W;
  if (forward.norm() == 0) {
    throw Error("render: camera eye and target are the same point " + Triple(camera.eye_W));
  }
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d side = z.cross(camera.up_W);
  if (!(side.norm() > kMinUpSine * camera.up_W.norm())) {
    throw Error("render: camera up " + Triple(camera.up_W) +
                " is zero or along the viewing direction " + Triple(z));
  }
  const Eigen::Vector3d x = side.normalized();
  const Eigen::Vector3d y = x.cross(z);
  CameraFrame frame;
  frame.R_CW.row(0) = x.transpose();
  frame.R_CW.row(1) = y.transpose();
  frame.R_CW.row(2) = z.transpose();
  frame.p_WE_W = camera.eye_W;
  frame.focal = 1.0 / std::tan(camera.vertical_fov_rad / 2);
  return frame;
}

// One object in the camera frame, checked.
struct CameraMesh {
  std::vector<Eigen::Vector3d> p_C;
  std::vector<Eigen::Vector3i> triangles;
};

std::vector<CameraMesh> ToCamera(const RenderScene& scene, const CameraFrame& frame) {
  std::vector<CameraMesh> meshes;
  meshes.reserve(scene.objects.size());
  for (const RenderObject& object : scene.objects) {
    if (object.id < 0 || object.id >= kMaxObjectId) {
      throw Error("render: object '" + object.name + "' has id " + std::to_string(object.id) +
                  ": expected 0 <= id < " + std::to_string(kMaxObjectId));
    }
    CameraMesh mesh;
    mesh.p_C.reserve(object.mesh_W.vertices.size());
    for (const Eigen::Vector3d& p_W : object.mesh_W.vertices) {
      if (!Finite(p_W)) {
        throw Error("render: object '" + object.name + "' has a non-finite vertex " + Triple(p_W));
      }
      mesh.p_C.push_back(frame.ToCamera(p_W));
    }
    const int n = static_cast<int>(object.mesh_W.vertices.size());
    for (const Eigen::Vector3i& t : object.mesh_W.triangles) {
      if (t.minCoeff() < 0 || t.maxCoeff() >= n) {
        throw Error("render: object '" + object.name + "' has a triangle (" + std::to_string(t[0]) +
                    ", " + std::to_string(t[1]) + ", " + std::to_string(t[2]) + ") outside its " +
                    std::to_string(n) + " vertices");
      }
    }
    mesh.triangles = object.mesh_W.triangles;
    meshes.push_back(std::move(mesh));
  }
  return meshes;
}

// The OpenGL projection (column-major) for the frame's field of view, the image's aspect and
// a depth range that holds every vertex in front of the eye.
std::array<float, 16> Projection(const CameraFrame& frame, const ImageSize& size,
                                 const std::vector<CameraMesh>& meshes) {
  double z_min = INFINITY;
  double z_max = -INFINITY;
  for (const CameraMesh& mesh : meshes) {
    for (const Eigen::Vector3d& p : mesh.p_C) {
      z_min = std::min(z_min, p.z());
      z_max = std::max(z_max, p.z());
    }
  }
  double far = 1.0;  // nothing in front of the eye: any range clips everything
  double near = far * kNearOverFar;
  if (z_max > 0) {
    far = z_max * (1 + kDepthMargin);
    near = std::max(z_min * (1 - kDepthMargin), far * kNearOverFar);
  }
  const double aspect = static_cast<double>(size.width) / size.height;
  std::array<float, 16> m{};
  m[0] = static_cast<float>(frame.focal / aspect);
  m[5] = static_cast<float>(frame.focal);
  m[10] = static_cast<float>((far + near) / (near - far));
  m[11] = -1.0f;
  m[14] = static_cast<float>(2 * far * near / (near - far));
  return m;
}

// OpenGL's camera frame looks along -z.
void PushPosition(const Eigen::Vector3d& p_C, std::vector<float>& out) {
  out.push_back(static_cast<float>(p_C.x()));
  out.push_back(static_cast<float>(p_C.y()));
  out.push_back(static_cast<float>(-p_C.z()));
}

void PushColour(const Rgb& c, std::vector<std::uint8_t>& out) {
  out.push_back(c.r);
  out.push_back(c.g);
  out.push_back(c.b);
}

std::uint8_t Scaled(std::uint8_t channel, double intensity) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(channel * intensity), 0L, 255L));
}

// Unnormalised face normals (twice the area), in C.
std::vector<Eigen::Vector3d> FaceNormals(const CameraMesh& mesh) {
  std::vector<Eigen::Vector3d> normals;
  normals.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    normals.push_back((mesh.p_C[t[1]] - mesh.p_C[t[0]]).cross(mesh.p_C[t[2]] - mesh.p_C[t[0]]));
  }
  return normals;
}

// The faces at each vertex, in face order.
std::vector<std::vector<int>> VertexFaces(const CameraMesh& mesh) {
  std::vector<std::vector<int>> faces(mesh.p_C.size());
  for (int f = 0; f < static_cast<int>(mesh.triangles.size()); ++f) {
    for (int c = 0; c < 3; ++c) {
      // A corner repeated in one degenerate triangle counts once.
      std::vector<int>& list = faces[mesh.triangles[f][c]];
      if (list.empty() || list.back() != f) list.push_back(f);
    }
  }
  return faces;
}

// Adds the object's lit triangles: each corner's normal is the area-weighted mean of the
// normals at its vertex within the crease angle of its own face (smooth across small angles,
// sharp across features), lit by a headlight at the eye.
void AddShadedTriangles(const CameraMesh& mesh, const Rgb& colour, const ShadeOptions& options,
                        const std::vector<Eigen::Vector3d>& normals, DrawList& list) {
  const std::vector<std::vector<int>> vertex_faces = VertexFaces(mesh);
  const double cos_crease = std::cos(options.feature_angle_rad);
  for (int f = 0; f < static_cast<int>(mesh.triangles.size()); ++f) {
    if (normals[f].norm() == 0) continue;  // covers no pixel
    const Eigen::Vector3d n_f = normals[f].normalized();
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.triangles[f][c];
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int g : vertex_faces[v]) {
        const double length = normals[g].norm();
        if (length > 0 && n_f.dot(normals[g]) >= cos_crease * length) sum += normals[g];
      }
      const Eigen::Vector3d n = sum.normalized();
      const Eigen::Vector3d& p = mesh.p_C[v];
      const double p_norm = p.norm();
      const double cosine = p_norm > 0 ? std::abs(n.dot(p)) / p_norm : 1.0;
      const double intensity = options.ambient + options.diffuse * cosine;
      PushPosition(p, list.triangle_positions);
      PushColour(
          {Scaled(colour.r, intensity), Scaled(colour.g, intensity), Scaled(colour.b, intensity)},
          list.triangle_colours);
    }
  }
}

// Adds the object's open, non-manifold, feature and silhouette edges. Vertices are shared by
// index (meshes are imported with identical vertices joined).
void AddEdges(const CameraMesh& mesh, const ShadeOptions& options,
              const std::vector<Eigen::Vector3d>& normals, DrawList& list) {
  std::vector<std::tuple<int, int, int>> edge_faces;  // (lower vertex, higher vertex, face)
  for (int f = 0; f < static_cast<int>(mesh.triangles.size()); ++f) {
    if (normals[f].norm() == 0) continue;
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.triangles[f][c];
      const int b = mesh.triangles[f][(c + 1) % 3];
      edge_faces.emplace_back(std::min(a, b), std::max(a, b), f);
    }
  }
  std::sort(edge_faces.begin(), edge_faces.end());
  const double cos_feature = std::cos(options.feature_angle_rad);
  for (size_t begin = 0; begin < edge_faces.size();) {
    const auto [a, b, first_face] = edge_faces[begin];
    size_t end = begin + 1;
    while (end < edge_faces.size() && std::get<0>(edge_faces[end]) == a &&
           std::get<1>(edge_faces[end]) == b) {
      ++end;
    }
    bool draw = end - begin != 2;
    if (!draw) {
      const Eigen::Vector3d& n1 = normals[first_face];
      const Eigen::Vector3d& n2 = normals[std::get<2>(edge_faces[begin + 1])];
      const Eigen::Vector3d midpoint = (mesh.p_C[a] + mesh.p_C[b]) / 2;
      const bool feature = n1.dot(n2) < cos_feature * n1.norm() * n2.norm();
      const bool silhouette = (n1.dot(midpoint) < 0) != (n2.dot(midpoint) < 0);
      draw = feature || silhouette;
    }
    if (draw) {
      PushPosition(mesh.p_C[a], list.line_positions);
      PushPosition(mesh.p_C[b], list.line_positions);
      PushColour(options.edge_colour, list.line_colours);
      PushColour(options.edge_colour, list.line_colours);
    }
    begin = end;
  }
}

void CheckShadeOptions(const ShadeOptions& options) {
  if (!(options.ambient >= 0 && options.diffuse >= 0 && std::isfinite(options.ambient) &&
        std::isfinite(options.diffuse))) {
    throw Error("render: ambient " + Shortest(options.ambient) + " and diffuse " +
                Shortest(options.diffuse) + " must be finite and not negative");
  }
  if (!(options.feature_angle_rad >= 0 && options.feature_angle_rad <= kPi)) {
    throw Error("render: feature angle " + Shortest(options.feature_angle_rad * kDegPerRad) +
                " degrees: expected 0 to 180");
  }
  if (options.supersample < 1 || options.supersample > 4) {
    throw Error("render: supersample " + std::to_string(options.supersample) + ": expected 1 to 4");
  }
}

// The mean of each factor x factor block, rounded to nearest.
std::vector<std::uint8_t> Downsample(const std::vector<std::uint8_t>& rgb, const ImageSize& size,
                                     int factor) {
  if (factor == 1) return rgb;
  const size_t wide = static_cast<size_t>(size.width) * factor;
  const int samples = factor * factor;
  std::vector<std::uint8_t> out(3 * static_cast<size_t>(size.width) * size.height);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < factor; ++dy) {
          for (int dx = 0; dx < factor; ++dx) {
            sum += rgb[3 * ((static_cast<size_t>(y) * factor + dy) * wide + x * factor + dx) + c];
          }
        }
        out[3 * (static_cast<size_t>(y) * size.width + x) + c] =
            static_cast<std::uint8_t>((sum + samples / 2) / samples);
      }
    }
  }
  return out;
}

}  // namespace

Rgb Image::At(int x, int y) const {
  const size_t i = 3 * (static_cast<size_t>(y) * width + x);
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

Rgb IdColour(int id) {
  const int v = id + 1;
  return {static_cast<std::uint8_t>((v >> 16) & 0xff), static_cast<std::uint8_t>((v >> 8) & 0xff),
          static_cast<std::uint8_t>(v & 0xff)};
}

int IdOfColour(const Rgb& colour) { return ((colour.r << 16) | (colour.g << 8) | colour.b) - 1; }

Eigen::AlignedBox3d BoundingBox(const RenderScene& scene) {
  Eigen::AlignedBox3d box;
  for (const RenderObject& object : scene.objects) {
    for (const Eigen::Vector3d& p : object.mesh_W.vertices) box.extend(p);
  }
  return box;
}

Camera FrameBox(const Eigen::AlignedBox3d& box_W, const Eigen::Vector3d& direction_W,
                const ImageSize& size, double vertical_fov_rad) {
  if (!Finite(direction_W) || direction_W.norm() == 0) {
    throw Error("render: view direction " + Triple(direction_W) +
                ": expected a finite, non-zero vector");
  }
  CheckFov(vertical_fov_rad);
  if (size.width < 1 || size.height < 1) {
    throw Error("render: image size " + std::to_string(size.width) + "x" +
                std::to_string(size.height) + ": width and height must be positive");
  }
  const Eigen::AlignedBox3d box =
      box_W.isEmpty() ? Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones())
                      : box_W;
  const double radius = std::max(box.diagonal().norm() / 2, kMinFramedRadius_m);
  const double tan_vertical = std::tan(vertical_fov_rad / 2);
  const double tan_horizontal = tan_vertical * size.width / size.height;
  // The sphere fits when its angular radius seen from the eye is within the narrower half
  // field of view: distance = radius / sin(half angle).
  const double half = std::atan(std::min(tan_vertical, tan_horizontal));
  const Eigen::Vector3d d = direction_W.normalized();
  Camera camera;
  camera.target_W = box.center();
  camera.eye_W = box.center() - d * (radius / std::sin(half));
  camera.up_W =
      std::abs(d.z()) > kVerticalCosine ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  camera.vertical_fov_rad = vertical_fov_rad;
  return camera;
}

Renderer::Renderer() : rasterizer_(internal::MakeOsmesaRasterizer()) {}

Renderer::~Renderer() = default;

ImageSize Renderer::max_size() const { return rasterizer_->max_size(); }

void Renderer::CheckSize(const ImageSize& size) const {
  const ImageSize max = max_size();
  if (size.width < 1 || size.height < 1 || size.width > max.width || size.height > max.height) {
    throw Error("render: image size " + std::to_string(size.width) + "x" +
                std::to_string(size.height) + ": width must be in [1, " +
                std::to_string(max.width) + "] and height in [1, " + std::to_string(max.height) +
                "] pixels");
  }
}

Image Renderer::Render(const RenderScene& scene, const Camera& camera, const ImageSize& size,
                       const ShadeOptions& options) {
  const ImageSize max = max_size();
  CheckSize(size);
  CheckShadeOptions(options);
  const CameraFrame frame = FrameOf(camera);
  const std::vector<CameraMesh> meshes = ToCamera(scene, frame);
  const int factor = std::max(
      1, std::min({options.supersample, max.width / size.width, max.height / size.height}));

  DrawList list;
  list.width = size.width * factor;
  list.height = size.height * factor;
  list.projection = Projection(frame, size, meshes);
  list.background = scene.background;
  list.line_width = static_cast<float>(factor);
  for (size_t i = 0; i < meshes.size(); ++i) {
    const std::vector<Eigen::Vector3d> normals = FaceNormals(meshes[i]);
    AddShadedTriangles(meshes[i], scene.objects[i].colour, options, normals, list);
    if (options.edges) AddEdges(meshes[i], options, normals, list);
  }
  Image image;
  image.width = size.width;
  image.height = size.height;
  image.rgb = Downsample(rasterizer_->Draw(list), size, factor);
  return image;
}

IdImage Renderer::RenderIds(const RenderScene& scene, const Camera& camera, const ImageSize& size) {
  CheckSize(size);
  const CameraFrame frame = FrameOf(camera);
  const std::vector<CameraMesh> meshes = ToCamera(scene, frame);

  DrawList list;
  list.width = size.width;
  list.height = size.height;
  list.projection = Projection(frame, size, meshes);
  list.background = IdColour(IdImage::kNoObject);
  list.flat = true;
  std::vector<int> ids;
  for (size_t i = 0; i < meshes.size(); ++i) {
    const Rgb colour = IdColour(scene.objects[i].id);
    ids.push_back(scene.objects[i].id);
    for (const Eigen::Vector3i& t : meshes[i].triangles) {
      for (int c = 0; c < 3; ++c) {
        PushPosition(meshes[i].p_C[t[c]], list.triangle_positions);
        PushColour(colour, list.triangle_colours);
      }
    }
  }
  std::sort(ids.begin(), ids.end());
  const std::vector<std::uint8_t> rgb = rasterizer_->Draw(list);
  IdImage image;
  image.width = size.width;
  image.height = size.height;
  image.ids.resize(static_cast<size_t>(size.width) * size.height);
  for (size_t i = 0; i < image.ids.size(); ++i) {
    const int id = IdOfColour({rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]});
    // Flat colours without blending come back exactly: anything else is a rasterizer fault.
    ASMV_CHECK(id == IdImage::kNoObject || std::binary_search(ids.begin(), ids.end(), id));
    image.ids[i] = id;
  }
  return image;
}

}  // namespace asmv::render
