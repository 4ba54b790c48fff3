// PNG through libpng's simplified API, which reports errors in the image structure (no
// setjmp in C++ code).

#include "sim/render/png_file.h"

#include <png.h>

#include <cstring>
#include <string>

#include "tools/base/file_read.h"
#include "tools/base/atomic_file.h"
#include "tools/base/error.h"

namespace asmv::render {

std::string EncodePng(const Image& image) {
  if (image.width < 1 || image.height < 1 ||
      image.rgb.size() != 3 * static_cast<size_t>(image.width) * image.height) {
    throw Error("png: cannot encode a " + std::to_string(image.width) + "x" +
                std::to_string(image.height) + " image of " + std::to_string(image.rgb.size()) +
                " bytes");
  }
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(png);
  std::string bytes(size, '\0');
  const int ok =
      png_image_write_to_memory(&png, bytes.data(), &size, 0, image.rgb.data(), 0, nullptr);
  const std::string message = png.message;
  png_image_free(&png);
  if (!ok) throw Error("png: cannot encode the image: " + message);
  bytes.resize(size);
  return bytes;
}

Image DecodePng(const std::string& bytes, const std::string& name) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) {
    const std::string message = png.message;
    png_image_free(&png);
    throw Error(name + ": not a readable PNG: " + message);
  }
  png.format = PNG_FORMAT_RGB;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw Error(name + ": not a readable PNG: " + message);
  }
  return image;
}

void WritePng(const std::string& path, const Image& image) {
  WriteFileAtomically(path, EncodePng(image));
}

Image ReadPng(const std::string& path) {
  const std::optional<std::string> bytes = ReadFileBytes(path);
  if (!bytes) throw Error(path + ": cannot read file");
  return DecodePng(*bytes, path);
}

}  // namespace asmv::render
