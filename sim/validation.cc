#include "sim/validation.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "sim/bullet/collision_world.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"

namespace asmv::sim {

namespace {

using planner::PartSet;

std::string Mm(double metres) { return Fixed(metres * 1000, 2) + " mm"; }

std::string StabilityCause(const StabilityResult& result) {
  if (result.verdict == StabilityVerdict::kDiverged) {
    return "the settling simulation diverged (" +
           (result.divergence ? result.divergence->description : std::string("no detail")) +
           ", time step " + Shortest(result.time_step_s) + " s)";
  }
  return result.cause;
}

// "; at their assembled poses the collision shapes of 1 reach 5.99 mm into the mesh of 3"
// when the collision shapes of task `moving`'s part, at its assembled (final) pose, reach
// into the mesh of task `obstacle`'s part there deeper than the scene's touch tolerance:
// then the sweep met the collision model, not the taught path. Nothing when they do not, or
// when the meshes are not loaded.
std::string AssembledOverlapNote(const Scene& scene, const ReplayResult& replay, int moving,
                                 int obstacle) {
  const TaskReplay& p = replay.tasks[moving];
  const TaskReplay& q = replay.tasks[obstacle];
  const parts::TriangleMesh& mesh_Q = scene.parts[q.scene_part].mesh_P;
  const auto& shapes_P = replay.part_shapes[p.scene_part];
  if (mesh_Q.triangles.empty() || shapes_P.empty()) return "";
  CollisionWorld world;
  world.AddObstacle(q.part, mesh_Q, q.X_WP_final);
  const BodyId body = world.AddMovingBody(p.part, shapes_P);
  SweepOptions options;
  options.touch_tolerance_m = scene.physics.touch_tolerance_m;
  const std::vector<Penetration> overlaps = world.Penetrations(body, p.X_WP_final, {}, options);
  if (overlaps.empty()) return "";
  return "; at their assembled poses the collision shapes of " + p.part + " reach " +
         Mm(overlaps.front().depth_m) + " into the mesh of " + q.part;
}

}  // namespace

const char* VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kValid: return "valid";
    case Verdict::kUnreachable: return "unreachable";
    case Verdict::kBlocked: return "blocked";
    case Verdict::kUnstable: return "unstable";
    case Verdict::kDiverged: return "diverged";
  }
  return "?";
}

StaticBodySpec WorkstationBody(const Scene& scene) {
  StaticBodySpec table;
  table.name = kWorkstationName;
  if (scene.workstation.mesh_path.empty()) {
    table.box_size_m = scene.workstation.table_size_m;
  } else {
    table.mesh_T = scene.workstation.mesh_T;
  }
  table.X_WT = scene.workstation.X_WT;
  table.friction = scene.workstation.friction;
  return table;
}

DynamicBodySpec AssembledPartBody(const Scene& scene, const ReplayResult& replay,
                                  planner::Vertex task) {
  const TaskReplay& taught = replay.tasks[task.value()];
  const ScenePart& part = scene.parts[taught.scene_part];
  DynamicBodySpec body;
  body.name = taught.part;
  body.shapes_P = replay.part_shapes[taught.scene_part];
  body.mass = part.mass;
  body.friction = part.friction;
  body.X_WP = taught.X_WP_final;
  return body;
}

StabilityOptions StabilityOptionsFor(const Scene& scene) {
  StabilityOptions options;
  options.dynamics.time_step_s = scene.physics.time_step_s;
  options.dynamics.gravity_m_s2 = scene.physics.gravity_m_s2;
  options.settle_time_s = scene.physics.settle_time_s;
  options.max_drift_m = scene.physics.stable_drift_m;
  options.max_tilt_deg = scene.physics.stable_tilt_rad * kDegPerRad;
  return options;
}

void SubassemblyBodies(const Scene& scene, const ReplayResult& replay, const PartSet& parts,
                       std::vector<StaticBodySpec>& statics, std::vector<DynamicBodySpec>& bodies) {
  statics = {WorkstationBody(scene)};
  bodies.clear();
  for (planner::Vertex v : parts.Members()) bodies.push_back(AssembledPartBody(scene, replay, v));
}

SettledSubassembly SettleSubassembly(const Scene& scene, const ReplayResult& replay,
                                     const PartSet& parts, const StabilityOptions& options) {
  std::vector<StaticBodySpec> statics;
  std::vector<DynamicBodySpec> bodies;
  SubassemblyBodies(scene, replay, parts, statics, bodies);
  DynamicsWorld world(options.dynamics);
  for (const StaticBodySpec& body : statics) world.AddStaticBody(body);
  std::vector<RigidBodyId> ids;
  for (const DynamicBodySpec& body : bodies) ids.push_back(world.AddDynamicBody(body));
  SettledSubassembly settled;
  settled.result = SettleWorld(world, options);
  settled.parts = parts.Members();
  for (RigidBodyId id : ids) settled.X_WP_end.push_back(world.State(id).X_WP);
  return settled;
}

