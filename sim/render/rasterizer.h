#pragma once
// Internal: the seam between the renderer (sim/render/render.cc: camera, lighting, edges,
// supersampling, id colours, all computed here in double precision) and the library that
// fills pixels (sim/render/osmesa/). A rasterizer draws coloured triangles and lines that
// are already in the camera frame and reads the pixels back; another backend (EGL, a
// software rasterizer) implements this interface only.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/render/render.h"

namespace asmv::render::internal {

/// One frame for a rasterizer. Positions are in the camera frame of OpenGL's convention
/// (x right, y up, looking along -z), metres, 3 floats per vertex; colours 3 bytes per
/// vertex.
struct DrawList {
  int width = 0;
  int height = 0;
  /// Column-major 4x4 projection from the camera frame to clip coordinates.
  std::array<float, 16> projection{};
  Rgb background;
  /// Triangles: 3 vertices each. With `flat`, each triangle takes the colour of its last
  /// vertex and nothing is interpolated (id buffers); else colours are interpolated.
  std::vector<float> triangle_positions;
  std::vector<std::uint8_t> triangle_colours;
  bool flat = false;
  /// Lines: 2 vertices each, drawn over the triangles they lie on (the triangles' depth is
  /// pushed back slightly), `line_width` pixels wide.
  std::vector<float> line_positions;
  std::vector<std::uint8_t> line_colours;
  float line_width = 1.0f;
};

class Rasterizer {
 public:
  virtual ~Rasterizer() = default;
  /// The largest width and height one Draw can fill.
  virtual ImageSize max_size() const = 0;
  /// The frame's pixels, RGB, row 0 at the top. Depth-tested, no blending, no dithering.
  virtual std::vector<std::uint8_t> Draw(const DrawList& list) = 0;
};

}  // namespace asmv::render::internal
