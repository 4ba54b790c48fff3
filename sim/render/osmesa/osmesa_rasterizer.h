#pragma once
// Internal: the OSMesa rasterizer. This header names no OpenGL type; the .cc beside it is
// the only file of the project that includes GL/osmesa.h.

#include <memory>

#include "sim/render/rasterizer.h"

namespace asmv::render::internal {

/// A rasterizer drawing with OSMesa (Mesa's software renderer, llvmpipe) into memory. Throws
/// asmv::Error when no context can be made.
std::unique_ptr<Rasterizer> MakeOsmesaRasterizer();

}  // namespace asmv::render::internal
