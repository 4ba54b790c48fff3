#include "sim/trace.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tools/base/error.h"
#include "tests/test_support.h"

namespace asmv::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing::MakeTempDir;
using testing::ExpectError;
using testing::WriteFile;

// A rotation read back from its 17-digit quaternion differs from the original by rounding.
constexpr double kRotationRoundTrip = 1e-15;

constexpr const char* kGoodCsv =
    "t,x,y,z,qw,qx,qy,qz\n"
    "0,0.1,0.2,0.3,1,0,0,0\n"
    "0.5,0.1,0.2,0.25,0.7071067811865476,0.7071067811865476,0,0\n"
    "1,0.1,0.2,0.2,1,0,0,0\n";

std::string TraceYaml(const std::string& part = "peg", int grasp = 0, int release = 2) {
  return "version: 1\ntasks:\n  - part: " + part + "\n    samples: peg.csv\n    grasp_sample: " +
         std::to_string(grasp) + "\n    release_sample: " + std::to_string(release) + "\n";
}

std::string WriteTrace(const std::string& csv, const std::string& yaml = TraceYaml()) {
  const std::string dir = MakeTempDir();
  WriteFile(dir + "/peg.csv", csv);
  return WriteFile(dir + "/trace.yaml", yaml);
}

TEST(TraceTest, ReadsSamples) {
  const Trace trace = LoadTrace(WriteTrace(kGoodCsv));
  ASSERT_EQ(trace.tasks.size(), 1u);
  const TraceTask& task = trace.tasks[0];
  EXPECT_EQ(task.part, "peg");
  ASSERT_EQ(task.samples.size(), 3u);
  EXPECT_EQ(task.samples[1].t_s, 0.5);
  EXPECT_EQ(task.samples[1].X_WG.translation(), Eigen::Vector3d(0.1, 0.2, 0.25));
  // qw = qx = sqrt(1/2): a quarter turn about x takes y to z.
  EXPECT_TRUE((task.samples[1].X_WG.linear() * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_EQ(task.release_sample, 2);
}

TEST(TraceTest, FormatsAndReadsBackTheSameSamples) {
  TraceTask task;
  task.part = "peg";
  task.samples_file = "peg.csv";
  for (int k = 0; k < 5; ++k) {
    TraceSample s;
    s.t_s = k / 90.0;
    s.X_WG = Eigen::Translation3d(0.1 / 3 * k, -0.2 / 7, 1.0 / 3) *
             Eigen::AngleAxisd(0.1 * k + 0.05, Eigen::Vector3d(1, 2, 3).normalized());
    task.samples.push_back(s);
  }
  task.release_sample = 4;
  Trace trace;
  trace.tasks = {task};
  const std::string dir = MakeTempDir();
  WriteFile(dir + "/peg.csv", FormatTraceCsv(task));
  WriteFile(dir + "/trace.yaml", FormatTraceYaml(trace));
  const Trace back = LoadTrace(dir + "/trace.yaml");
  ASSERT_EQ(back.tasks.size(), 1u);
  ASSERT_EQ(back.tasks[0].samples.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(back.tasks[0].samples[k].t_s, task.samples[k].t_s);  // shortest form is exact
    EXPECT_EQ(back.tasks[0].samples[k].X_WG.translation(), task.samples[k].X_WG.translation());
    EXPECT_TRUE(back.tasks[0].samples[k].X_WG.linear().isApprox(task.samples[k].X_WG.linear(), kRotationRoundTrip));
  }
  EXPECT_EQ(back.tasks[0].release_sample, 4);
}

// The YAML records each CSV's size and FNV-1a hash; a CSV of another run is refused naming
// the record's place, and a trace without the records is read unchecked.
TEST(TraceTest, RefusesACsvItWasNotWrittenWith) {
  TraceTask task;
  task.part = "peg";
  task.samples_file = "peg.csv";
  task.samples.resize(2);
  task.samples[1].t_s = 1;
  task.release_sample = 1;
  Trace trace;
  trace.tasks = {task};
  const std::string yaml = FormatTraceYaml(trace);
  const std::string csv = FormatTraceCsv(task);
  // "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n": 20 + 16 + 16 bytes.
  EXPECT_THAT(yaml, HasSubstr("    samples_bytes: 52\n"));
  EXPECT_EQ(LoadTrace(WriteTrace(csv, yaml)).tasks[0].samples.size(), 2u);

  // Another run's CSV of the same size (one digit changed): the hash tells them apart.
  std::string other = csv;
  other[other.size() - 2] = '1';  // the last sample's qz
  other[other.size() - 8] = '0';  // and qw: still a unit quaternion
  ASSERT_EQ(other.size(), csv.size());
  ExpectError([&] { LoadTrace(WriteTrace(other, yaml)); },
              {"trace.yaml:7:20: peg.csv has FNV-1a fingerprint", "the trace records",
               "it is not the CSV this trace was written with"});
  // A longer one: the size says so first.
  ExpectError([&] { LoadTrace(WriteTrace(csv + "2,0,0,0,1,0,0,0\n", yaml)); },
              {"trace.yaml:6:20: peg.csv has 68 bytes, the trace records 52"});
  // Without the records the same CSV is read.
  EXPECT_EQ(LoadTrace(WriteTrace(other, TraceYaml("peg", 0, 1))).tasks[0].samples.size(), 2u);
}

TEST(TraceTest, UnknownPartIsNamed) {
  TraceLoadOptions options;
  options.known_parts = {"block", "pin"};
  const std::string path = WriteTrace(kGoodCsv);
  EXPECT_THAT([&] { LoadTrace(path, options); },
              ThrowsMessage<Error>(AllOf(HasSubstr("trace.yaml:3:"), HasSubstr("unknown part 'peg'"),
                                         HasSubstr("block, pin"))));
}

TEST(TraceTest, TimeNotIncreasingNamesTheCsvLine) {
  const std::string path = WriteTrace(
      "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0.5,0,0,0,1,0,0,0\n0.5,0,0,0,1,0,0,0\n");
  EXPECT_THAT([&] { LoadTrace(path); },
              ThrowsMessage<Error>(AllOf(HasSubstr("peg.csv:4:"), HasSubstr("times must increase"))));
}

TEST(TraceTest, NanSampleNamesTheCsvLine) {
  const std::string path = WriteTrace("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0.5,0,nan,0,1,0,0,0\n1,0,0,0,1,0,0,0\n");
  EXPECT_THAT([&] { LoadTrace(path); },
              ThrowsMessage<Error>(AllOf(HasSubstr("peg.csv:3:"), HasSubstr("value 3 is not finite"))));
}

TEST(TraceTest, QuaternionFarFromUnitLengthNamesTheCsvLine) {
  const std::string path = WriteTrace("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0.5,0,0,0,0.9,0.1,0,0\n1,0,0,0,1,0,0,0\n");
  EXPECT_THAT([&] { LoadTrace(path); },
              ThrowsMessage<Error>(AllOf(HasSubstr("peg.csv:3:"), HasSubstr("quaternion"),
                                         HasSubstr("expected 1"))));
}

TEST(TraceTest, MalformedRowsAndHeaderAreRejected) {
  EXPECT_THAT([&] { LoadTrace(WriteTrace("t,x,y,z\n0,0,0,0\n")); },
              ThrowsMessage<Error>(AllOf(HasSubstr("peg.csv:1:"), HasSubstr("header"))));
  EXPECT_THAT([&] { LoadTrace(WriteTrace("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0\n")); },
              ThrowsMessage<Error>(AllOf(HasSubstr("peg.csv:2:"), HasSubstr("8 comma-separated"))));
  EXPECT_THAT([&] { LoadTrace(WriteTrace("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0\n")); },
              ThrowsMessage<Error>(HasSubstr("got 7 fields")));
  EXPECT_THAT([&] { LoadTrace(WriteTrace("t,x,y,z,qw,qx,qy,qz\n0,0,zero,0,1,0,0,0\n")); },
              ThrowsMessage<Error>(AllOf(HasSubstr("peg.csv:2:"), HasSubstr("value 3 ('zero') is not a number"))));
  // A number followed by letters is one bad value among 8 fields (it was "got 4 numbers").
  EXPECT_THAT([&] { LoadTrace(WriteTrace("t,x,y,z,qw,qx,qy,qz\n0,0,0,1.0abc,1,0,0,0\n")); },
              ThrowsMessage<Error>(HasSubstr("peg.csv:2: value 4 ('1.0abc') is not a number")));
  EXPECT_THAT([&] { LoadTrace(WriteTrace("t,x,y,z,qw,qx,qy,qz\n0, 0 ,0,0,1,0,0,0,\n")); },
              ThrowsMessage<Error>(HasSubstr("got 9 fields")));
}

TEST(TraceTest, SampleIndicesAreChecked) {
  EXPECT_THAT([&] { LoadTrace(WriteTrace(kGoodCsv, TraceYaml("peg", 0, 3))); },
              ThrowsMessage<Error>(AllOf(HasSubstr("trace.yaml:6:"), HasSubstr("release_sample 3"))));
  EXPECT_THAT([&] { LoadTrace(WriteTrace(kGoodCsv, TraceYaml("peg", 2, 1))); },
              ThrowsMessage<Error>(HasSubstr("release_sample 1 must lie in 2..2")));
  EXPECT_THAT([&] { LoadTrace(WriteTrace(kGoodCsv, TraceYaml("peg", -1, 1))); },
              ThrowsMessage<Error>(HasSubstr("grasp_sample -1")));
}

TEST(TraceTest, MissingCsvAndUnknownKeysAreNamed) {
  const std::string dir = MakeTempDir();
  WriteFile(dir + "/trace.yaml", TraceYaml());
  EXPECT_THAT([&] { LoadTrace(dir + "/trace.yaml"); },
              ThrowsMessage<Error>(AllOf(HasSubstr("peg.csv"), HasSubstr("cannot open"))));
  EXPECT_THAT([&] { LoadTrace(WriteTrace(kGoodCsv, TraceYaml() + "    grasp_smaple: 0\n")); },
              ThrowsMessage<Error>(HasSubstr("did you mean 'grasp_sample'")));
}

// A task's finger opening (metres between the pads) is read, written back exactly, and a
// bad one is refused with the file, line and column.
TEST(TraceTest, FingerOpeningIsReadWrittenAndChecked) {
  const Trace trace = LoadTrace(WriteTrace(kGoodCsv, TraceYaml() + "    finger_opening: 0.04\n"));
  ASSERT_TRUE(trace.tasks[0].finger_opening_m);
  EXPECT_EQ(*trace.tasks[0].finger_opening_m, 0.04);
  EXPECT_FALSE(LoadTrace(WriteTrace(kGoodCsv)).tasks[0].finger_opening_m);  // closed

  Trace written = trace;
  written.tasks[0].samples_file = "peg.csv";
  *written.tasks[0].finger_opening_m = 0.1 / 3;  // not exact in decimal: shortest round trip
  const std::string dir = MakeTempDir();
  WriteFile(dir + "/peg.csv", FormatTraceCsv(written.tasks[0]));
  WriteFile(dir + "/trace.yaml", FormatTraceYaml(written));
  EXPECT_EQ(LoadTrace(dir + "/trace.yaml").tasks[0].finger_opening_m, 0.1 / 3);

  // The opening is line 7 of the YAML, its value at column 21.
  for (const char* bad : {"-0.001", ".nan", "wide"}) {
    EXPECT_THAT(
        [&] { LoadTrace(WriteTrace(kGoodCsv, TraceYaml() + "    finger_opening: " + bad + "\n")); },
        ThrowsMessage<Error>(AllOf(HasSubstr("trace.yaml:7:21"), HasSubstr("finger"))))
        << bad;
  }
  TraceLoadOptions gripper;
  gripper.max_finger_opening_m = 0.08;
  EXPECT_THAT(
      [&] { LoadTrace(WriteTrace(kGoodCsv, TraceYaml() + "    finger_opening: 0.09\n"), gripper); },
      ThrowsMessage<Error>(
          AllOf(HasSubstr("trace.yaml:7:21"), HasSubstr("0.09 m is wider than the gripper opens "
                                                        "(gripper_opening 0.08 m)"))));
  EXPECT_EQ(LoadTrace(WriteTrace(kGoodCsv, TraceYaml() + "    finger_opening: 0.08\n"), gripper)
                .tasks[0]
                .finger_opening_m,
            0.08);
}

}  // namespace
}  // namespace asmv::sim
