#include "planner/part_index.h"

#include <gtest/gtest.h>

#include <sstream>
#include <type_traits>

namespace asmv::planner {
namespace {

// Part indices (P0 = workstation) and graph vertices (vertex k = P(k+1)) differ by one for
// the same part. Neither converts to the other, nor to or from `int`, without a call that
// says so (PartIndex(k), Vertex(k), VertexOf, PartOf, value()), so handing a vertex to
// DeductionResult::at() or a part index to PrecedenceGraph::predecessors() is a compile
// error instead of an answer about the neighbouring part. These assertions fail to compile
// if an implicit conversion (or a constructor from the other type) is ever added.
static_assert(!std::is_convertible_v<Vertex, PartIndex>);
static_assert(!std::is_convertible_v<PartIndex, Vertex>);
static_assert(!std::is_constructible_v<PartIndex, Vertex>);  // not even PartIndex(v)
static_assert(!std::is_constructible_v<Vertex, PartIndex>);
static_assert(!std::is_convertible_v<int, PartIndex>);
static_assert(!std::is_convertible_v<int, Vertex>);
static_assert(!std::is_convertible_v<PartIndex, int>);
static_assert(!std::is_convertible_v<Vertex, int>);

// Comparing across the two numberings (or with a bare int) does not compile either.
template <typename A, typename B>
concept Comparable = requires(A a, B b) {
  a == b;
  a < b;
};
static_assert(Comparable<PartIndex, PartIndex> && Comparable<Vertex, Vertex>);
static_assert(!Comparable<PartIndex, Vertex>);
static_assert(!Comparable<PartIndex, int>);
static_assert(!Comparable<Vertex, int>);

// They cost what an int costs: same size, copied as bytes (vectors of them are int arrays).
static_assert(sizeof(PartIndex) == sizeof(int) && std::is_trivially_copyable_v<PartIndex>);
static_assert(sizeof(Vertex) == sizeof(int) && std::is_trivially_copyable_v<Vertex>);

// The conversions are usable at compile time; VertexOf(kWorkstation) is not (no vertex).
static_assert(VertexOf(PartIndex(1)) == Vertex(0));
static_assert(PartOf(Vertex(0)) == PartIndex(1));

TEST(PartIndexTest, ConversionsFollowTheNotation) {
  // docs/notation.md: vertex k is part P(k+1); P0 is the workstation and has no vertex.
  EXPECT_TRUE(kWorkstation.is_workstation());
  EXPECT_EQ(kWorkstation, PartIndex());
  EXPECT_EQ(kWorkstation.value(), 0);
  EXPECT_FALSE(PartIndex(1).is_workstation());
  EXPECT_EQ(VertexOf(PartIndex(6)).value(), 5);
  EXPECT_EQ(PartOf(Vertex(5)).value(), 6);
}

TEST(PartIndexTest, ConversionsRoundTrip) {
  for (int k = 1; k <= 200; ++k) {
    const PartIndex part(k);
    EXPECT_EQ(PartOf(VertexOf(part)), part);
    EXPECT_EQ(VertexOf(part).value() + 1, k);
  }
  for (int k = 0; k < 200; ++k) {
    const Vertex vertex(k);
    EXPECT_EQ(VertexOf(PartOf(vertex)), vertex);
  }
}

TEST(PartIndexTest, OrderAndIncrementFollowTheTaughtOrder) {
  PartIndex part = kWorkstation;
  ++part;
  EXPECT_EQ(part, PartIndex(1));
  EXPECT_LT(kWorkstation, part);
  Vertex vertex(3);
  ++vertex;
  EXPECT_EQ(vertex, Vertex(4));
  EXPECT_GT(vertex, Vertex(3));
}

TEST(PartIndexTest, PrintsInTheNotation) {
  std::ostringstream out;
  out << PartIndex(3) << ' ' << kWorkstation << ' ' << Vertex(2);
  EXPECT_EQ(out.str(), "P3 P0 v2");
}

TEST(PartIndexDeathTest, TheWorkstationHasNoVertex) {
  EXPECT_DEATH(VertexOf(kWorkstation), "is_workstation");
}

}  // namespace
}  // namespace asmv::planner
