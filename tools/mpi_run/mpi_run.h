#pragma once
// A validation run spread over the ranks of an MPI job (`mpirun -n N asmv validate ...`).
// Every rank plans the scene itself; rank 0 hands out the subassemblies to settle in chunks
// sized by the settle times measured so far, settles chunks itself between messages (in
// small jobs), adopts (and journals) every result the other ranks send back, and alone
// writes the result files. The rank that settles subassembly T also judges every placement
// (T - p, p) the run needs, since it has T's settle, and sends the judgements with it.
// A rank that dies loses only the chunks it holds: rank 0's journal has every adopted
// settle, so `--resume` carries on from there.
//
// Only this target sees MPI; the libraries it drives (asmv::validation_run and below) do not.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "planner/part_set.h"
#include "tools/validation_run/validation_run.h"

namespace asmv::mpi {

/// True when this process was started by Open MPI's mpirun as one rank of a job of more than
/// one rank (read from the environment mpirun sets; MPI itself is not touched).
bool LaunchedAsRanks();

/// MPI for the life of the object: MPI_Init on construction, MPI_Finalize on destruction.
/// One per process.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// True on every rank when `mine` is true on every rank (collective: all ranks call it).
  bool AllTrue(bool mine) const;
  /// MPI_Finalize now (the destructor then does nothing), e.g. before std::exit.
  void Finalize();
  /// Ends the whole job at once with `status` (MPI_Abort), from any rank.
  [[noreturn]] void Abort(int status) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  bool finalized_ = false;
};

/// How rank 0 sizes the chunks it hands out.
struct ChunkOptions {
  /// Wall time a chunk should take, from the mean settle time measured so far (s): long
  /// enough that messages cost little, short enough that the ranks finish together.
  double target_s = 0.25;
  /// A chunk holds at most the remaining sets divided by this many times the ranks, so that
  /// the last chunks are small.
  int tail_split = 2;
  /// Chunks a rank holds at once (one settling, the others waiting), so that it does not
  /// idle while rank 0 settles a chunk of its own before answering.
  int in_flight = 2;
  /// Rank 0 settles chunks itself only in jobs of at most this many ranks: while it settles
  /// it answers no one, which few ranks absorb with the chunks they hold and many would not.
  int root_settles_up_to = 4;
};

/// What the ranks did, for run.json.
struct DistributionStats {
  std::vector<size_t> settled_by_rank;  ///< subassemblies settled by each rank
  std::vector<size_t> chunks_by_rank;   ///< chunks each rank settled
  /// Placements judged by each rank and adopted by rank 0 (rank 0's own: 0; it judges what
  /// is left when it finishes, run.json's placements_judged).
  std::vector<size_t> judged_by_rank;
  double mean_settle_s = 0;  ///< measured mean wall time of one settle and its placements (s)
  double wall_s = 0;                    ///< wall time from the first chunk to the last result (s)
};

/// Rank 0: settles `sets` across the ranks of `session` (rank 0 included in small jobs,
/// ChunkOptions::root_settles_up_to) and adopts every result into `run` (settles journalled
/// there), with the placements the other ranks judged. `progress` gets (settled, total)
/// after each chunk. Returns when every set is settled and the other ranks have been told to
/// stop. Throws asmv::Error for a result that is not a settle or placement record.
DistributionStats SettleAcrossRanks(const Session& session, run::ValidationRun& run,
                                    const std::vector<planner::PartSet>& sets,
                                    const ChunkOptions& options = {},
                                    const std::function<void(size_t, size_t)>& progress = {});

/// Every other rank: settles the chunks rank 0 sends (in `run`, which writes nothing), judges
/// every placement the run needs that builds one of the chunk's subassemblies, and sends back
/// their settle and placement records, until rank 0 says stop.
///
/// For tests of losing a rank: when the environment variable ASMV_MPI_TEST_KILL is "R:K",
/// rank R kills itself (SIGKILL) on receiving its chunk K+1, as a crash would.
void ServeSettles(const Session& session, run::ValidationRun& run);

/// The run.json fields of `stats`: "ranks", "settled_by_rank", "chunks_by_rank",
/// "judged_by_rank", "mean_settle_s", "wall_s".
run::Json DistributionJson(const DistributionStats& stats);

}  // namespace asmv::mpi
