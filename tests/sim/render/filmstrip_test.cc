// Filmstrips of the shipped bridge's sequences (scenes/bridge/README.md has their verdicts
// worked by hand): where the marks are, read from the id buffer of each view and the colours
// of the shaded frame, never from stored pixels.

#include "sim/render/filmstrip.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "sim/plan_pipeline.h"
#include "sim/render/png_file.h"
#include "sim/render/scene_snapshot.h"
#include "sim/validation.h"
#include "tests/test_support.h"

namespace asmv::render {
namespace {

// A lit pixel of colour c is t * c with t in [ambient, ambient + diffuse] = [0.35, 1]
// (ShadeOptions defaults), each channel rounded once when lit per vertex and once more when
// the 2 x 2 supersamples are averaged; interpolation keeps the channels in proportion.
constexpr double kMinShade = 0.35;
constexpr double kShadeRounding = 3;  // 8-bit levels
// Of the pixels where the id buffer sees an object, the share that shows its fill colour:
// the rest are its outline and silhouette edges (1 pixel wide) and their antialiasing.
constexpr double kMinFillShare = 0.5;
// Where the id buffer sees an object and where its shaded pixels are agree to within the
// antialiased edge of the supersampled image: one pixel.
constexpr int kEdgeBlur_px = 1;
// The tipped beam covers other pixels than the beam as placed: far more than the edge blur
// of its outline (it turns about 28 degrees, scenes/bridge/README.md).
constexpr int kMinMovedPixels = 200;

constexpr ImageSize kSize{240, 180};

bool IsShadeOf(const Rgb& pixel, const Rgb& colour) {
  const double p[3] = {double(pixel.r), double(pixel.g), double(pixel.b)};
  const double c[3] = {double(colour.r), double(colour.g), double(colour.b)};
  const double t =
      (p[0] * c[0] + p[1] * c[1] + p[2] * c[2]) / (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  if (t < kMinShade - 0.02 || t > 1.02) return false;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(p[k] - t * c[k]) > kShadeRounding) return false;
  }
  return true;
}

// The pixel (x, y) of view `view` of a frame whose views are side by side.
Rgb ViewPixel(const FilmstripFrame& frame, int view, int x, int y) {
  return frame.image.At(view * kSize.width + x, y);
}

int CountShades(const FilmstripFrame& frame, int view, const Rgb& colour) {
  int count = 0;
  for (int y = 0; y < kSize.height; ++y) {
    for (int x = 0; x < kSize.width; ++x) count += IsShadeOf(ViewPixel(frame, view, x, y), colour);
  }
  return count;
}

// The pixels where `ids` sees object `id`, as y * width + x.
std::set<int> PixelsOf(const IdImage& ids, int id) {
  std::set<int> pixels;
  for (int k = 0; k < static_cast<int>(ids.ids.size()); ++k) {
    if (ids.ids[k] == id) pixels.insert(k);
  }
  return pixels;
}

// The one object `id` of `scene`, on its own.
RenderScene Only(const RenderScene& scene, int id) {
  RenderScene alone;
  for (const RenderObject& object : scene.objects) {
    if (object.id == id) alone.objects.push_back(object);
  }
  EXPECT_EQ(alone.objects.size(), 1u) << id;
  return alone;
}

const RenderObject& ObjectOf(const RenderScene& scene, int id) {
  for (const RenderObject& object : scene.objects) {
    if (object.id == id) return object;
  }
  ADD_FAILURE() << "no object " << id;
  return scene.objects.front();
}

// Where the id buffer sees `id`, the shaded view shows `colour` on most pixels, and, for a
// mark colour (`only_there`), nowhere outside the object's box on the image (grown by the
// edge blur). The context grey is not only there: the workstation's grey is nearly a shade
// of it.
void ExpectFilledWith(const FilmstripFrame& frame, int view, const IdImage& ids, int id,
                      const Rgb& colour, bool only_there = true) {
  const std::set<int> pixels = PixelsOf(ids, id);
  ASSERT_FALSE(pixels.empty()) << id;
  int x0 = kSize.width, x1 = -1, y0 = kSize.height, y1 = -1, filled = 0;
  for (int k : pixels) {
    const int x = k % kSize.width, y = k / kSize.width;
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    filled += IsShadeOf(ViewPixel(frame, view, x, y), colour);
  }
  EXPECT_GE(filled, kMinFillShare * pixels.size()) << id;
  if (!only_there) return;
  for (int y = 0; y < kSize.height; ++y) {
    for (int x = 0; x < kSize.width; ++x) {
      if (!IsShadeOf(ViewPixel(frame, view, x, y), colour)) continue;
      EXPECT_TRUE(x >= x0 - kEdgeBlur_px && x <= x1 + kEdgeBlur_px && y >= y0 - kEdgeBlur_px &&
                  y <= y1 + kEdgeBlur_px)
          << "pixel (" << x << ", " << y << ") of object " << id << "'s colour outside its box";
    }
  }
}

class FilmstripTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::PlanRequest request;
    request.scene_path = ::asmv::testing::SourceDir() + "/scenes/bridge";
    request.options.sequence_limit = 1;
    plan_ = std::make_shared<const sim::PlanResult>(sim::RunPlanPipeline(request));
    validator_ = std::make_unique<sim::SequenceValidator>(
        plan_->scene, std::shared_ptr<const sim::ReplayResult>(plan_, &plan_->replay),
        plan_->graph);
    renderer_ = std::make_unique<Renderer>();
  }
  static void TearDownTestSuite() {
    renderer_.reset();
    validator_.reset();
    plan_.reset();
  }

  // Scene::parts index of a part id.
  static int Part(const std::string& id) {
    for (int k = 0; k < static_cast<int>(plan_->scene->parts.size()); ++k) {
      if (plan_->scene->parts[k].id == id) return k;
    }
    ADD_FAILURE() << id;
    return -1;
  }

  // The tasks of the given part ids, in order.
  static std::vector<planner::Vertex> Sequence(const std::vector<std::string>& ids) {
    std::vector<planner::Vertex> sequence;
    for (const std::string& id : ids) {
      for (int t = 0; t < static_cast<int>(plan_->replay.tasks.size()); ++t) {
        if (plan_->replay.tasks[t].part == id) sequence.push_back(planner::Vertex(t));
      }
    }
    EXPECT_EQ(sequence.size(), ids.size());
    return sequence;
  }

  struct Judged {
    sim::SequenceVerdict verdict;
    Filmstrip strip;
  };

  static Judged Film(const std::vector<std::string>& ids) {
    const std::vector<planner::Vertex> sequence = Sequence(ids);
    Judged judged;
    judged.verdict = validator_->Judge(sequence);
    FilmstripOptions options;
    options.size = kSize;
    judged.strip = RenderSequenceFilmstrip(*renderer_, *plan_->scene, plan_->replay, sequence,
                                           &judged.verdict, options);
    return judged;
  }

  static IdImage Ids(const Filmstrip& strip, const RenderScene& scene) {
    return renderer_->RenderIds(scene, strip.camera, strip.size);
  }

  static std::shared_ptr<const sim::PlanResult> plan_;
  static std::unique_ptr<sim::SequenceValidator> validator_;
  static std::unique_ptr<Renderer> renderer_;
};

