#include "parts/shapes.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "parts/polygon_triangulation.h"
#include "tools/base/error.h"
#include "tools/base/atomic_file.h"

namespace asmv::parts {
namespace {

// Relative difference of cap and polygon area taken for rounding (a failed
// triangulation misses, doubles or turns back whole triangles, far more than this).
constexpr double kCapAreaTolerance = 1e-9;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double SignedArea(const Polygon2d& polygon) {
  double twice_area = 0.0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    twice_area += Cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return 0.5 * twice_area;
}

void ValidatePolygon(const Polygon2d& polygon, const std::string& what) {
  if (polygon.size() < 3) {
    throw Error(what + ": a polygon needs at least 3 vertices, got " +
                std::to_string(polygon.size()));
  }
  for (size_t i = 0; i < polygon.size(); ++i) {
    if (!polygon[i].allFinite())
      throw Error(what + ": vertex " + std::to_string(i) + " is not finite");
    if (polygon[i] == polygon[(i + 1) % polygon.size()]) {
      throw Error(what + ": vertices " + std::to_string(i) + " and " +
                  std::to_string((i + 1) % polygon.size()) + " coincide");
    }
  }
  if (SignedArea(polygon) == 0.0) throw Error(what + ": the polygon has zero area");
}

void ValidateLength(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw Error(std::string(name) + " must be positive and finite, got " + std::to_string(value));
  }
}

void ValidateSegments(int segments) {
  if (segments < 3) throw Error("segments must be at least 3, got " + std::to_string(segments));
}

// True when the closed segments pq and rs share a point.
bool SegmentsMeet(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r,
                  const Eigen::Vector2d& s) {
  const double d1 = Cross(q - p, r - p), d2 = Cross(q - p, s - p);
  const double d3 = Cross(s - r, p - r), d4 = Cross(s - r, q - r);
  if (((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) &&
      ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))) {
    return true;
  }
  auto on = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
               double d) {
    return d == 0.0 && std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
           std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
  };
  return on(p, q, r, d1) || on(p, q, s, d2) || on(r, s, p, d3) || on(r, s, q, d4);
}

// Throws unless the loops (indices into `points`) are simple and disjoint: no two edges
// meet except consecutive edges of one loop at their shared vertex. Quadratic in the
// vertex count, which is small for drawn outlines.
void RequireDisjointSimpleLoops(const std::vector<Eigen::Vector2d>& points,
                                const std::vector<std::vector<int>>& loops) {
  struct Edge {
    int loop, index, a, b;
  };
  std::vector<Edge> edges;
  for (size_t l = 0; l < loops.size(); ++l) {
    for (size_t i = 0; i < loops[l].size(); ++i) {
      edges.push_back({static_cast<int>(l), static_cast<int>(i), loops[l][i],
                       loops[l][(i + 1) % loops[l].size()]});
    }
  }
  for (size_t i = 0; i < edges.size(); ++i) {
    for (size_t j = i + 1; j < edges.size(); ++j) {
      const Edge& e = edges[i];
      const Edge& f = edges[j];
      if (e.loop == f.loop && (e.b == f.a || f.b == e.a)) continue;  // neighbours share a vertex
      if (SegmentsMeet(points[e.a], points[e.b], points[f.a], points[f.b])) {
        throw Error("extrusion: the outline or a hole intersects itself or another loop (" +
                    std::string(e.loop == 0 ? "outline" : "hole " + std::to_string(e.loop - 1)) +
                    " edge " + std::to_string(e.index) + " meets " +
                    std::string(f.loop == 0 ? "outline" : "hole " + std::to_string(f.loop - 1)) +
                    " edge " + std::to_string(f.index) + ")");
      }
    }
  }
}


Eigen::Vector3f FacetNormal(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  const Eigen::Vector3d n =
      (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
  const double length = n.norm();
  return length > 0.0 ? Eigen::Vector3f((n / length).cast<float>()) : Eigen::Vector3f::Zero();
}

}  // namespace

TriangleMesh MakeBox(const Eigen::Vector3d& size_m) {
  ValidateLength(size_m.x(), "box size x");
  ValidateLength(size_m.y(), "box size y");
  ValidateLength(size_m.z(), "box size z");
  const double hx = 0.5 * size_m.x(), hy = 0.5 * size_m.y();
  const Polygon2d rectangle = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
  const Eigen::Isometry3d X_centre(Eigen::Translation3d(0.0, 0.0, -0.5 * size_m.z()));
  return TransformMesh(X_centre, MakeExtrusion(rectangle, {}, size_m.z()));
}

