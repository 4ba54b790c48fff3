#include "planner/assembly_tree.h"

#include <random>

#include "tools/base/error.h"

namespace asmv::planner {

AssemblyTree::AssemblyTree(const PrecedenceGraph& graph)
    : part_count_(graph.part_count()),
      successors_(graph.part_count()),
      predecessor_count_(graph.part_count(), 0) {
  // The reduction enables each part at the same moment as the full graph, with fewer edges
  // to walk per step.
  for (const auto& [before, after] : graph.TransitiveReduction()) {
    successors_[before.value()].push_back(after);
    ++predecessor_count_[after.value()];
  }
}

AssemblyTree::Cursor::Cursor(const AssemblyTree& tree)
    : tree_(&tree),
      n_(tree.part_count_),
      children_(static_cast<size_t>(n_) * n_),
      child_count_(n_ + 1, 0),
      position_(n_, 0),
      missing_preds_(tree.predecessor_count_) {
  path_.reserve(n_);
  for (int p = 0; p < n_; ++p) {
    if (missing_preds_[p] == 0) children_[child_count_[0]++] = Vertex(p);
  }
}

// Chooses child `position` at `depth`, places it and builds the child list one level down:
// the remaining children of this level in order, then the parts the choice enables.
void AssemblyTree::Cursor::Place(int depth, int position) {
  const Vertex* row = &children_[static_cast<size_t>(depth) * n_];
  const Vertex part = row[position];
  position_[depth] = position;
  path_.push_back(part);
  if (depth + 1 == n_) return;
  Vertex* next = &children_[static_cast<size_t>(depth + 1) * n_];
  int count = 0;
  for (int k = 0; k < child_count_[depth]; ++k) {
    if (k != position) next[count++] = row[k];
  }
  for (Vertex s : tree_->successors_[part.value()]) {
    if (--missing_preds_[s.value()] == 0) next[count++] = s;
  }
  child_count_[depth + 1] = count;
}

void AssemblyTree::Cursor::Unplace(int depth) {
  const Vertex part = path_.back();
  path_.pop_back();
  if (depth + 1 == n_) return;
  for (Vertex s : tree_->successors_[part.value()]) ++missing_preds_[s.value()];
}

void AssemblyTree::Cursor::DescendLeftmost(int depth) {
  for (int d = depth; d < n_; ++d) {
    ASMV_CHECK(child_count_[d] > 0);  // an acyclic graph always has a next part
    Place(d, 0);
  }
}

bool AssemblyTree::Cursor::Next() {
  if (done_) return false;
  for (int d = n_ - 1; d >= 0; --d) {
    Unplace(d);
    if (position_[d] + 1 < child_count_[d]) {
      Place(d, position_[d] + 1);
      DescendLeftmost(d + 1);
      return true;
    }
  }
  done_ = true;
  return false;
}

AssemblyTree::Cursor AssemblyTree::Begin() const {
  ASMV_CHECK(part_count_ > 0);
  Cursor cursor(*this);
  cursor.DescendLeftmost(0);
  return cursor;
}

AssemblyTree::Cursor AssemblyTree::At(const SequenceIndex& index, const mpz_class& rank) const {
  ASMV_CHECK(index.part_count() == part_count_ && part_count_ > 0);
  Cursor cursor(*this);
  if (rank < 0 || rank >= index.total()) {
    cursor.done_ = true;
    return cursor;
  }
  mpz_class remaining = rank;
  PartSet placed(part_count_);
  for (int d = 0; d < part_count_; ++d) {
    const Vertex* row = &cursor.children_[static_cast<size_t>(d) * part_count_];
    int chosen = -1;
    for (int k = 0; k < cursor.child_count_[d]; ++k) {
      placed.insert(row[k]);
      const mpz_class below = index.Completions(placed);
      if (remaining < below) {
        chosen = k;
        break;
      }
      remaining -= below;
      placed.erase(row[k]);
    }
    ASMV_CHECK(chosen >= 0);
    cursor.Place(d, chosen);
  }
  return cursor;
}

std::optional<mpz_class> AssemblyTree::Rank(const SequenceIndex& index,
                                            std::span<const Vertex> sequence) const {
  ASMV_CHECK(index.part_count() == part_count_ && part_count_ > 0);
  ASMV_CHECK(static_cast<int>(sequence.size()) == part_count_);
  // Down the tree as At() goes, adding up the subtrees of the children passed over.
  Cursor cursor(*this);
  mpz_class rank = 0;
  PartSet placed(part_count_);
  for (int d = 0; d < part_count_; ++d) {
    const Vertex* row = &cursor.children_[static_cast<size_t>(d) * part_count_];
    int chosen = -1;
    for (int k = 0; k < cursor.child_count_[d] && chosen < 0; ++k) {
      if (row[k] == sequence[d]) {
        chosen = k;
      } else {
        placed.insert(row[k]);
        rank += index.Completions(placed);
        placed.erase(row[k]);
      }
    }
    if (chosen < 0) return std::nullopt;
    placed.insert(sequence[d]);
    cursor.Place(d, chosen);
  }
  return rank;
}

std::vector<Vertex> AssemblyTree::Sequence(const SequenceIndex& index,
                                           const mpz_class& rank) const {
  Cursor cursor = At(index, rank);
  ASMV_CHECK(!cursor.done());
  return {cursor.sequence().begin(), cursor.sequence().end()};
}

std::vector<std::vector<Vertex>> AssemblyTree::Sample(const SequenceIndex& index, int count,
                                                      uint64_t seed) const {
  // A uniform rank below the total, by rejection on random bits from a standard engine
  // (std::mt19937_64's output is fixed by the standard, so samples are portable).
  std::mt19937_64 engine(seed);
  const size_t bits = mpz_sizeinbase(index.total().get_mpz_t(), 2);
  std::vector<std::vector<Vertex>> samples;
  for (int s = 0; s < count; ++s) {
    mpz_class rank;
    do {
      rank = 0;
      for (size_t taken = 0; taken < bits; taken += 64) {
        const size_t width = std::min<size_t>(64, bits - taken);
        const uint64_t chunk = width == 64 ? engine() : engine() & ((uint64_t{1} << width) - 1);
        rank <<= static_cast<mp_bitcnt_t>(width);
        mpz_class piece;
        mpz_import(piece.get_mpz_t(), 1, 1, sizeof(chunk), 0, 0, &chunk);
        rank += piece;
      }
    } while (rank >= index.total());
    samples.push_back(Sequence(index, rank));
  }
  return samples;
}

}  // namespace asmv::planner