SequenceValidator::SequenceValidator(std::shared_ptr<const Scene> scene,
                                     std::shared_ptr<const ReplayResult> replay,
                                     planner::PrecedenceGraph graph, ValidationOptions options)
    : scene_(std::move(scene)),
      replay_(std::move(replay)),
      graph_(std::move(graph)),
      options_(std::move(options)),
      stability_(options_.stability ? *options_.stability : StabilityOptionsFor(*scene_)) {
  ASMV_CHECK(graph_.part_count() == part_count());
  // Every settle builds the same parts again, in a world of its own: their convex pieces'
  // contact features are made once and shared.
  if (!stability_.dynamics.piece_cache) {
    stability_.dynamics.piece_cache = std::make_shared<ConvexPieceCache>();
  }
  if (options_.pair_sweeps) {
    ASMV_CHECK(!options_.pair_sweeps->later_parts_only &&
               (options_.pair_sweeps->with_robot || !options_.robot));
    hits_ = *options_.pair_sweeps;
    if (!options_.robot) hits_.robot.clear();
  } else {
    PairSweepOptions sweep_options;
    sweep_options.robot = options_.robot;
    sweep_options.later_parts_only = false;
    sweep_options.threads = std::max(1, options_.jobs);
    hits_ = SweepPairs(*scene_, *replay_, sweep_options);
  }
  stats_.casts = hits_.casts;
  stats_.sweeps = hits_.sweeps;
}

std::shared_ptr<const StabilityResult> SequenceValidator::SettleOne(const PartSet& parts) const {
  return std::make_shared<const StabilityResult>(
      SettleSubassembly(*scene_, *replay_, parts, stability_).result);
}

// Non-empty sets not settled yet, sorted by their bits, each once.
std::vector<PartSet> SequenceValidator::Unsettled(std::vector<PartSet> sets) const {
  std::erase_if(sets, [this](const PartSet& set) { return set.empty() || settled_.count(set.words()); });
  std::sort(sets.begin(), sets.end(),
            [](const PartSet& a, const PartSet& b) { return a.words() < b.words(); });
  sets.erase(std::unique(sets.begin(), sets.end()), sets.end());
  return sets;
}

void SequenceValidator::Settle(const std::vector<PartSet>& sets) {
  std::vector<PartSet> todo = Unsettled(sets);
  if (todo.empty()) return;
  // Largest first (by collision shapes, which the cost of a step grows with), so that the
  // last settles to start are short ones and no worker is left with a long one at the end.
  const auto shapes = [this](const PartSet& set) {
    size_t count = 0;
    for (planner::Vertex v : set.Members()) {
      count += replay_->part_shapes[replay_->tasks[v.value()].scene_part].size();
    }
    return count;
  };
  std::stable_sort(todo.begin(), todo.end(),
                   [&](const PartSet& a, const PartSet& b) { return shapes(a) > shapes(b); });
  // Workers take the next set from a shared counter; each result goes to its own slot, so
  // the outcome does not depend on which worker settled what. The calling thread hands
  // finished results to the callbacks as they come.
  std::vector<std::shared_ptr<const StabilityResult>> results(todo.size());
  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::condition_variable wake;
  std::vector<size_t> finished;  // guarded by mutex
  std::exception_ptr error;      // guarded by mutex
  const int jobs = std::clamp(options_.jobs, 1, static_cast<int>(todo.size()));
  std::vector<std::thread> workers;
  for (int t = 0; t < jobs; ++t) {
    workers.emplace_back([&] {
      for (size_t k = next++; k < todo.size(); k = next++) {
        std::shared_ptr<const StabilityResult> result;
        std::exception_ptr failure;
        try {
          result = SettleOne(todo[k]);
        } catch (...) {
          failure = std::current_exception();
        }
        std::lock_guard lock(mutex);
        if (failure) {
          if (!error) error = failure;
          next = todo.size();
        } else {
          results[k] = std::move(result);
        }
        finished.push_back(k);
        wake.notify_one();
      }
    });
  }
  size_t done = 0;
  while (done < todo.size()) {
    std::vector<size_t> batch;
    {
      std::unique_lock lock(mutex);
      wake.wait(lock, [&] { return !finished.empty() || error; });
      if (error) break;
      batch.swap(finished);
    }
    for (size_t k : batch) {
      ++done;
      if (options_.on_settled) options_.on_settled(todo[k], *results[k]);
    }
    if (options_.progress) options_.progress(done, todo.size());
  }
  for (std::thread& w : workers) w.join();
  if (error) std::rethrow_exception(error);
  for (size_t k = 0; k < todo.size(); ++k) {
    settled_[todo[k].words()] = results[k];
    ++stats_.subassemblies_settled;
  }
}

