#include "tools/mpi_run/mpi_run.h"

#include <mpi.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <list>
#include <string>
#include <thread>
#include <utility>

#include "tools/base/error.h"

namespace asmv::mpi {
namespace {

using planner::PartSet;
using planner::Vertex;
using run::Json;

// Rank 0 to a rank: a chunk, a JSON array of subassemblies (each an array of vertex
// indices); the empty array says stop. Messages between two ranks arrive in order.
constexpr int kChunkTag = 1;
// A rank to rank 0: {"seconds": wall time of the chunk, "settles": [settle records],
// "placements": [the records of every placement that builds one of the chunk's
// subassemblies, judged there]}.
constexpr int kResultTag = 2;
// How long a rank sleeps when it has nothing to settle and no message waits: short next to
// a settle, long enough that waiting costs no core.
constexpr auto kIdlePoll = std::chrono::milliseconds(1);

// A message being sent without blocking: its bytes stay alive until MPI is done with them.
struct Outgoing {
  std::string text;
  MPI_Request request = MPI_REQUEST_NULL;
};

class Mailbox {
 public:
  void Send(std::string text, int to, int tag) {
    outgoing_.push_back({std::move(text)});
    Outgoing& message = outgoing_.back();
    MPI_Isend(message.text.data(), static_cast<int>(message.text.size()), MPI_CHAR, to, tag,
              MPI_COMM_WORLD, &message.request);
    Reap();
  }
  // Forgets the messages MPI has finished sending.
  void Reap() {
    for (auto it = outgoing_.begin(); it != outgoing_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? outgoing_.erase(it) : std::next(it);
    }
  }
  // Waits until every message is sent.
  void Flush() {
    for (Outgoing& message : outgoing_) MPI_Wait(&message.request, MPI_STATUS_IGNORE);
    outgoing_.clear();
  }