TriangleMesh MakeCylinder(double radius_m, double length_m, int segments) {
  ValidateLength(radius_m, "cylinder radius");
  ValidateLength(length_m, "cylinder length");
  const double h = 0.5 * length_m;
  return MakeRevolvedProfile({{0.0, -h}, {radius_m, -h}, {radius_m, h}, {0.0, h}}, segments);
}

TriangleMesh MakeTube(double inner_radius_m, double outer_radius_m, double length_m, int segments) {
  ValidateLength(inner_radius_m, "tube inner radius");
  ValidateLength(length_m, "tube length");
  if (!(outer_radius_m > inner_radius_m) || !std::isfinite(outer_radius_m)) {
    throw Error("tube outer radius must exceed the inner radius " + std::to_string(inner_radius_m) +
                ", got " + std::to_string(outer_radius_m));
  }
  const double h = 0.5 * length_m;
  return MakeRevolvedProfile(
      {{inner_radius_m, -h}, {outer_radius_m, -h}, {outer_radius_m, h}, {inner_radius_m, h}},
      segments);
}

Polygon2d MakeCirclePolygon(double radius_m, int segments, const Eigen::Vector2d& center_m) {
  ValidateLength(radius_m, "circle radius");
  ValidateSegments(segments);
  Polygon2d polygon;
  polygon.reserve(segments);
  for (int j = 0; j < segments; ++j) {
    const double angle = 2.0 * std::numbers::pi * j / segments;
    polygon.push_back(center_m + radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
  }
  return polygon;
}

TriangleMesh MakeExtrusion(const Polygon2d& outline, const std::vector<Polygon2d>& holes,
                           double height_m) {
  ValidateLength(height_m, "extrusion height");
  ValidatePolygon(outline, "extrusion outline");
  for (size_t h = 0; h < holes.size(); ++h)
    ValidatePolygon(holes[h], "extrusion hole " + std::to_string(h));

  // All loops' points in one list; the outline counter-clockwise, holes clockwise, so that
  // the solid is on the left of every edge.
  std::vector<Eigen::Vector2d> points;
  std::vector<std::vector<int>> loops;
  auto add_loop = [&](const Polygon2d& loop, bool counter_clockwise) {
    std::vector<int> indices;
    for (const Eigen::Vector2d& p : loop) {
      indices.push_back(static_cast<int>(points.size()));
      points.push_back(p);
    }
    if ((SignedArea(loop) > 0.0) != counter_clockwise) std::reverse(indices.begin(), indices.end());
    loops.push_back(std::move(indices));
  };
  add_loop(outline, true);
  for (const Polygon2d& hole : holes) add_loop(hole, false);

  RequireDisjointSimpleLoops(points, loops);
  for (size_t h = 1; h < loops.size(); ++h) {
    // Disjoint loops: a hole is inside the outline when any of its vertices is.
    const Eigen::Vector2d& q = points[loops[h][0]];
    bool inside = false;
    for (size_t i = 0, j = outline.size() - 1; i < outline.size(); j = i++) {
      const Eigen::Vector2d& a = outline[i];
      const Eigen::Vector2d& b = outline[j];
      if ((a.y() > q.y()) != (b.y() > q.y()) &&
          q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x()) {
        inside = !inside;
      }
    }
    if (!inside)
      throw Error("extrusion: hole " + std::to_string(h - 1) + " is not inside the outline");
  }
  const std::vector<Eigen::Vector3i> cap = internal::TriangulateLoops(points, loops);
  // The loops are simple and disjoint, so the cap must cover exactly their area, once
  // (AreasOf: a triangle facing backwards covers more).
  double loop_area = 0.0;
  for (const std::vector<int>& loop : loops) loop_area += internal::LoopArea(points, loop);
  const double cap_area = internal::AreasOf(points, cap).covered;
  if (!(std::abs(cap_area - loop_area) <= kCapAreaTolerance * std::abs(loop_area))) {
    throw Error("extrusion: the cap could not be triangulated (area " + std::to_string(cap_area) +
                " m^2 instead of " + std::to_string(loop_area) + " m^2)");
  }

  const int n = static_cast<int>(points.size());
  TriangleMesh mesh;
  mesh.vertices.reserve(2 * n);
  for (const Eigen::Vector2d& p : points) mesh.vertices.emplace_back(p.x(), p.y(), 0.0);
  for (const Eigen::Vector2d& p : points) mesh.vertices.emplace_back(p.x(), p.y(), height_m);
  for (const Eigen::Vector3i& t : cap) {
    mesh.triangles.emplace_back(t[0] + n, t[1] + n, t[2] + n);  // top, facing +z
    mesh.triangles.emplace_back(t[0], t[2], t[1]);              // bottom, facing -z
  }
  for (const std::vector<int>& loop : loops) {
    for (size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      mesh.triangles.emplace_back(a, b, b + n);
      mesh.triangles.emplace_back(a, b + n, a + n);
    }
  }
  return mesh;
}

TriangleMesh MakeRevolvedProfile(const std::vector<Eigen::Vector2d>& profile_rz, int segments) {
  ValidateSegments(segments);
  ValidatePolygon(profile_rz, "revolved profile");
  for (size_t i = 0; i < profile_rz.size(); ++i) {
    if (profile_rz[i].x() < 0.0) {
      throw Error("revolved profile: point " + std::to_string(i) + " has negative radius " +
                  std::to_string(profile_rz[i].x()));
    }
  }
  std::vector<Eigen::Vector2d> profile = profile_rz;
  if (SignedArea(profile) < 0.0) std::reverse(profile.begin(), profile.end());

  // Vertex indices: one vertex for a point on the axis, a ring of `segments` otherwise.
  TriangleMesh mesh;
  std::vector<int> first_vertex(profile.size());
  for (size_t i = 0; i < profile.size(); ++i) {
    first_vertex[i] = static_cast<int>(mesh.vertices.size());
    const double r = profile[i].x(), z = profile[i].y();
    if (r == 0.0) {
      mesh.vertices.emplace_back(0.0, 0.0, z);
      continue;
    }
    for (int j = 0; j < segments; ++j) {
      const double angle = 2.0 * std::numbers::pi * j / segments;
      mesh.vertices.emplace_back(r * std::cos(angle), r * std::sin(angle), z);
    }
  }
  // With the profile counter-clockwise in (r, z) the solid is on the left of each edge
  // a -> b; the quad (a_j, a_j+1, b_j+1, b_j) then faces away from it.
  for (size_t i = 0; i < profile.size(); ++i) {
    const size_t k = (i + 1) % profile.size();
    const bool a_on_axis = profile[i].x() == 0.0, b_on_axis = profile[k].x() == 0.0;
    if (a_on_axis && b_on_axis) continue;
    for (int j = 0; j < segments; ++j) {
      const int j1 = (j + 1) % segments;
      const int a0 = first_vertex[i] + (a_on_axis ? 0 : j),
                a1 = first_vertex[i] + (a_on_axis ? 0 : j1);
      const int b0 = first_vertex[k] + (b_on_axis ? 0 : j),
                b1 = first_vertex[k] + (b_on_axis ? 0 : j1);
      if (!a_on_axis) mesh.triangles.emplace_back(a0, a1, b1);
      if (!b_on_axis) mesh.triangles.emplace_back(a0, b1, b0);
    }
  }
  return mesh;
}

TriangleMesh TransformMesh(const Eigen::Isometry3d& X_AB, const TriangleMesh& mesh_B) {
  TriangleMesh mesh_A = mesh_B;
  for (Eigen::Vector3d& v : mesh_A.vertices) v = X_AB * v;
  return mesh_A;
}

void AppendMesh(const TriangleMesh& other, TriangleMesh& mesh) {
  const int offset = static_cast<int>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const Eigen::Vector3i& t : other.triangles) {
    mesh.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  }
}

