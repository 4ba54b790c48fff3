#pragma once
// Convex decomposition of a closed part mesh for collision, keeping holes and clearances
// open: the mesh itself is cut by planes (no voxels), so a piece never reaches into free
// space by more than the concavity threshold.
//
// Method. Each connected piece (at first, each shell of the mesh) is accepted when two
// distances are at most `max_concavity_m`: its concavity, the largest distance from a
// point of the piece's surface (cut faces included) to the surface of its convex hull,
// certified by a branch-and-bound over the piece's triangles refined down to
// `concavity_resolution_m`; and the largest distance from a point of the hull's surface
// to the piece's surface, sampled (this one sees features thinner than twice the
// threshold, such as a hole in a thin sheet), or bounded without sampling when the
// concavity alone shows it small: the hull's points deeper than the concavity then lie all
// inside the piece, which a point's winding number tells, and no point of the hull's
// surface is farther from them than e |v - c| / r (e the concavity bound, c that point at
// depth r, v the farthest hull vertex). Otherwise the piece is cut by the plane
// that leaves the least hull-minus-piece volume on its two sides together (then on the
// worse side), among planes through its deepest reflex edges (the bisector of the edge's
// two faces, each face's plane, and the axis-aligned planes of the part frame that
// contain the edge). The cut is an exact clip of the closed triangle mesh with the
// cross-section capped (holes included), so both sides stay closed; a cut whose sides are
// not both closed (checked by their edges: every directed edge matched by its reverse) or
// do not add up to the piece's volume is not taken, the next best plane is. Then each
// side's flat regions that the cut crossed (earlier caps) are triangulated afresh without
// the vertices no edge needs, so triangles do not pile up over many cuts. By default the
// mesh is decomposed in its canonical frame (DecompositionOptions::canonical_frame), so
// that the "part frame" above is the canonical one and the pieces do not depend on where
// the mesh is placed. A piece whose hull
// is flat or thinner than `concavity_resolution_m` across one of its faces (a sliver
// left between two nearby cuts) is dropped, never returned: its whole body lies within
// that distance of the neighbouring pieces' surface, and physics cannot use a flat hull.
// So is a flake, a piece whose mean thickness (twice its volume over its surface area) is
// under `concavity_resolution_m` (two faces nearly back to back, folded or not: it holds
// less volume than a layer that thin over its surface). A cut takes the vertices within
// the CAD flatness of its plane (1e-5 of the part's diagonal, at most
// `concavity_resolution_m`: exported CAD faces lie up to about 1e-6 of the size off one
// plane) as on the plane and moves them onto it, and a cut whose cross-section has a loop
// of no area (a fin) is not taken. The fidelity counts the dropped slivers and their volume.
// Everything is single-threaded and deterministic: same mesh and options, same pieces, bit for bit.
//
// Results can be cached on disk in a directory the caller names (none by default), keyed by
// the mesh's bytes and the options that change the result; a second run loads them. A cache
// file that is unreadable, of another format version or fails its checksum is ignored and
// rewritten.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "parts/collision_shape.h"
#include "parts/mesh.h"