 private:
  std::list<Outgoing> outgoing_;
};

std::string Receive(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(static_cast<size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ASMV_MPI_TEST_KILL="R:K": (R, K), or (-1, 0) when unset.
std::pair<int, int> KillHook() {
  const char* text = std::getenv("ASMV_MPI_TEST_KILL");
  int rank = -1, after = 0;
  if (text == nullptr || std::sscanf(text, "%d:%d", &rank, &after) != 2) return {-1, 0};
  return {rank, after};
}

}  // namespace

bool LaunchedAsRanks() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  return size != nullptr && std::atoi(size) > 1;
}

Session::Session() {
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() { Finalize(); }

void Session::Finalize() {
  if (finalized_) return;
  finalized_ = true;
  MPI_Finalize();
}

bool Session::AllTrue(bool mine) const {
  int value = mine ? 1 : 0, all = 0;
  MPI_Allreduce(&value, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  return all != 0;
}

void Session::Abort(int status) const {
  MPI_Abort(MPI_COMM_WORLD, status);
  std::_Exit(status);
}

DistributionStats SettleAcrossRanks(const Session& session, run::ValidationRun& run,
                                    const std::vector<PartSet>& sets, const ChunkOptions& options,
                                    const std::function<void(size_t, size_t)>& progress) {
  const int ranks = session.size();
  const size_t total = sets.size();
  const auto started = std::chrono::steady_clock::now();
  DistributionStats stats;
  stats.settled_by_rank.assign(ranks, 0);
  stats.chunks_by_rank.assign(ranks, 0);
  stats.judged_by_rank.assign(ranks, 0);
  size_t next = 0, done = 0;
  double measured_s = 0;
  size_t measured = 0;
  // Guided by cost: as many settles as fit the target time at the mean measured so far (one
  // before anything is measured), never more than a share of what is left.
  const auto take_chunk = [&] {
    size_t count = 1;
    if (measured > 0 && measured_s > 0) {
      count = static_cast<size_t>(std::max(1.0, options.target_s / (measured_s / measured)));
    }
    const size_t share = (total - next) / (static_cast<size_t>(options.tail_split) * ranks);
    count = std::min({count, std::max<size_t>(share, 1), total - next});
    std::vector<PartSet> chunk(sets.begin() + next, sets.begin() + next + count);
    next += count;
    return chunk;
  };
  const auto record = [&](int rank, size_t count, double seconds) {
    done += count;
    measured += count;
    measured_s += seconds;
    stats.settled_by_rank[rank] += count;
    ++stats.chunks_by_rank[rank];
    if (progress) progress(done, total);
  };

  Mailbox mailbox;
  const auto send_chunk = [&](int to) {
    Json chunk = Json::array();
    for (const PartSet& parts : take_chunk()) {
      Json members = Json::array();
      for (Vertex v : parts.Members()) members.push_back(v.value());
      chunk.push_back(std::move(members));
    }
    mailbox.Send(chunk.dump(), to, kChunkTag);
  };
  for (int to = 1; to < ranks; ++to) {
    for (int k = 0; k < options.in_flight && next < total; ++k) send_chunk(to);
  }
  while (done < total) {
    int waiting = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kResultTag, MPI_COMM_WORLD, &waiting, &status);
    if (waiting) {
      const int from = status.MPI_SOURCE;
      const std::string where = "the result of rank " + std::to_string(from);
      Json reply;
      try {
        reply = Json::parse(Receive(status));
      } catch (const nlohmann::json::parse_error&) {
        throw Error(where + ": not JSON");
      }
      if (!reply.contains("settles") || !reply["settles"].is_array() ||
          !reply.contains("placements") || !reply["placements"].is_array() ||
          !reply.contains("seconds")) {
        throw Error(where + ": expected {\"seconds\", \"settles\", \"placements\"}");
      }
      for (const Json& line : reply["settles"]) {
        auto [parts, result] = run.ReadSettleRecord(line, where);
        run.Adopt(parts, std::move(result));
      }
      for (const Json& line : reply["placements"]) run.AdoptPlacementRecord(line, where);
      stats.judged_by_rank[from] += reply["placements"].size();
      record(from, reply["settles"].size(), reply["seconds"].get<double>());
      if (next < total) send_chunk(from);
      continue;
    }
    mailbox.Reap();
    if (next < total && (ranks <= options.root_settles_up_to || ranks == 1)) {
      const std::vector<PartSet> chunk = take_chunk();
      const auto start = std::chrono::steady_clock::now();
      run.Settle(chunk);
      record(0, chunk.size(), SecondsSince(start));
      continue;
    }
    std::this_thread::sleep_for(kIdlePoll);
  }
  for (int to = 1; to < ranks; ++to) mailbox.Send("[]", to, kChunkTag);
  mailbox.Flush();
  stats.mean_settle_s = measured > 0 ? measured_s / measured : 0;
  stats.wall_s = SecondsSince(started);
  return stats;
}

void ServeSettles(const Session& session, run::ValidationRun& run) {
  const auto [kill_rank, kill_after] = KillHook();
  const int part_count = static_cast<int>(run.plan().parts.size());
  Mailbox mailbox;
  for (int received = 0;; ++received) {
    // Polled rather than MPI_Probe, which spins a core: a rank waiting for its next chunk
    // leaves the core to the ranks that settle.
    MPI_Status status;
    for (int waiting = 0;;) {
      MPI_Iprobe(0, kChunkTag, MPI_COMM_WORLD, &waiting, &status);
      if (waiting) break;
      mailbox.Reap();
      std::this_thread::sleep_for(kIdlePoll);
    }
    const Json chunk = Json::parse(Receive(status));
    if (chunk.empty()) break;
    if (kill_rank == session.rank() && received >= kill_after) raise(SIGKILL);
    std::vector<PartSet> sets;
    for (const Json& members : chunk) {
      PartSet parts(part_count);
      for (const Json& v : members) parts.insert(Vertex(v.get<int>()));
      sets.push_back(std::move(parts));
    }
    const auto start = std::chrono::steady_clock::now();
    run.Settle(sets);
    Json reply;
    reply["settles"] = Json::array();
    reply["placements"] = Json::array();
    for (const PartSet& parts : sets) {
      reply["settles"].push_back(run.SettleRecord(parts));
      for (Json& placement : run.PlacementRecords(parts)) {
        reply["placements"].push_back(std::move(placement));
      }
    }
    reply["seconds"] = SecondsSince(start);
    mailbox.Send(reply.dump(), 0, kResultTag);
  }
  mailbox.Flush();
}

Json DistributionJson(const DistributionStats& stats) {
  Json json;
  json["ranks"] = stats.settled_by_rank.size();
  json["settled_by_rank"] = stats.settled_by_rank;
  json["chunks_by_rank"] = stats.chunks_by_rank;
  json["judged_by_rank"] = stats.judged_by_rank;
  json["mean_settle_s"] = stats.mean_settle_s;
  json["wall_s"] = stats.wall_s;
  return json;
}

}  // namespace asmv::mpi
