// UTF-8 validity of input text: well-formed sequences pass, every kind of malformed one is
// found at its first byte, and the message names the line and column.

#include "tools/base/utf8.h"

#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace asmv {
namespace {

TEST(Utf8Test, WellFormedTextPasses) {
  EXPECT_EQ(FirstInvalidUtf8(""), std::nullopt);
  EXPECT_EQ(FirstInvalidUtf8("base_plate P1-2"), std::nullopt);
  // 2, 3 and 4 byte sequences: e acute, a CJK ideograph, an emoji, and the last code point.
  EXPECT_EQ(FirstInvalidUtf8("\xC3\xA9 \xE4\xB8\xAD \xF0\x9F\x94\xA7 \xF4\x8F\xBF\xBF"), std::nullopt);
}

TEST(Utf8Test, MalformedSequencesAreFoundAtTheirFirstByte) {
  EXPECT_EQ(FirstInvalidUtf8("ab\xFF"), 2u);             // never a UTF-8 byte
  EXPECT_EQ(FirstInvalidUtf8("a\x80"), 1u);              // continuation without a lead
  EXPECT_EQ(FirstInvalidUtf8("a\xC3"), 1u);              // cut short at the end
  EXPECT_EQ(FirstInvalidUtf8("\xE4\xB8x"), 0u);          // cut short by an ASCII byte
  EXPECT_EQ(FirstInvalidUtf8("\xC0\x80"), 0u);           // overlong NUL
  EXPECT_EQ(FirstInvalidUtf8("\xE0\x80\xAF"), 0u);       // overlong '/'
  EXPECT_EQ(FirstInvalidUtf8("\xED\xA0\x80"), 0u);       // a UTF-16 surrogate
  EXPECT_EQ(FirstInvalidUtf8("\xF4\x90\x80\x80"), 0u);   // past U+10FFFF
  EXPECT_EQ(FirstInvalidUtf8("\xF8\x88\x80\x80\x80"), 0u);  // five-byte form
}

TEST(Utf8Test, MessageNamesLineAndColumnInCharacters) {
  // Line 2, after "\xC3\xA9t\xC3\xA9 " (4 characters, 6 bytes): column 5.
  testing::ExpectError([] { RequireUtf8("parts: [a]\n\xC3\xA9t\xC3\xA9 \xFE", "scene.yaml"); },
                       {"scene.yaml:2:5: not valid UTF-8 text (byte 0xFE)"});
}

TEST(Utf8Test, CommandsRefuseNamesThatAreNotUtf8) {
  const std::string dir = testing::MakeTempDir();
  // Part names were printed into JSON, which aborted; now the file and place are named:
  // the bad byte follows `parts: [P1, "`, 13 characters.
  const std::string precedence = testing::WriteFile(
      dir + "/p.yaml", "version: 1\nparts: [P1, \"\xFF\xFE\"]\ndirect:\n  - [workstation, P1]\n");
  for (const bool json : {false, true}) {
    std::vector<std::string> args = {"sequences", "--precedence", precedence};
    if (json) args.push_back("--json");
    const auto r = testing::RunAsmv(args);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_THAT(r.err, ::testing::HasSubstr("p.yaml:2:14: not valid UTF-8 text (byte 0xFF)"));
  }
  const std::string urdf = testing::WriteFile(
      dir + "/r.urdf", "<robot name='r'><link name='base\xFF'/></robot>");
  const auto r = testing::RunAsmv({"robot", "info", urdf, "--json"});  // after 32 characters
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("r.urdf:1:33: not valid UTF-8 text"));
}

}  // namespace
}  // namespace asmv
