// The renderer judged without stored pixels: where objects appear in the id buffer against
// the pinhole projection of the header (computed here on its own), occlusion, empty and
// averted views, the headlight's Lambert shading against its formula, edges, determinism
// and bad input.

#include "sim/render/render.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "parts/shapes.h"
#include "sim/render/png_file.h"
#include "tests/test_support.h"
#include "tools/base/constants.h"

namespace asmv::render {
namespace {

using ::asmv::testing::ExpectError;
using Eigen::Vector3d;

// A pixel is drawn when its centre lies inside a triangle; the rasterizer's single-precision
// transform may move a triangle's edge by a small fraction of a pixel, so a pixel centre may
// lie up to half a pixel outside the exact projection.
constexpr double kRasterTolerance_px = 0.5;
// Shaded colours: 8-bit rounding of the lit colour, interpolation across a face and the
// headlight's angle varying over a small face far away move a channel by at most this.
constexpr int kShadeTolerance = 3;

RenderObject Box(int id, const Vector3d& centre, const Vector3d& size, Rgb colour = {200, 60, 30}) {
  return {
      id, "box " + std::to_string(id), colour,
      parts::TransformMesh(Eigen::Isometry3d(Eigen::Translation3d(centre)), parts::MakeBox(size))};
}

// The header's projection, from the camera's basis built here: x right = forward x up,
// y = x cross forward (up in the image).
Eigen::Vector2d Project(const Camera& camera, const ImageSize& size, const Vector3d& p_W) {
  const Vector3d forward = (camera.target_W - camera.eye_W).normalized();
  const Vector3d right = forward.cross(camera.up_W).normalized();
  const Vector3d up = right.cross(forward);
  const Vector3d d = p_W - camera.eye_W;
  const double z = d.dot(forward);
  EXPECT_GT(z, 0) << "the test projects only points in front of the eye";
  const double f = size.height / 2.0 / std::tan(camera.vertical_fov_rad / 2);
  return {size.width / 2.0 + f * d.dot(right) / z, size.height / 2.0 - f * d.dot(up) / z};
}

// The rectangle holding the projections of the 8 corners of the object's world box.
Eigen::AlignedBox2d ProjectedBox(const Camera& camera, const ImageSize& size,
                                 const RenderObject& object) {
  Eigen::AlignedBox3d box;
  for (const Vector3d& p : object.mesh_W.vertices) box.extend(p);
  Eigen::AlignedBox2d rectangle;
  for (int corner = 0; corner < 8; ++corner) {
    rectangle.extend(
        Project(camera, size, box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner))));
  }
  return rectangle;
}

std::map<int, int> PixelCounts(const IdImage& image) {
  std::map<int, int> counts;
  for (int id : image.ids) ++counts[id];
  return counts;
}

Camera ObliqueCamera() {
  Camera camera;
  camera.eye_W = Vector3d(0.4, -1.6, 0.9);
  camera.target_W = Vector3d(0.05, 0.0, 0.1);
  camera.vertical_fov_rad = 45 * kRadPerDeg;
  return camera;
}

TEST(RenderTest, EachVisibleObjectCoversPixelsOnlyInsideItsProjectedBox) {
  // Three boxes side by side at different heights and sizes, none in front of another from
  // this eye; the scene is not symmetric, so a mirrored or flipped image fails too.
  RenderScene scene;
  scene.objects = {Box(0, {-0.35, 0, 0.05}, {0.1, 0.1, 0.1}),
                   Box(7, {0.0, 0.1, 0.2}, {0.2, 0.05, 0.4}),
                   Box(12, {0.4, -0.1, 0.0}, {0.08, 0.3, 0.05})};
  const Camera camera = ObliqueCamera();
  const ImageSize size{320, 240};
  Renderer renderer;
  const IdImage ids = renderer.RenderIds(scene, camera, size);
  ASSERT_EQ(ids.width, 320);
  ASSERT_EQ(ids.height, 240);
  const std::map<int, int> counts = PixelCounts(ids);
  for (const RenderObject& object : scene.objects) {
    const Eigen::AlignedBox2d rectangle = ProjectedBox(camera, size, object);
    ASSERT_TRUE(
        Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(320, 240)).contains(rectangle))
        << object.name << " must lie in plain view";
    EXPECT_GT(counts.count(object.id) ? counts.at(object.id) : 0, 0) << object.name;
    for (int y = 0; y < ids.height; ++y) {
      for (int x = 0; x < ids.width; ++x) {
        if (ids.At(x, y) != object.id) continue;
        EXPECT_GE(x + 0.5, rectangle.min().x() - kRasterTolerance_px) << object.name;
        EXPECT_LE(x + 0.5, rectangle.max().x() + kRasterTolerance_px) << object.name;
        EXPECT_GE(y + 0.5, rectangle.min().y() - kRasterTolerance_px) << object.name;
        EXPECT_LE(y + 0.5, rectangle.max().y() + kRasterTolerance_px) << object.name;
      }
    }
  }
  // Nothing but the three objects and the background.
  for (const auto& [id, count] : counts) {
    EXPECT_TRUE(id == IdImage::kNoObject || id == 0 || id == 7 || id == 12) << id;
  }
}

