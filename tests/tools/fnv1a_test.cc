// The fingerprint against the published FNV-1a 64-bit test vectors.

#include "tools/base/fnv1a.h"

#include <gtest/gtest.h>

namespace asmv {
namespace {

TEST(Fnv1aTest, PublishedVectors) {
  // From the FNV reference test suite: the empty string is the offset basis.
  EXPECT_EQ(Fnv1a().value(), 0xcbf29ce484222325ull);
  EXPECT_EQ(Fnv1a().Add("a").value(), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Fnv1a().Add("foobar").value(), 0x85944171f73967e8ull);
  // Fed in pieces, the same as at once.
  EXPECT_EQ(Fnv1a().Add("foo").Add("bar").value(), Fnv1a().Add("foobar").value());
}

TEST(Fnv1aTest, WordsLeastSignificantByteFirst) {
  // 0x6f6f66 is "foo" in little-endian order, then five zero bytes.
  const char bytes[8] = {'f', 'o', 'o', 0, 0, 0, 0, 0};
  EXPECT_EQ(Fnv1a().AddLittleEndian(0x6f6f66).value(), Fnv1a().Add(bytes, 8).value());
}

}  // namespace
}  // namespace asmv
