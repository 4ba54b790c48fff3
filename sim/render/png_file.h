#pragma once
// Images as PNG files (libpng): 8-bit RGB, no time stamp or text, so that the same image
// always gives the same bytes.

#include <string>

#include "sim/render/render.h"

namespace asmv::render {

/// The PNG bytes of `image` (8-bit RGB, sRGB). Throws asmv::Error when libpng fails (an
/// image with no pixels or whose rgb does not hold width x height pixels).
std::string EncodePng(const Image& image);

/// The image of PNG bytes, any PNG colour type converted to 8-bit RGB (alpha composited on
/// black). Throws asmv::Error naming `name` for bytes that are not a readable PNG.
Image DecodePng(const std::string& bytes, const std::string& name);

/// Writes EncodePng(image) to `path` whole or not at all (WriteFileAtomically). Throws
/// asmv::Error naming the path when it cannot be written.
void WritePng(const std::string& path, const Image& image);

/// Reads the PNG file at `path` (DecodePng). Throws asmv::Error naming it.
Image ReadPng(const std::string& path);

}  // namespace asmv::render
