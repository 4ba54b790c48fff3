// The OSMesa rasterizer: the only file of the project that includes GL/osmesa.h. Link
// libOSMesa alone (PkgConfig::OSMESA): with libGL linked as well, glGetString returns NULL
// and every frame comes out black (docs: ../shared/docs/dependency-notes.md).

#include "sim/render/osmesa/osmesa_rasterizer.h"

#include <GL/osmesa.h>

#include <string>
#include <vector>

#include "tools/base/error.h"

namespace asmv::render::internal {
namespace {

class OsmesaRasterizer final : public Rasterizer {
 public:
  OsmesaRasterizer() {
    // A compatibility context: the fixed pipeline's client arrays and matrices are all
    // this rasterizer needs.
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_ACCUM_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_COMPAT_PROFILE,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr) throw Error("OSMesa: cannot create an offscreen OpenGL context");
    try {
      MakeCurrent(1, 1);
      if (glGetString(GL_RENDERER) == nullptr) {
        throw Error(
            "OSMesa: the context has no OpenGL renderer (glGetString returned NULL; the "
            "program must link libOSMesa and not libGL)");
      }
    } catch (...) {
      OSMesaDestroyContext(context_);
      throw;
    }
    GLint width = 0;
    GLint height = 0;
    OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &width);
    OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &height);
    max_size_ = {width, height};
  }

  ~OsmesaRasterizer() override { OSMesaDestroyContext(context_); }

  ImageSize max_size() const override { return max_size_; }

  std::vector<std::uint8_t> Draw(const DrawList& list) override {
    MakeCurrent(list.width, list.height);
    glViewport(0, 0, list.width, list.height);
    glDisable(GL_DITHER);
    glDisable(GL_BLEND);
    glDisable(GL_LIGHTING);
    glDisable(GL_CULL_FACE);
    glDisable(GL_LINE_SMOOTH);
    glDisable(GL_POLYGON_SMOOTH);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glClearColor(list.background.r / 255.0f, list.background.g / 255.0f, list.background.b / 255.0f,
                 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf(list.projection.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glShadeModel(list.flat ? GL_FLAT : GL_SMOOTH);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);

    // Faces a little behind their edges, so that an edge on a visible face passes the depth
    // test and one on a hidden face does not.
    if (!list.line_positions.empty()) {
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(1.0f, 1.0f);
    } else {
      glDisable(GL_POLYGON_OFFSET_FILL);
    }
    if (!list.triangle_positions.empty()) {
      glVertexPointer(3, GL_FLOAT, 0, list.triangle_positions.data());
      glColorPointer(3, GL_UNSIGNED_BYTE, 0, list.triangle_colours.data());
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(list.triangle_positions.size() / 3));
    }
    if (!list.line_positions.empty()) {
      glLineWidth(list.line_width);
      glVertexPointer(3, GL_FLOAT, 0, list.line_positions.data());
      glColorPointer(3, GL_UNSIGNED_BYTE, 0, list.line_colours.data());
      glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(list.line_positions.size() / 3));
    }
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
    glFinish();

    // The buffer is RGBA with row 0 at the top (OSMESA_Y_UP off).
    const size_t pixels = static_cast<size_t>(list.width) * list.height;
    std::vector<std::uint8_t> rgb(3 * pixels);
    for (size_t i = 0; i < pixels; ++i) {
      rgb[3 * i + 0] = buffer_[4 * i + 0];
      rgb[3 * i + 1] = buffer_[4 * i + 1];
      rgb[3 * i + 2] = buffer_[4 * i + 2];
    }
    return rgb;
  }

 private:
  void MakeCurrent(int width, int height) {
    buffer_.assign(4 * static_cast<size_t>(width) * height, 0);
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw Error("OSMesa: cannot make the context current on a " + std::to_string(width) + "x" +
                  std::to_string(height) + " image");
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);
  }

  OSMesaContext context_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  ImageSize max_size_;
};

}  // namespace

std::unique_ptr<Rasterizer> MakeOsmesaRasterizer() { return std::make_unique<OsmesaRasterizer>(); }

}  // namespace asmv::render::internal