TEST(RenderTest, ObjectHiddenBehindAnotherCoversNoPixel) {
  // A small box on the line of sight, 1 m behind a large one that covers its whole outline.
  const Camera camera = ObliqueCamera();
  const Vector3d sight = (camera.target_W - camera.eye_W).normalized();
  RenderScene scene;
  scene.objects = {Box(1, camera.target_W + 0.5 * sight, {0.05, 0.05, 0.05}),
                   Box(2, camera.target_W, {0.4, 0.4, 0.4})};
  Renderer renderer;
  const std::map<int, int> counts = PixelCounts(renderer.RenderIds(scene, camera, {200, 150}));
  EXPECT_EQ(counts.count(1), 0u);
  EXPECT_GT(counts.count(2) ? counts.at(2) : 0, 0);
  // Alone, the small box is seen: it is hidden, not out of view.
  scene.objects.pop_back();
  const std::map<int, int> alone = PixelCounts(renderer.RenderIds(scene, camera, {200, 150}));
  EXPECT_GT(alone.count(1) ? alone.at(1) : 0, 0);
}

TEST(RenderTest, EmptySceneRendersOnlyBackground) {
  RenderScene scene;
  scene.background = {12, 34, 56};
  Renderer renderer;
  const IdImage ids = renderer.RenderIds(scene, ObliqueCamera(), {64, 48});
  EXPECT_EQ(PixelCounts(ids), (std::map<int, int>{{IdImage::kNoObject, 64 * 48}}));
  const Image image = renderer.Render(scene, ObliqueCamera(), {64, 48});
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) ASSERT_EQ(image.At(x, y), scene.background) << x << "," << y;
  }
}

TEST(RenderTest, CameraLookingAwayRendersNothing) {
  RenderScene scene;
  scene.objects = {Box(3, {0, 0, 0}, {0.3, 0.3, 0.3}), Box(4, {0.5, 0.2, 0}, {0.3, 0.3, 0.3})};
  Camera camera;
  camera.eye_W = Vector3d(0, -2, 0);
  camera.target_W = Vector3d(0, -3, 0);  // the objects are behind the eye
  Renderer renderer;
  EXPECT_EQ(PixelCounts(renderer.RenderIds(scene, camera, {80, 60})),
            (std::map<int, int>{{IdImage::kNoObject, 80 * 60}}));
  const Image image = renderer.Render(scene, camera, {80, 60});
  for (size_t i = 0; i < image.rgb.size(); ++i) ASSERT_EQ(image.rgb[i], 255) << i;
  // Turned around, the same camera sees them.
  camera.eye_W = Vector3d(0, -2, 0);
  camera.target_W = Vector3d(0, 0, 0);
  EXPECT_GT(PixelCounts(renderer.RenderIds(scene, camera, {80, 60})).size(), 1u);
}

TEST(RenderTest, SameInputGivesTheSamePngBytes) {
  RenderScene scene;
  scene.objects = {Box(0, {0, 0, 0}, {0.2, 0.3, 0.1}),
                   Box(1, {0.2, 0.1, 0.1}, {0.1, 0.1, 0.3}, {20, 90, 200})};
  const Camera camera = ObliqueCamera();
  Renderer first;
  const std::string a = EncodePng(first.Render(scene, camera, {160, 120}));
  const std::string b = EncodePng(first.Render(scene, camera, {160, 120}));
  Renderer second;
  const std::string c = EncodePng(second.Render(scene, camera, {160, 120}));
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
  EXPECT_EQ(first.RenderIds(scene, camera, {160, 120}).ids,
            second.RenderIds(scene, camera, {160, 120}).ids);
  // And the input matters: a moved box gives other bytes.
  scene.objects[1].mesh_W = parts::TransformMesh(
      Eigen::Isometry3d(Eigen::Translation3d(0.01, 0, 0)), scene.objects[1].mesh_W);
  EXPECT_NE(EncodePng(first.Render(scene, camera, {160, 120})), a);
}

