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

#include "planner/error.h"

namespace asmv::parts {
namespace {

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

/// True when p lies in the closed triangle (a, b, c), given counter-clockwise.
bool InClosedTriangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const Eigen::Vector2d& c) {
  return Cross(b - a, p - a) >= 0.0 && Cross(c - b, p - b) >= 0.0 && Cross(a - c, p - c) >= 0.0;
}

// Joins each hole to the polygon by a bridge (a pair of coincident edges) so that the
// region becomes one weakly simple polygon: the rightmost hole vertex M is joined to a
// polygon vertex visible from it, found by casting a ray from M towards +x (D. Eberly,
// "Triangulation by Ear Clipping", 2002). `polygon` (counter-clockwise) and the holes
// (clockwise) hold indices into `points`.
std::vector<int> BridgeHoles(const std::vector<Eigen::Vector2d>& points, std::vector<int> polygon,
                             std::vector<std::vector<int>> holes) {
  auto max_x_vertex = [&](const std::vector<int>& loop) {
    size_t best = 0;
    for (size_t i = 1; i < loop.size(); ++i) {
      if (points[loop[i]].x() > points[loop[best]].x()) best = i;
    }
    return best;
  };
  std::stable_sort(holes.begin(), holes.end(), [&](const auto& a, const auto& b) {
    return points[a[max_x_vertex(a)]].x() > points[b[max_x_vertex(b)]].x();
  });
  for (const std::vector<int>& hole : holes) {
    const size_t m_in_hole = max_x_vertex(hole);
    const Eigen::Vector2d m = points[hole[m_in_hole]];
    // Nearest crossing of the ray y = m.y, x >= m.x with a polygon edge.
    double best_x = std::numeric_limits<double>::infinity();
    size_t best_edge = polygon.size();
    for (size_t i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector2d& a = points[polygon[i]];
      const Eigen::Vector2d& b = points[polygon[(i + 1) % polygon.size()]];
      if ((a.y() > m.y()) == (b.y() > m.y()) && a.y() != m.y() && b.y() != m.y()) continue;
      if (a.y() == b.y()) continue;  // parallel to the ray: its endpoints are met by neighbours
      const double x = a.x() + (m.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (x >= m.x() && x < best_x) {
        best_x = x;
        best_edge = i;
      }
    }
    if (best_edge == polygon.size()) {
      throw Error("extrusion: a hole is not inside the outline");
    }
    const int a = polygon[best_edge];
    const int b = polygon[(best_edge + 1) % polygon.size()];
    const Eigen::Vector2d hit(best_x, m.y());
    size_t bridge = points[a].x() > points[b].x() ? best_edge : (best_edge + 1) % polygon.size();
    if (points[a] == hit) bridge = best_edge;
    if (points[b] == hit) bridge = (best_edge + 1) % polygon.size();
    if (points[polygon[bridge]] != hit) {
      // Reflex vertices inside the triangle (m, hit, p) may block the view of p; then the
      // one making the smallest angle with the ray is visible.
      const Eigen::Vector2d p = points[polygon[bridge]];
      Eigen::Vector2d t0 = m, t1 = hit, t2 = p;
      if (Cross(t1 - t0, t2 - t0) < 0.0) std::swap(t1, t2);
      double best_angle = std::numeric_limits<double>::infinity();
      double best_distance = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < polygon.size(); ++i) {
        const Eigen::Vector2d& prev = points[polygon[(i + polygon.size() - 1) % polygon.size()]];
        const Eigen::Vector2d& v = points[polygon[i]];
        const Eigen::Vector2d& next = points[polygon[(i + 1) % polygon.size()]];
        if (i == bridge || Cross(v - prev, next - v) > 0.0) continue;  // convex
        if (v == m || !InClosedTriangle(v, t0, t1, t2)) continue;
        const Eigen::Vector2d d = v - m;
        const double angle = std::atan2(std::abs(d.y()), d.x());
        const double distance = d.norm();
        if (angle < best_angle || (angle == best_angle && distance < best_distance)) {
          best_angle = angle;
          best_distance = distance;
          bridge = i;
        }
      }
    }
    // polygon[..bridge], hole from m all the way round back to m, polygon[bridge..].
    std::vector<int> merged(polygon.begin(), polygon.begin() + bridge + 1);
    for (size_t k = 0; k <= hole.size(); ++k) merged.push_back(hole[(m_in_hole + k) % hole.size()]);
    merged.insert(merged.end(), polygon.begin() + bridge, polygon.end());
    polygon = std::move(merged);
  }
  return polygon;
}

// Ear clipping of a counter-clockwise weakly simple polygon of indices into `points`.
// Returns counter-clockwise triangles.
std::vector<Eigen::Vector3i> EarClip(const std::vector<Eigen::Vector2d>& points,
                                     const std::vector<int>& polygon) {
  std::vector<int> ring = polygon;
  std::vector<Eigen::Vector3i> triangles;
  triangles.reserve(ring.size());
  size_t i = 0;
  size_t failures = 0;
  while (ring.size() > 3) {
    const size_t n = ring.size();
    const int ip = ring[(i + n - 1) % n], ic = ring[i % n], in = ring[(i + 1) % n];
    const Eigen::Vector2d &a = points[ip], &b = points[ic], &c = points[in];
    bool ear = Cross(b - a, c - b) > 0.0;
    for (size_t k = 0; ear && k < n; ++k) {
      const Eigen::Vector2d& p = points[ring[k]];
      if (p == a || p == b || p == c) continue;
      if (InClosedTriangle(p, a, b, c)) ear = false;
    }
    if (ear) {
      triangles.emplace_back(ip, ic, in);
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i % n));
      failures = 0;
      if (i >= ring.size()) i = 0;
    } else {
      i = (i + 1) % n;
      if (++failures > n) {
        throw Error("extrusion: the outline or a hole intersects itself or another loop");
      }
    }
  }
  triangles.emplace_back(ring[0], ring[1], ring[2]);
  return triangles;
}

void WriteFileThroughTemporary(const std::string& path, const std::string& bytes) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot write " + path + ": " + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::filesystem::remove(temporary);
      throw Error("cannot write " + path + ": write failed");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary);
    throw Error("cannot write " + path + ": " + error.message());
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

  const std::vector<int> bridged =
      BridgeHoles(points, loops[0], std::vector<std::vector<int>>(loops.begin() + 1, loops.end()));
  const std::vector<Eigen::Vector3i> cap = EarClip(points, bridged);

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

void WriteBinaryStl(const TriangleMesh& mesh, const std::string& path) {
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
  WriteFileThroughTemporary(path, bytes);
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
  WriteFileThroughTemporary(path, out.str());
}

}  // namespace asmv::parts
