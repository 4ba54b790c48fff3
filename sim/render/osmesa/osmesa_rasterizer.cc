// The OSMesa rasterizer: the only file of the project that includes GL/osmesa.h. libOSMesa
// is opened (dlopen) when the first rasterizer is made, not linked: loading it, with the LLVM
// it brings, took 60-130 ms at every start of every command, rendering or not. Nothing opens
// libGL: with it loaded as well, glGetString returns NULL and every frame comes out black
// (docs: ../shared/docs/dependency-notes.md).

#include "sim/render/osmesa/osmesa_rasterizer.h"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <string>
#include <vector>

#include "tools/base/error.h"

namespace asmv::render::internal {
namespace {

// libOSMesa's soname on Debian 12 (libosmesa6), then its development link.
constexpr const char* kOsmesaLibraries[] = {"libOSMesa.so.8", "libOSMesa.so"};

// The functions of libOSMesa this file calls, each with the type of its declaration.
struct Osmesa {
// clang-format off
#define ASMV_OSMESA_FUNCTIONS(X)                                                              \
  X(OSMesaCreateContextAttribs) X(OSMesaDestroyContext) X(OSMesaMakeCurrent)                  \
  X(OSMesaPixelStore) X(OSMesaGetIntegerv) X(glGetString) X(glViewport) X(glDisable)         \
  X(glEnable) X(glDepthFunc) X(glClearColor) X(glClearDepth) X(glClear) X(glMatrixMode)       \
  X(glLoadMatrixf) X(glLoadIdentity) X(glShadeModel) X(glEnableClientState)                  \
  X(glDisableClientState) X(glPolygonOffset) X(glVertexPointer) X(glColorPointer)            \
  X(glDrawArrays) X(glLineWidth) X(glFinish)
// clang-format on
#define ASMV_OSMESA_POINTER(name) decltype(&::name) name = nullptr;
  ASMV_OSMESA_FUNCTIONS(ASMV_OSMESA_POINTER)
#undef ASMV_OSMESA_POINTER
};

// Opens libOSMesa the first time a rasterizer is made (never closed: its contexts may live
// until exit). Throws asmv::Error when it or one of its functions cannot be found, and tries
// again at the next call.
const Osmesa& LoadOsmesa() {
  static const Osmesa loaded = [] {
    void* library = nullptr;
    std::string why;
    for (const char* name : kOsmesaLibraries) {
      library = dlopen(name, RTLD_NOW | RTLD_LOCAL);
      if (library != nullptr) break;
      const char* error = dlerror();
      why += std::string(why.empty() ? "" : "; ") + (error != nullptr ? error : name);
    }
    if (library == nullptr) {
      throw Error("rendering needs libOSMesa (Debian: libosmesa6), which cannot be opened: " + why);
    }
    Osmesa functions;
    const auto find = [library](const char* name) {
      dlerror();  // clears an earlier error
      void* function = dlsym(library, name);
      if (function == nullptr) {
        const char* error = dlerror();
        throw Error(std::string("libOSMesa has no function ") + name +
                    (error != nullptr ? std::string(": ") + error : std::string()));
      }
      return function;
    };
#define ASMV_OSMESA_LOAD(name) \
  functions.name = reinterpret_cast<decltype(functions.name)>(find(#name));
    ASMV_OSMESA_FUNCTIONS(ASMV_OSMESA_LOAD)
#undef ASMV_OSMESA_LOAD
    return functions;
  }();
  return loaded;
}
#undef ASMV_OSMESA_FUNCTIONS

class OsmesaRasterizer final : public Rasterizer {
 public:
  OsmesaRasterizer() : gl_(LoadOsmesa()) {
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
    context_ = gl_.OSMesaCreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr) throw Error("OSMesa: cannot create an offscreen OpenGL context");
    try {
      MakeCurrent(1, 1);
      if (gl_.glGetString(GL_RENDERER) == nullptr) {
        throw Error(
            "OSMesa: the context has no OpenGL renderer (glGetString returned NULL; libGL "
            "must not be loaded beside libOSMesa)");
      }
    } catch (...) {
      gl_.OSMesaDestroyContext(context_);
      throw;
    }
    GLint width = 0;
    GLint height = 0;
    gl_.OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &width);
    gl_.OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &height);
    max_size_ = {width, height};
  }

  ~OsmesaRasterizer() override { gl_.OSMesaDestroyContext(context_); }

  ImageSize max_size() const override { return max_size_; }

  std::vector<std::uint8_t> Draw(const DrawList& list) override {
    MakeCurrent(list.width, list.height);
    gl_.glViewport(0, 0, list.width, list.height);
    gl_.glDisable(GL_DITHER);
    gl_.glDisable(GL_BLEND);
    gl_.glDisable(GL_LIGHTING);
    gl_.glDisable(GL_CULL_FACE);
    gl_.glDisable(GL_LINE_SMOOTH);
    gl_.glDisable(GL_POLYGON_SMOOTH);
    gl_.glEnable(GL_DEPTH_TEST);
    gl_.glDepthFunc(GL_LEQUAL);
    gl_.glClearColor(list.background.r / 255.0f, list.background.g / 255.0f,
                     list.background.b / 255.0f, 1.0f);
    gl_.glClearDepth(1.0);
    gl_.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl_.glMatrixMode(GL_PROJECTION);
    gl_.glLoadMatrixf(list.projection.data());
    gl_.glMatrixMode(GL_MODELVIEW);
    gl_.glLoadIdentity();
    gl_.glShadeModel(list.flat ? GL_FLAT : GL_SMOOTH);
    gl_.glEnableClientState(GL_VERTEX_ARRAY);
    gl_.glEnableClientState(GL_COLOR_ARRAY);

    // Faces a little behind their edges, so that an edge on a visible face passes the depth
    // test and one on a hidden face does not.
    if (!list.line_positions.empty()) {
      gl_.glEnable(GL_POLYGON_OFFSET_FILL);
      gl_.glPolygonOffset(1.0f, 1.0f);
    } else {
      gl_.glDisable(GL_POLYGON_OFFSET_FILL);
    }
    if (!list.triangle_positions.empty()) {
      gl_.glVertexPointer(3, GL_FLOAT, 0, list.triangle_positions.data());
      gl_.glColorPointer(3, GL_UNSIGNED_BYTE, 0, list.triangle_colours.data());
      gl_.glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(list.triangle_positions.size() / 3));
    }
    if (!list.line_positions.empty()) {
      gl_.glLineWidth(list.line_width);
      gl_.glVertexPointer(3, GL_FLOAT, 0, list.line_positions.data());
      gl_.glColorPointer(3, GL_UNSIGNED_BYTE, 0, list.line_colours.data());
      gl_.glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(list.line_positions.size() / 3));
    }
    gl_.glDisableClientState(GL_COLOR_ARRAY);
    gl_.glDisableClientState(GL_VERTEX_ARRAY);
    gl_.glFinish();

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
    if (!gl_.OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw Error("OSMesa: cannot make the context current on a " + std::to_string(width) + "x" +
                  std::to_string(height) + " image");
    }
    gl_.OSMesaPixelStore(OSMESA_Y_UP, 0);
  }

  const Osmesa& gl_;
  OSMesaContext context_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  ImageSize max_size_;
};

}  // namespace

std::unique_ptr<Rasterizer> MakeOsmesaRasterizer() { return std::make_unique<OsmesaRasterizer>(); }

}  // namespace asmv::render::internal