std::vector<PartSet> SequenceValidator::Unsettled(
    std::span<const std::vector<planner::Vertex>> sequences) const {
  std::vector<PartSet> sets;
  for (const std::vector<planner::Vertex>& sequence : sequences) {
    PartSet set(part_count());
    for (planner::Vertex part : sequence) {
      set.insert(part);
      sets.push_back(set);
    }
  }
  return Unsettled(std::move(sets));
}

std::vector<PartSet> SequenceValidator::Unsettled(const planner::SubassemblyLattice& lattice) const {
  std::vector<PartSet> sets;
  sets.reserve(lattice.size());
  for (planner::SubassemblyLattice::NodeId node = 0; node < lattice.size(); ++node) {
    sets.push_back(lattice.Parts(node));
  }
  return Unsettled(std::move(sets));
}

void SequenceValidator::Prepare(std::span<const std::vector<planner::Vertex>> sequences) {
  Settle(Unsettled(sequences));
}

void SequenceValidator::Prepare(const planner::SubassemblyLattice& lattice) {
  Settle(Unsettled(lattice));
}

std::shared_ptr<const StabilityResult> SequenceValidator::Settled(const PartSet& parts) const {
  const auto it = settled_.find(parts.words());
  return it == settled_.end() ? nullptr : it->second;
}

void SequenceValidator::Adopt(const PartSet& parts, std::shared_ptr<const StabilityResult> result) {
  settled_[parts.words()] = std::move(result);
}

void SequenceValidator::AdoptCheck(const PartSet& before, planner::Vertex part,
                                   PlacementCheck check) {
  adopted_checks_[std::make_pair(before.words(), part.value())] = std::move(check);
}

const PlacementCheck& SequenceValidator::Check(const PartSet& before, planner::Vertex vertex) {
  const int part = vertex.value();
  auto key = std::make_pair(before.words(), part);
  if (const auto it = checks_.find(key); it != checks_.end()) return it->second;
  if (const auto it = adopted_checks_.find(key); it != adopted_checks_.end()) {
    PlacementCheck adopted = std::move(it->second);
    adopted_checks_.erase(it);
    return checks_.emplace(std::move(key), std::move(adopted)).first->second;
  }
  ++stats_.placements_judged;
  PlacementCheck check;
  const TaskReplay& task = replay_->tasks[part];
  // Reach first: it does not depend on the order, and without it there is no motion to check.
  if (!task.unreachable.empty()) {
    check.verdict = Verdict::kUnreachable;
    check.unreachable = task.unreachable;
    check.cause = "the robot cannot reach " + std::to_string(task.unreachable.size()) +
                  " sample(s) of " + task.part + "'s task (first: sample " +
                  std::to_string(task.unreachable.front().index) + "); reach does not depend " +
                  "on the order, the task needs re-teaching";
    return checks_.emplace(std::move(key), std::move(check)).first->second;
  }
  // Then the part's own path, then the robot's motion, against every part in place; the
  // earliest contact names the blocker.
  for (const bool robot : {false, true}) {
    const auto& hits = robot ? hits_.robot : hits_.part;
    const planner::SweepHit* first = nullptr;
    int obstacle = -1;
    for (planner::Vertex v : before.Members()) {
      const int j = v.value();
      const auto it = hits.find({part, j});
      if (it != hits.end() && (!first || it->second.time_s < first->time_s)) {
        first = &it->second;
        obstacle = j;
      }
    }
    if (!first) continue;
    BlockingContact contact;
    contact.moving = first->moving_body;
    contact.obstacle = replay_->tasks[obstacle].part;
    contact.robot = robot;
    contact.sample = first->sample;
    contact.time_s = first->time_s;
    contact.point_W = Eigen::Vector3d(first->point_W[0], first->point_W[1], first->point_W[2]);
    contact.depth_m = first->depth_m;
    check.verdict = Verdict::kBlocked;
    check.cause = (robot ? "the robot's " + contact.moving + ", placing " + task.part + ","
                         : task.part + "'s taught path") +
                  " runs into " + contact.obstacle + " at sample " +
                  std::to_string(contact.sample) + " (" + Mm(contact.depth_m) + " deep)";
    if (!robot) check.cause += AssembledOverlapNote(*scene_, *replay_, part, obstacle);
    check.contact = std::move(contact);
    return checks_.emplace(std::move(key), std::move(check)).first->second;
  }
  PartSet after = before;
  after.insert(vertex);
  std::shared_ptr<const StabilityResult> settled = Settled(after);
  if (!settled) {
    Settle({after});
    settled = Settled(after);
  }
  if (settled->verdict != StabilityVerdict::kStable) {
    check.verdict =
        settled->verdict == StabilityVerdict::kDiverged ? Verdict::kDiverged : Verdict::kUnstable;
    check.cause = StabilityCause(*settled);
    check.stability = settled;
  }
  return checks_.emplace(std::move(key), std::move(check)).first->second;
}