namespace asmv::parts {

/// Options of Decompose. Lengths in metres. All but cache_dir and mesh_name are part of the
/// cache key.
struct DecompositionOptions {
  /// Largest accepted concavity of a piece (see the file comment). A piece's hull reaches
  /// at most about this far into space the mesh leaves free, so choose at most half the
  /// smallest radial clearance the part must keep open (0.05 mm suits clearances of
  /// 0.1 mm and more).
  double max_concavity_m = 0.05e-3;
  /// Resolution of the concavity bound: triangles are subdivided down to this size before
  /// sampled values are trusted (the distance is 1-Lipschitz, so the sampled bound is off
  /// by less than this).
  double concavity_resolution_m = 0.005e-3;
  /// Stop splitting at this many pieces (the fidelity then says the threshold was not met).
  int max_pieces = 2048;
  /// Reflex edges tried as cut planes per split (the deepest ones).
  int reflex_edge_candidates = 8;
  /// When positive, the threshold relative to the part's size: max_concavity_m is replaced
  /// by this fraction of the largest side of the mesh's bounding box in its canonical frame,
  /// and concavity_resolution_m by the same fraction of it as they have by default (1/10).
  /// E.g. 0.01 for 1%.
  double max_concavity_fraction = 0.0;
  /// Decompose in the mesh's canonical frame (CanonicalFrameOf, coordinates rounded there
  /// to about 1e-9 of the part's size), then move the pieces back to P, so that the same
  /// mesh placed anywhere gives the same pieces, moved with it (the default); false: in P
  /// as given, where the axis-aligned cut planes follow the part frame and the pieces
  /// depend on the placement.
  bool canonical_frame = true;
  /// Work budget per mesh in elementary steps (see the file comment), about 5 million a
  /// second on one core; 0 (the default): 5e7 plus 1e5 per triangle of the mesh, which
  /// stops a runaway of a small mesh within about ten seconds and leaves large CAD meshes
  /// the work they need (the shipped scenes' parts take at most 3.2 million steps).
  std::int64_t max_work = 0;
  /// Directory of the cache (created when missing), read and written; empty: no cache. Not
  /// part of the cache key.
  std::string cache_dir;
  /// Name of the mesh (e.g. its file) used in error messages. Not part of the cache key.
  std::string mesh_name;
};

/// How well the pieces represent the mesh.
struct DecompositionFidelity {
  int piece_count = 0;
  double mesh_volume_m3 = 0.0;  ///< volume of the closed input mesh
  double hull_volume_m3 = 0.0;  ///< sum of the pieces' hull volumes
  /// (hull_volume - mesh_volume) / mesh_volume. The pieces are cut from the mesh, so
  /// this is the relative volume the hulls add to the part (overlaps of hulls counted
  /// twice, so it is an upper bound of the union's error).
  double volume_error = 0.0;
  /// Certified upper bound over all pieces of the distance from the piece's surface to its
  /// hull's surface (how far the collision surface departs from the mesh surface).
  double max_concavity_m = 0.0;
  /// Largest distance from a point on a piece hull's surface to its piece's surface,
  /// sampled to a resolution of `excess_sample_step_m` (the true value exceeds it by at
  /// most that much), or for a piece whose concavity bound shows it small, that upper
  /// bound (see the file comment): how far the collision geometry reaches into free
  /// space.
  double max_excess_m = 0.0;
  double excess_sample_step_m = 0.0;
  /// Every piece met max_concavity_m (false when max_pieces stopped the splitting or a
  /// piece could not be split further).
  bool threshold_met = true;
  /// T-junctions of the input (a vertex lying on another triangle's edge) that were closed
  /// by splitting that edge before decomposing.
  int t_junctions_repaired = 0;
  /// Degenerate input triangles (a repeated vertex) that were dropped.
  int degenerate_triangles_dropped = 0;
  /// Pieces dropped because their hull was flat or thinner than concavity_resolution_m
  /// (see the file comment), and their total volume (m^3, part of mesh_volume_m3 that no
  /// piece covers; volume_error counts it as missing hull volume).
  int slivers_dropped = 0;
  double sliver_volume_m3 = 0.0;
  /// The threshold and resolution used (max_concavity_fraction turned into lengths).
  double threshold_m = 0.0;
  double resolution_m = 0.0;
  /// Work spent (DecompositionOptions::max_work), and whether the budget ran out (then
  /// threshold_met is false and the remaining pieces were accepted unchecked).
  std::int64_t work = 0;
  bool work_budget_exhausted = false;
};

/// Convex pieces of a mesh and their fidelity.
struct Decomposition {
  std::vector<ConvexPiece> pieces;  ///< hull vertices in the mesh's frame (part frame P)
  DecompositionFidelity fidelity;
  bool loaded_from_cache = false;  ///< true when read from the cache instead of computed
};

/// Decomposes the closed, outward-oriented `mesh` (part frame P, metres) into convex
/// pieces. Identical vertices are joined, degenerate triangles dropped and T-junctions
/// closed first. Throws asmv::Error naming `options.mesh_name` when the mesh has no
/// triangles, has non-finite or out-of-range data, is not closed (the message gives an
/// open edge in millimetres), is inward-oriented or has no volume, or when the options
/// are invalid. A cache that cannot be written is not an error (the result is returned).
Decomposition Decompose(const TriangleMesh& mesh, const DecompositionOptions& options = {});

/// Decomposes `meshes[i]` with `options[i]` (one entry for all, or one per mesh) on `jobs`
/// threads (0: one per hardware thread), each mesh on one thread: the results, in order,
/// are those of Decompose whatever `jobs`. Throws the error of the first mesh (in order)
/// that fails.
std::vector<Decomposition> DecomposeEach(const std::vector<const TriangleMesh*>& meshes,
                                         const std::vector<DecompositionOptions>& options,
                                         int jobs);

/// The canonical frame C of a closed, outward `mesh` in its frame P, X_PC: origin at the
/// centroid of its volume, axes along the principal axes of its volume's second moment,
/// in increasing order of spread (x the least). Each axis points towards the
/// first vertex (in index order) of those farthest along it; where two or three spreads
/// are equal (within 1e-6 of the largest), the first axis of that set points towards the
/// first vertex farthest from the others' axis. Right-handed. Placing the mesh elsewhere
/// (moving its vertices by X_QP) gives X_QP * X_PC, up to rounding.
Eigen::Isometry3d CanonicalFrameOf(const TriangleMesh& mesh);

}  // namespace asmv::parts