std::shared_ptr<const sim::PlanResult> FilmstripTest::plan_;
std::unique_ptr<sim::SequenceValidator> FilmstripTest::validator_;
std::unique_ptr<Renderer> FilmstripTest::renderer_;

// README, rank 4: the beam on post_a alone tips at step 1.
TEST_F(FilmstripTest, UnstableStepShowsTheFailingPartAndWhereItSettled) {
  const Judged judged = Film({"post_a", "beam", "post_b", "tower"});
  ASSERT_EQ(judged.verdict.verdict, sim::Verdict::kUnstable);
  ASSERT_EQ(judged.verdict.step, 1);
  const Filmstrip& strip = judged.strip;
  ASSERT_EQ(strip.frames.size(), 2u);  // the strip ends at the failing step
  EXPECT_EQ(strip.frames[0].verdict, sim::Verdict::kValid);
  EXPECT_TRUE(strip.frames[0].marks.empty());
  const FilmstripFrame& frame = strip.frames[1];
  EXPECT_EQ(frame.part, "beam");
  EXPECT_EQ(frame.verdict, sim::Verdict::kUnstable);
  ASSERT_EQ(frame.views.size(), 2u);
  EXPECT_EQ(frame.views[0].label, "as placed");
  EXPECT_EQ(frame.views[1].label, "after settling");
  EXPECT_EQ(frame.image.width, 2 * kSize.width);
  EXPECT_EQ(frame.image.height, kSize.height);
  const int beam = Part("beam"), post_a = Part("post_a");

  // The marks: the beam fails, and it (alone) moved.
  ASSERT_EQ(frame.marks.size(), 2u);
  EXPECT_EQ(frame.marks[0].kind, FilmstripMark::Kind::kFailing);
  EXPECT_EQ(frame.marks[0].object, beam);
  EXPECT_EQ(frame.marks[1].kind, FilmstripMark::Kind::kMoved);
  EXPECT_EQ(frame.marks[1].object, beam);
  // README: it lands 40 mm and 28 degrees from its assembled pose; more than the 1 mm and
  // 1 degree thresholds by far.
  EXPECT_GT(frame.marks[1].drift_m, 0.01);
  EXPECT_GT(frame.marks[1].tilt_deg, 10);
  EXPECT_NE(frame.caption.find("moved in magenta: beam"), std::string::npos) << frame.caption;

  // As placed, the beam in the failing colour; after settling, in the moved colour; post_a
  // in the context colour in both.
  const IdImage placed = Ids(strip, frame.views[0].scene);
  const IdImage settled = Ids(strip, frame.views[1].scene);
  ExpectFilledWith(frame, 0, placed, beam, kFailingColour);
  ExpectFilledWith(frame, 1, settled, beam, kMovedColour);
  ExpectFilledWith(frame, 0, placed, post_a, kContextColour, false);
  ExpectFilledWith(frame, 1, settled, post_a, kContextColour, false);
  EXPECT_EQ(CountShades(frame, 0, kMovedColour), 0);
  EXPECT_EQ(CountShades(frame, 1, kFailingColour), 0);

  // The beam alone covers other pixels once settled; post_a alone the same ones.
  const std::set<int> beam_placed = PixelsOf(Ids(strip, Only(frame.views[0].scene, beam)), beam);
  const std::set<int> beam_settled = PixelsOf(Ids(strip, Only(frame.views[1].scene, beam)), beam);
  std::vector<int> changed;
  std::set_symmetric_difference(beam_placed.begin(), beam_placed.end(), beam_settled.begin(),
                                beam_settled.end(), std::back_inserter(changed));
  EXPECT_GT(changed.size(), kMinMovedPixels);
  EXPECT_EQ(PixelsOf(Ids(strip, Only(frame.views[0].scene, post_a)), post_a),
            PixelsOf(Ids(strip, Only(frame.views[1].scene, post_a)), post_a));
  // ... and the tipped beam is lower: its lowest vertex below post_a's top (z = 100 mm).
  double lowest_z = 1;
  for (const Eigen::Vector3d& p : ObjectOf(frame.views[1].scene, beam).mesh_W.vertices) {
    lowest_z = std::min(lowest_z, p.z());
  }
  EXPECT_LT(lowest_z, 0.1 - 0.01);
}