SequenceVerdict SequenceValidator::Judge(std::span<const planner::Vertex> sequence) {
  ASMV_CHECK(static_cast<int>(sequence.size()) == part_count());
  SequenceVerdict verdict;
  std::vector<int> position(part_count(), -1);
  for (size_t k = 0; k < sequence.size(); ++k) position[sequence[k].value()] = static_cast<int>(k);
  for (const planner::Edge& edge : graph_.edges()) {
    if (position[edge.first.value()] > position[edge.second.value()]) {
      verdict.violates.push_back(edge);
    }
  }
  PartSet placed(part_count());
  for (size_t step = 0; step < sequence.size(); ++step) {
    const PlacementCheck& check = Check(placed, sequence[step]);
    if (check.verdict != Verdict::kValid) {
      verdict.verdict = check.verdict;
      verdict.step = static_cast<int>(step);
      verdict.part = sequence[step].value();
      verdict.check = &check;
      return verdict;
    }
    placed.insert(sequence[step]);
  }
  return verdict;
}

std::vector<planner::StepOutcome> SequenceValidator::Outcomes(
    const planner::SubassemblyLattice& lattice) {
  Prepare(lattice);
  std::vector<planner::StepOutcome> outcomes(lattice.transition_count());
  for (planner::SubassemblyLattice::NodeId node = 0; node < lattice.size(); ++node) {
    const PartSet before = lattice.Parts(node);
    const auto transitions = lattice.Transitions(node);
    for (size_t k = 0; k < transitions.size(); ++k) {
      outcomes[lattice.TransitionOffset(node) + k] =
          static_cast<planner::StepOutcome>(Check(before, transitions[k].part).verdict);
    }
  }
  return outcomes;
}

SequenceVerdict ReplaySequence(const Scene& scene, const ReplayResult& replay,
                               std::span<const planner::Vertex> sequence,
                               const ValidationOptions& options) {
  const int n = static_cast<int>(replay.tasks.size());
  ASMV_CHECK(static_cast<int>(sequence.size()) == n);
  const StabilityOptions stability = options.stability ? *options.stability : StabilityOptionsFor(scene);
  std::vector<StaticBodySpec> statics;
  std::vector<DynamicBodySpec> all_bodies;
  PartSet everything(n);
  for (int k = 0; k < n; ++k) everything.insert(planner::Vertex(k));
  SubassemblyBodies(scene, replay, everything, statics, all_bodies);  // indexed by task
  DynamicsWorld world(stability.dynamics);
  for (const StaticBodySpec& body : statics) world.AddStaticBody(body);
  std::vector<std::optional<RigidBodyId>> body_of(n);
  SequenceVerdict verdict;
  const auto fail = [&](Verdict v, int step) {
    verdict.verdict = v;
    verdict.step = step;
    verdict.part = sequence[step].value();
    return verdict;
  };
  for (int step = 0; step < n; ++step) {
    const int part = sequence[step].value();
    if (!replay.tasks[part].unreachable.empty()) return fail(Verdict::kUnreachable, step);
    std::vector<std::optional<Eigen::Isometry3d>> present(n);
    for (int k = 0; k < n; ++k) {
      if (body_of[k]) present[k] = world.State(*body_of[k]).X_WP;
    }
    const PairSweeps hits = SweepTaskAgainst(scene, replay, part, present, options.robot);
    if (!hits.part.empty() || !hits.robot.empty()) return fail(Verdict::kBlocked, step);
    body_of[part] = world.AddDynamicBody(all_bodies[part]);
    const StabilityResult settled = SettleWorld(world, stability);
    if (settled.verdict == StabilityVerdict::kDiverged) return fail(Verdict::kDiverged, step);
    if (settled.verdict == StabilityVerdict::kUnstable) return fail(Verdict::kUnstable, step);
  }
  return verdict;
}

}  // namespace asmv::sim