std::string BinaryStlBytes(const TriangleMesh& mesh) {
  static_assert(std::endian::native == std::endian::little, "binary STL is little-endian");
  std::string bytes(80, '\0');
  const std::string header = "binary STL, metres";
  std::memcpy(bytes.data(), header.data(), header.size());
  const auto count = static_cast<std::uint32_t>(mesh.triangles.size());
  bytes.append(reinterpret_cast<const char*>(&count), sizeof(count));
  bytes.reserve(bytes.size() + 50 * mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    float record[12];
    const Eigen::Vector3f normal = FacetNormal(mesh, t);
    for (int c = 0; c < 3; ++c) record[c] = normal[c];
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c)
        record[3 + 3 * k + c] = static_cast<float>(mesh.vertices[t[k]][c]);
    }
    bytes.append(reinterpret_cast<const char*>(record), sizeof(record));
    bytes.append(2, '\0');  // attribute byte count
  }
  return bytes;
}

void WriteBinaryStl(const TriangleMesh& mesh, const std::string& path) {
  WriteFileAtomically(path, BinaryStlBytes(mesh));
}

void WriteAsciiStl(const TriangleMesh& mesh, const std::string& path,
                   const std::string& solid_name) {
  std::ostringstream out;
  out.precision(9);
  out << "solid " << solid_name << "\n";
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3f n = FacetNormal(mesh, t);
    out << "  facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n    outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& v = mesh.vertices[t[k]];
      out << "      vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    }
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid " << solid_name << "\n";
  WriteFileAtomically(path, out.str());
}

}  // namespace asmv::parts