// README, rank 11: once the tower stands, the gripper's palm runs into it placing post_b.
TEST_F(FilmstripTest, BlockedStepShowsThePartTheRobotAndTheBlocker) {
  const Judged judged = Film({"tower", "post_b", "post_a", "beam"});
  ASSERT_EQ(judged.verdict.verdict, sim::Verdict::kBlocked);
  ASSERT_EQ(judged.verdict.step, 1);
  ASSERT_EQ(judged.strip.frames.size(), 2u);
  const FilmstripFrame& frame = judged.strip.frames[1];
  ASSERT_EQ(frame.views.size(), 1u);
  EXPECT_EQ(frame.views[0].label, "at the contact");
  const int tower = Part("tower"), post_b = Part("post_b");
  std::vector<std::string> marks;
  for (const FilmstripMark& mark : frame.marks) {
    marks.push_back(std::string(FilmstripMarkName(mark.kind)) + " " + mark.name);
  }
  EXPECT_EQ(marks,
            (std::vector<std::string>{"failing post_b", "failing gripper_base", "blocker tower"}));
  const RenderScene& scene = frame.views[0].scene;
  EXPECT_EQ(ObjectOf(scene, tower).colour, kBlockerColour);
  EXPECT_EQ(ObjectOf(scene, post_b).colour, kFailingColour);
  EXPECT_EQ(ObjectOf(scene, frame.marks[1].object).colour, kFailingColour);
  EXPECT_GE(frame.marks[1].object, kRobotLinkId);
  const IdImage ids = Ids(judged.strip, scene);
  ExpectFilledWith(frame, 0, ids, tower, kBlockerColour);
  EXPECT_GT(CountShades(frame, 0, kFailingColour), 0);
  EXPECT_EQ(CountShades(frame, 0, kMovedColour), 0);
}