TEST(RenderTest, HeadlightShadesByTheCosineOfTheLineOfSight) {
  // Two small squares far away on the axis of the view: one facing the eye (cos = 1), one
  // turned 60 degrees about the vertical (cos = 0.5). The headlight gives intensity
  // ambient + diffuse * cos: 0.35 + 0.65 = 1 and 0.35 + 0.325 = 0.675 of the colour.
  // Over a 0.2 m square 10 m away the line of sight turns by at most atan(0.14 / 10) =
  // 0.8 degrees, changing cos by less than 1e-4 facing and 0.012 turned: under a level.
  const Rgb colour{200, 160, 100};
  const parts::TriangleMesh square = parts::MakeBox(Vector3d(0.2, 0.001, 0.2));
  RenderScene scene;
  scene.objects.push_back(
      {0, "facing", colour,
       parts::TransformMesh(Eigen::Isometry3d(Eigen::Translation3d(-0.2, 10, 0)), square)});
  Eigen::Isometry3d turned(Eigen::Translation3d(0.2, 10, 0));
  turned.rotate(Eigen::AngleAxisd(60 * kRadPerDeg, Vector3d::UnitZ()));
  scene.objects.push_back({1, "turned", colour, parts::TransformMesh(turned, square)});
  Camera camera;
  camera.eye_W = Vector3d::Zero();
  camera.target_W = Vector3d(0, 10, 0);
  camera.vertical_fov_rad = 5 * kRadPerDeg;
  const ImageSize size{200, 200};
  ShadeOptions options;
  options.edges = false;
  Renderer renderer;
  const Image image = renderer.Render(scene, camera, size, options);
  const auto expect_shade = [&](const Vector3d& p_W, double intensity) {
    const Eigen::Vector2d pixel = Project(camera, size, p_W);
    const Rgb seen = image.At(static_cast<int>(pixel.x()), static_cast<int>(pixel.y()));
    EXPECT_NEAR(seen.r, colour.r * intensity, kShadeTolerance);
    EXPECT_NEAR(seen.g, colour.g * intensity, kShadeTolerance);
    EXPECT_NEAR(seen.b, colour.b * intensity, kShadeTolerance);
  };
  expect_shade(Vector3d(-0.2, 10, 0), 1.0);
  expect_shade(Vector3d(0.2, 10, 0), 0.675);
}

TEST(RenderTest, EdgesOutlineABoxAndCanBeTurnedOff) {
  RenderScene scene;
  scene.objects = {Box(0, {0, 0, 0}, {0.3, 0.3, 0.3})};
  ShadeOptions options;
  options.supersample = 1;  // edge pixels keep the exact edge colour
  const auto edge_pixels = [&](const Image& image) {
    int n = 0;
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) n += image.At(x, y) == options.edge_colour;
    }
    return n;
  };
  const Camera camera = ObliqueCamera();
  const ImageSize size{200, 150};
  Renderer renderer;
  // The outline is a closed convex polygon spanning the projected rectangle, so its lines
  // cross at least twice its width and twice its height in pixels, and a one-pixel line
  // sets a pixel per column (or row) it crosses: more than twice the shorter side in all.
  const Eigen::AlignedBox2d rectangle = ProjectedBox(camera, size, scene.objects[0]);
  EXPECT_GT(edge_pixels(renderer.Render(scene, camera, size, options)),
            2 * rectangle.sizes().minCoeff());
  options.edges = false;
  EXPECT_EQ(edge_pixels(renderer.Render(scene, camera, size, options)), 0);
}

