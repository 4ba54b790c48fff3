// Bit-level regression of a reference replay: a hash of the die-set's final part poses and
// the robot's joint path, compared with a stored value. Any change to the numbers (IK,
// snapping, trace parsing, compiler flags) shows up here.
//
// To accept an intended change, run
//   build/tests/sim/replay_hash_test --gtest_filter=ReplayHashTest.*
// and copy the printed hash into kDieSetReplayHash.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "sim/replay.h"
#include "sim/scene.h"
#include "sim/trace.h"
#include "tests/test_support.h"

namespace asmv::sim {
namespace {

constexpr uint64_t kDieSetReplayHash = 0x92f56bfa6f0234c3;

// FNV-1a over the bytes of doubles.
class Fnv1a {
 public:
  void Add(const double* values, size_t count) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(values);
    for (size_t k = 0; k < count * sizeof(double); ++k) {
      hash_ = (hash_ ^ bytes[k]) * 0x100000001b3ull;
    }
  }
  uint64_t value() const { return hash_; }

 private:
  uint64_t hash_ = 0xcbf29ce484222325ull;
};

uint64_t ReplayHash(const ReplayResult& replay) {
  Fnv1a hash;
  for (const TaskReplay& task : replay.tasks) {
    hash.Add(task.X_WP_final.matrix().data(), 16);
    for (const Eigen::VectorXd& q : task.q) hash.Add(q.data(), static_cast<size_t>(q.size()));
  }
  return hash.value();
}

TEST(ReplayHashTest, DieSetReplayMatchesTheStoredHash) {
  const Scene scene = LoadScene(::asmv::testing::SourceDir() + "/scenes/die-set/scene.yaml");
  const ReplayResult replay = Replay(scene, LoadTrace(scene.trace_path));
  const uint64_t hash = ReplayHash(replay);
  std::ostringstream text;
  text << "0x" << std::hex << std::setw(16) << std::setfill('0') << hash;
  EXPECT_EQ(hash, kDieSetReplayHash) << "replay hash is " << text.str()
                                     << "; if the change is intended, store it in kDieSetReplayHash";
}

// The arm's start candidates and the swept paths are checked on worker threads: one thread
// and three (each task in a world of its own) give the stored hash and the same collisions.
TEST(ReplayHashTest, DieSetReplayIsTheSameOnOneThreadAndOnThree) {
  const Scene scene = LoadScene(::asmv::testing::SourceDir() + "/scenes/die-set/scene.yaml");
  const Trace trace = LoadTrace(scene.trace_path);
  ReplayOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const ReplayResult a = Replay(scene, trace, one), b = Replay(scene, trace, three);
  ASSERT_TRUE(a.robot);
  EXPECT_EQ(ReplayHash(a), kDieSetReplayHash);
  EXPECT_EQ(ReplayHash(b), kDieSetReplayHash);
  ASSERT_EQ(a.tasks.size(), b.tasks.size());
  for (size_t k = 0; k < a.tasks.size(); ++k) {
    ASSERT_EQ(a.tasks[k].collisions.size(), b.tasks[k].collisions.size());
    for (size_t c = 0; c < a.tasks[k].collisions.size(); ++c) {
      EXPECT_EQ(a.tasks[k].collisions[c].point_W, b.tasks[k].collisions[c].point_W);
      EXPECT_EQ(a.tasks[k].collisions[c].depth_m, b.tasks[k].collisions[c].depth_m);
    }
  }
}

}  // namespace
}  // namespace asmv::sim
