// PNG files: a round trip through libpng keeps size and pixels, the bytes start with the
// PNG signature, and what is not a PNG is an error naming its source.

#include "sim/render/png_file.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/test_support.h"

namespace asmv::render {
namespace {

using ::asmv::testing::ExpectError;

// A pattern that differs in every channel, row and column (so that swapped channels,
// flipped rows or a wrong stride show).
Image Pattern(int width, int height) {
  Image image;
  image.width = width;
  image.height = height;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      image.rgb.push_back(static_cast<std::uint8_t>(x * 7 + y));
      image.rgb.push_back(static_cast<std::uint8_t>(y * 13));
      image.rgb.push_back(static_cast<std::uint8_t>(255 - x - 2 * y));
    }
  }
  return image;
}

TEST(PngFileTest, RoundTripKeepsSizeAndPixels) {
  for (const auto& [width, height] : {std::pair{1, 1}, std::pair{37, 11}, std::pair{640, 480}}) {
    const Image image = Pattern(width, height);
    const std::string bytes = EncodePng(image);
    // The PNG signature (ISO/IEC 15948, 5.2).
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    const Image back = DecodePng(bytes, "pattern");
    EXPECT_EQ(back.width, width);
    EXPECT_EQ(back.height, height);
    EXPECT_EQ(back.rgb, image.rgb);
    EXPECT_EQ(EncodePng(back), bytes);
  }
}

TEST(PngFileTest, WritesAndReadsFiles) {
  const std::string path = ::asmv::testing::MakeTempDir() + "/pattern.png";
  const Image image = Pattern(20, 10);
  WritePng(path, image);
  EXPECT_EQ(::asmv::testing::ReadFile(path), EncodePng(image));
  EXPECT_EQ(ReadPng(path).rgb, image.rgb);
}

TEST(PngFileTest, BadInputThrows) {
  ExpectError([] { DecodePng("not a png at all", "junk.png"); },
              {"junk.png", "not a readable PNG"});
  const std::string truncated = EncodePng(Pattern(30, 30)).substr(0, 60);
  ExpectError([&] { DecodePng(truncated, "cut.png"); }, {"cut.png"});
  Image wrong = Pattern(4, 4);
  wrong.rgb.pop_back();
  ExpectError([&] { EncodePng(wrong); }, {"4x4", "47 bytes"});
  ExpectError([] { ReadPng("/nonexistent/file.png"); }, {"/nonexistent/file.png"});
  ExpectError([] { WritePng("/nonexistent/dir/file.png", Pattern(2, 2)); },
              {"/nonexistent/dir/file.png"});
}

}  // namespace
}  // namespace asmv::render