// README, rank 1: valid; no failure marks anywhere, the step's part in orange.
TEST_F(FilmstripTest, ValidSequenceHasNoFailureMarks) {
  const Judged judged = Film({"post_a", "post_b", "beam", "tower"});
  ASSERT_EQ(judged.verdict.verdict, sim::Verdict::kValid);
  ASSERT_EQ(judged.strip.frames.size(), 4u);
  for (const FilmstripFrame& frame : judged.strip.frames) {
    EXPECT_EQ(frame.verdict, sim::Verdict::kValid);
    EXPECT_TRUE(frame.marks.empty());
    ASSERT_EQ(frame.views.size(), 1u);
    EXPECT_EQ(frame.image.width, kSize.width);
    for (const Rgb& colour : {kFailingColour, kBlockerColour, kMovedColour}) {
      EXPECT_EQ(CountShades(frame, 0, colour), 0) << frame.step;
    }
    ExpectFilledWith(frame, 0, Ids(judged.strip, frame.views[0].scene), frame.scene_part,
                     kHighlightColour);
  }
}

TEST_F(FilmstripTest, SameBytesForTheSameInput) {
  const Judged a = Film({"post_a", "beam", "post_b", "tower"});
  const Judged b = Film({"post_a", "beam", "post_b", "tower"});
  ASSERT_EQ(a.strip.frames.size(), b.strip.frames.size());
  for (size_t k = 0; k < a.strip.frames.size(); ++k) {
    EXPECT_EQ(EncodePng(a.strip.frames[k].image), EncodePng(b.strip.frames[k].image)) << k;
    EXPECT_EQ(a.strip.frames[k].caption, b.strip.frames[k].caption);
  }
}

TEST_F(FilmstripTest, NoVerdictIsAPlainStripAndBadInputIsAnError) {
  const std::vector<planner::Vertex> sequence = Sequence({"post_a", "beam", "post_b", "tower"});
  FilmstripOptions options;
  options.size = kSize;
  const Filmstrip strip =
      RenderSequenceFilmstrip(*renderer_, *plan_->scene, plan_->replay, sequence, nullptr, options);
  EXPECT_EQ(strip.frames.size(), 4u);
  for (const FilmstripFrame& frame : strip.frames) EXPECT_TRUE(frame.marks.empty());
  ::asmv::testing::ExpectError(
      [&] {
        RenderSequenceFilmstrip(*renderer_, *plan_->scene, plan_->replay,
                                std::vector<planner::Vertex>(sequence.begin(), sequence.end() - 1),
                                nullptr, options);
      },
      {"bridge", "each of the 4 tasks once"});
  sim::SequenceVerdict wrong;
  wrong.verdict = sim::Verdict::kUnstable;
  wrong.step = 4;
  ::asmv::testing::ExpectError(
      [&] {
        RenderSequenceFilmstrip(*renderer_, *plan_->scene, plan_->replay, sequence, &wrong,
                                options);
      },
      {"failing step 4"});
}

}  // namespace
}  // namespace asmv::render