TEST(RenderTest, FrameBoxFitsTheBoxInTheImage) {
  // Independent of the renderer: the box's corners project inside the image, and the eye
  // is at radius / sin(half the narrower field of view) from the box centre.
  const Eigen::AlignedBox3d box(Vector3d(-0.1, 0.4, 0.0), Vector3d(0.2, 0.6, 0.3));
  for (const ImageSize size : {ImageSize{640, 480}, ImageSize{200, 600}}) {
    const Camera camera = FrameBox(box, kDefaultViewDirection_W, size, 40 * kRadPerDeg);
    const double radius = box.diagonal().norm() / 2;
    const double half_vertical = 20 * kRadPerDeg;
    const double half_horizontal = std::atan(std::tan(half_vertical) * size.width / size.height);
    EXPECT_NEAR((camera.eye_W - box.center()).norm(),
                radius / std::sin(std::min(half_vertical, half_horizontal)), 1e-12);
    EXPECT_NEAR(
        (camera.target_W - camera.eye_W).normalized().dot(kDefaultViewDirection_W.normalized()),
        1.0, 1e-12);
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector2d p =
          Project(camera, size, box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)));
      EXPECT_GE(p.x(), 0);
      EXPECT_LE(p.x(), size.width);
      EXPECT_GE(p.y(), 0);
      EXPECT_LE(p.y(), size.height);
    }
  }
  // Looking straight down, up turns to +y.
  EXPECT_EQ(FrameBox(box, Vector3d(0, 0, -1), {100, 100}).up_W, Vector3d::UnitY());
}

TEST(RenderTest, IdColoursDecodeBack) {
  for (int id : {0, 1, 255, 256, 65535, 1 << 22, kMaxObjectId - 1}) {
    EXPECT_EQ(IdOfColour(IdColour(id)), id) << id;
  }
  EXPECT_EQ(IdOfColour({0, 0, 0}), IdImage::kNoObject);
  EXPECT_EQ(IdColour(0), (Rgb{0, 0, 1}));
  EXPECT_EQ(IdColour(0x123455), (Rgb{0x12, 0x34, 0x56}));
}

TEST(RenderTest, AnyImageSizeWithinTheMaximum) {
  RenderScene scene;
  scene.objects = {Box(0, {0, 0, 0}, {0.3, 0.3, 0.3})};
  Renderer renderer;
  for (const ImageSize size : {ImageSize{1, 1}, ImageSize{37, 5}, ImageSize{1000, 30}}) {
    const Image image = renderer.Render(scene, ObliqueCamera(), size);
    EXPECT_EQ(image.width, size.width);
    EXPECT_EQ(image.height, size.height);
    EXPECT_EQ(image.rgb.size(), 3u * size.width * size.height);
  }
  EXPECT_GE(renderer.max_size().width, 4096);
  EXPECT_GE(renderer.max_size().height, 4096);
}

TEST(RenderTest, BadInputThrows) {
  RenderScene scene;
  scene.objects = {Box(0, {0, 0, 0}, {0.3, 0.3, 0.3})};
  Renderer renderer;
  const Camera camera = ObliqueCamera();
  ExpectError([&] { renderer.Render(scene, camera, {0, 480}); }, {"image size 0x480"});
  ExpectError([&] { renderer.RenderIds(scene, camera, {640, -1}); }, {"image size 640x-1"});
  const ImageSize max = renderer.max_size();
  ExpectError([&] { renderer.Render(scene, camera, {max.width + 1, 10}); }, {"width must be in"});
  Camera same = camera;
  same.target_W = same.eye_W;
  ExpectError([&] { renderer.Render(scene, same, {10, 10}); }, {"eye and target"});
  Camera along = camera;
  along.up_W = along.target_W - along.eye_W;
  ExpectError([&] { renderer.Render(scene, along, {10, 10}); }, {"along the viewing direction"});
  Camera wide = camera;
  wide.vertical_fov_rad = kPi;
  ExpectError([&] { renderer.Render(scene, wide, {10, 10}); }, {"field of view 180"});
  RenderScene bad_id = scene;
  bad_id.objects[0].id = kMaxObjectId;
  ExpectError([&] { renderer.RenderIds(bad_id, camera, {10, 10}); }, {"box 0", "has id"});
  RenderScene bad_triangle = scene;
  bad_triangle.objects[0].mesh_W.triangles.push_back({0, 1, 99});
  ExpectError(
      [&] {
        renderer.Render(bad_triangle, camera, {10, 10});
      },
      {"box 0", "outside its 8 vertices"});
  ShadeOptions options;
  options.supersample = 0;
  ExpectError([&] { renderer.Render(scene, camera, {10, 10}, options); }, {"supersample 0"});
  ExpectError([] { FrameBox({}, Vector3d::Zero(), {10, 10}); }, {"view direction"});
}

}  // namespace
}  // namespace asmv::render
