#include "parts/mesh_import.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "parts/mesh_check.h"
#include "parts/shapes.h"
#include "tools/base/error.h"
#include "tests/test_support.h"

namespace asmv::parts {
namespace {

using asmv::testing::MakeTempDir;
using asmv::testing::WriteFile;
using ::testing::Contains;
using ::testing::HasSubstr;

MATCHER_P(LineWith, text, "") { return std::string(arg).find(text) != std::string::npos; }

// assimp holds coordinates, units and node transforms in float32: a few roundings of
// relative 6e-8 on coordinates under 0.5 m.
constexpr double kCoordinateTolerance = 5e-8;

std::string ImportError(const std::string& path, const MeshImportOptions& options = {}) {
  try {
    ImportMesh(path, options);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// Corners of the axis-aligned box [lo, hi] and its 12 outward triangles, from the builder.
TriangleMesh BoxBetween(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return TransformMesh(Eigen::Isometry3d(Eigen::Translation3d(0.5 * (lo + hi))), MakeBox(hi - lo));
}

void ExpectBounds(const TriangleMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const MeshReport report = CheckMesh(mesh);
  EXPECT_TRUE((report.min_corner_m - lo).norm() < kCoordinateTolerance)
      << report.min_corner_m.transpose();
  EXPECT_TRUE((report.max_corner_m - hi).norm() < kCoordinateTolerance)
      << report.max_corner_m.transpose();
}

std::string BinaryStl(const std::vector<std::array<float, 9>>& triangles, std::uint32_t count) {
  std::string bytes(80, ' ');
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& t : triangles) {
    float record[12] = {0, 0, 0};
    std::memcpy(record + 3, t.data(), sizeof(float) * 9);
    bytes.append(reinterpret_cast<const char*>(record), sizeof(record));
    bytes.append(2, '\0');
  }
  return bytes;
}

TEST(MeshImportTest, BinaryStlSoupIsJoinedIntoAClosedMesh) {
  const std::string path = MakeTempDir() + "/box.stl";
  WriteBinaryStl(MakeBox({0.04, 0.02, 0.01}), path);
  const ImportedMesh imported = ImportMesh(path);
  EXPECT_EQ(imported.mesh.vertices.size(), 8u);  // 36 soup corners joined to 8
  EXPECT_EQ(imported.mesh.triangles.size(), 12u);
  const MeshReport report = CheckMesh(imported.mesh);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.consistently_oriented);
  ExpectBounds(imported.mesh, {-0.02, -0.01, -0.005}, {0.02, 0.01, 0.005});
}

TEST(MeshImportTest, ScaleOptionConvertsMillimetres) {
  const std::string path = MakeTempDir() + "/plate_mm.stl";
  WriteAsciiStl(BoxBetween({0, 0, 0}, {120, 80, 20}), path);  // written in millimetres
  MeshImportOptions options;
  options.scale = 0.001;
  const ImportedMesh imported = ImportMesh(path, options);
  ExpectBounds(imported.mesh, {0, 0, 0}, {0.12, 0.08, 0.02});
  EXPECT_THAT(ImportError(path, MeshImportOptions{.scale = 0.0}), HasSubstr("scale"));
}

TEST(MeshImportTest, ObjObjectsAreMergedAndQuadsTriangulated) {
  // Two cubes as quads, in two objects; the first names a material library that is absent.
  const std::string dir = MakeTempDir();
  std::ostringstream obj;
  obj << "mtllib missing.mtl\n";
  for (int k = 0; k < 2; ++k) {
    const double x = 0.1 * k;
    obj << "o cube" << k << "\n";
    for (int c = 0; c < 8; ++c) {
      obj << "v " << x + 0.01 * (c & 1) << " " << 0.01 * ((c >> 1) & 1) << " "
          << 0.01 * ((c >> 2) & 1) << "\n";
    }
    const int b = 8 * k + 1;  // OBJ indices start at 1
    // Faces counter-clockwise seen from outside (corner c has bits x=1, y=2, z=4).
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
      obj << "f " << b + q[0] << " " << b + q[1] << " " << b + q[2] << " " << b + q[3] << "\n";
    }
  }
  const std::string path = WriteFile(dir + "/two_cubes.obj", obj.str());
  const ImportedMesh imported = ImportMesh(path);
  EXPECT_EQ(imported.mesh.vertices.size(), 16u);
  EXPECT_EQ(imported.mesh.triangles.size(), 24u);
  const MeshReport report = CheckMesh(imported.mesh);
  EXPECT_TRUE(report.usable_for_dynamics()) << FormatMeshReport(report, path);
  EXPECT_EQ(report.shell_count, 2u);
  EXPECT_NEAR(report.volume_m3, 2e-6, 2e-6 * 1e-6);  // float32 coordinates
  ASSERT_EQ(imported.warnings.size(), 1u);
  EXPECT_THAT(imported.warnings[0], HasSubstr(path + ":1"));
  EXPECT_THAT(imported.warnings[0], HasSubstr("missing.mtl"));
}

TEST(MeshImportTest, PlyIsRead) {
  const TriangleMesh box = BoxBetween({0, 0, 0}, {0.03, 0.02, 0.01});
  std::ostringstream ply;
  ply << "ply\nformat ascii 1.0\nelement vertex " << box.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face "
      << box.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : box.vertices) ply << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : box.triangles) ply << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  const std::string path = WriteFile(MakeTempDir() + "/box.ply", ply.str());
  const ImportedMesh imported = ImportMesh(path);
  EXPECT_EQ(imported.mesh.triangles.size(), 12u);
  EXPECT_TRUE(CheckMesh(imported.mesh).usable_for_dynamics());
  ExpectBounds(imported.mesh, {0, 0, 0}, {0.03, 0.02, 0.01});
}

// A COLLADA file holding `box` (in file units) under one node with `matrix` (row-major).
std::string Collada(const TriangleMesh& box, double metres_per_unit, const std::string& up_axis,
                    const std::string& matrix) {
  std::ostringstream dae;
  dae << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")"
      << metres_per_unit << R"("/><up_axis>)" << up_axis << R"(</up_axis></asset>
  <library_geometries><geometry id="box" name="box"><mesh>
    <source id="box-pos"><float_array id="box-pos-array" count=")"
      << 3 * box.vertices.size() << "\">";
  for (const auto& v : box.vertices) dae << v.x() << " " << v.y() << " " << v.z() << " ";
  dae << R"(</float_array>
      <technique_common><accessor source="#box-pos-array" count=")"
      << box.vertices.size() << R"(" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="box-vtx"><input semantic="POSITION" source="#box-pos"/></vertices>
    <triangles count=")"
      << box.triangles.size() << R"("><input semantic="VERTEX" source="#box-vtx" offset="0"/><p>)";
  for (const auto& t : box.triangles) dae << t[0] << " " << t[1] << " " << t[2] << " ";
  dae << R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene">
    <node id="part"><matrix>)"
      << matrix << R"(</matrix><instance_geometry url="#box"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
  return dae.str();
}

constexpr const char* kIdentity = "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1";

TEST(MeshImportTest, ColladaZUpKeepsCoordinatesAndAppliesUnitAndNode) {
  // Box 40 x 20 x 10 mm at the origin, moved 100 mm along x by its node; unit 1 mm.
  const std::string dae = Collada(BoxBetween({0, 0, 0}, {40, 20, 10}), 0.001, "Z_UP",
                                  "1 0 0 100 0 1 0 0 0 0 1 0 0 0 0 1");
  const std::string path = WriteFile(MakeTempDir() + "/box.dae", dae);
  const ImportedMesh imported = ImportMesh(path);
  ExpectBounds(imported.mesh, {0.1, 0, 0}, {0.14, 0.02, 0.01});
  EXPECT_TRUE(CheckMesh(imported.mesh).usable_for_dynamics());
}

TEST(MeshImportTest, ColladaYUpIsTurnedToZUp) {
  // Y up: the file's +y (20 mm side) is the part's height, so it becomes +z; the file's
  // +z becomes -y (a rotation of +90 degrees about x).
  const std::string dae = Collada(BoxBetween({0, 0, 0}, {40, 20, 10}), 0.01, "Y_UP", kIdentity);
  const std::string path = WriteFile(MakeTempDir() + "/box_yup.dae", dae);
  const ImportedMesh imported = ImportMesh(path);
  ExpectBounds(imported.mesh, {0, -0.1, 0}, {0.4, 0, 0.2});  // unit 1 cm
  const MeshReport report = CheckMesh(imported.mesh);
  EXPECT_TRUE(report.usable_for_dynamics());
  EXPECT_GT(report.volume_m3, 0.0);
}

TEST(MeshImportTest, MirroringNodeKeepsTheSurfaceFacingOutward) {
  const std::string dae = Collada(BoxBetween({0, 0, 0}, {40, 20, 10}), 0.001, "Z_UP",
                                  "-1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1");
  const std::string path = WriteFile(MakeTempDir() + "/mirrored.dae", dae);
  const ImportedMesh imported = ImportMesh(path);
  ExpectBounds(imported.mesh, {-0.04, 0, 0}, {0, 0.02, 0.01});
  EXPECT_GT(CheckMesh(imported.mesh).volume_m3, 0.0);
}

std::string Base64(const std::string& bytes) {
  static const char* const kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t group = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) group |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) group |= static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(group >> 18) & 63];
    out += kAlphabet[(group >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(group >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[group & 63] : '=';
  }
  return out;
}

TEST(MeshImportTest, GltfNodeTranslationAndYUpAreApplied) {
  // Box 0.04 x 0.02 x 0.01 m at the origin, node translation 0.5 m along the file's +y
  // (glTF's up): in the part frame the box lies 0.5 m up z, its 0.02 m side along z.
  const TriangleMesh box = BoxBetween({0, 0, 0}, {0.04, 0.02, 0.01});
  std::string buffer;
  for (const auto& v : box.vertices) {
    const float p[3] = {static_cast<float>(v.x()), static_cast<float>(v.y()),
                        static_cast<float>(v.z())};
    buffer.append(reinterpret_cast<const char*>(p), sizeof(p));
  }
  const size_t index_offset = buffer.size();
  for (const auto& t : box.triangles) {
    for (int k = 0; k < 3; ++k) {
      const auto index = static_cast<std::uint16_t>(t[k]);
      buffer.append(reinterpret_cast<const char*>(&index), 2);
    }
  }
  std::ostringstream gltf;
  gltf << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0, "translation": [0, 0.5, 0]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "buffers": [{"byteLength": )"
       << buffer.size() << R"(, "uri": "data:application/octet-stream;base64,)" << Base64(buffer)
       << R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": )"
       << index_offset << R"(},
                  {"buffer": 0, "byteOffset": )"
       << index_offset << R"(, "byteLength": )" << buffer.size() - index_offset << R"(}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": )"
       << box.vertices.size() << R"(, "type": "VEC3", "min": [0, 0, 0], "max": [0.04, 0.02, 0.01]},
                {"bufferView": 1, "componentType": 5123, "count": )"
       << 3 * box.triangles.size() << R"(, "type": "SCALAR"}]})";
  const std::string path = WriteFile(MakeTempDir() + "/box.gltf", gltf.str());
  const ImportedMesh imported = ImportMesh(path);
  EXPECT_EQ(imported.mesh.triangles.size(), 12u);
  ExpectBounds(imported.mesh, {0, -0.01, 0.5}, {0.04, 0, 0.52});
  EXPECT_TRUE(CheckMesh(imported.mesh).usable_for_dynamics());
}

TEST(MeshImportTest, MissingFileNamesIt) {
  const std::string path = MakeTempDir() + "/guidepost.stl";
  const std::string message = ImportError(path);
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("not found"));
}

TEST(MeshImportTest, UnsupportedExtensionNamesIt) {
  const std::string path = WriteFile(MakeTempDir() + "/part.step", "ISO-10303-21;\n");
  const std::string message = ImportError(path);
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("unsupported mesh format '.step'"));
}

TEST(MeshImportTest, EmptyStlIsAnError) {
  const std::string path = WriteFile(MakeTempDir() + "/empty.stl", "");
  EXPECT_THAT(ImportError(path), HasSubstr(path + ": empty mesh file"));
}

TEST(MeshImportTest, TruncatedBinaryStlIsAnError) {
  const std::string dir = MakeTempDir();
  const std::array<float, 9> t = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::string bytes = BinaryStl({t, t, t}, 3);
  const std::string cut = WriteFile(dir + "/cut.stl", bytes.substr(0, bytes.size() - 20));
  const std::string message = ImportError(cut);
  EXPECT_THAT(message, HasSubstr(cut));
  EXPECT_THAT(message, HasSubstr("truncated binary STL: the header announces 3 triangles"));
  const std::string header_only = WriteFile(dir + "/short.stl", bytes.substr(0, 50));
  EXPECT_THAT(ImportError(header_only), HasSubstr("shorter than the 84-byte header"));
  const std::string none = WriteFile(dir + "/none.stl", BinaryStl({}, 0));
  EXPECT_THAT(ImportError(none), HasSubstr("no triangles"));
}

TEST(MeshImportTest, TruncatedAsciiStlIsAnError) {
  const std::string facet =
      " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
      "  endloop\n endfacet\n";
  const std::string dir = MakeTempDir();
  // Cut inside a facet, and cut between two facets (which would otherwise read as a
  // complete file of one facet).
  for (const std::string& text : {"solid cut\n" + facet.substr(0, 60), "solid cut\n" + facet}) {
    const std::string path = WriteFile(dir + "/cut_ascii.stl", text);
    const std::string message = ImportError(path);
    EXPECT_THAT(message, HasSubstr(path));
    EXPECT_THAT(message, HasSubstr("truncated ASCII STL"));
  }
  const std::string whole = WriteFile(dir + "/whole.stl", "solid ok\n" + facet + "endsolid ok\n");
  EXPECT_EQ(ImportMesh(whole).mesh.triangles.size(), 1u);
}

TEST(MeshImportTest, BinaryStlLongerThanAnnouncedIsAnError) {
  const std::array<float, 9> t = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::string path = WriteFile(MakeTempDir() + "/padded.stl", BinaryStl({t}, 1) + "xyz");
  const std::string message = ImportError(path);
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("header announces 1 triangles (134 bytes)"));
}

TEST(MeshImportTest, NanVertexIsAnError) {
  const std::string dir = MakeTempDir();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::string binary =
      WriteFile(dir + "/nan.stl", BinaryStl({{0, 0, 0, 1, 0, 0, 0, nan, 0}}, 1));
  std::string message = ImportError(binary);
  EXPECT_THAT(message, HasSubstr(binary));
  EXPECT_THAT(message, HasSubstr("non-finite coordinate"));
  const std::string obj =
      WriteFile(dir + "/nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n");
  message = ImportError(obj);
  EXPECT_THAT(message, HasSubstr(obj));
  EXPECT_THAT(message, HasSubstr("non-finite coordinate"));
}

TEST(MeshImportTest, FileWithoutTrianglesIsAnError) {
  const std::string path = WriteFile(MakeTempDir() + "/points.obj", "v 0 0 0\nv 1 0 0\n");
  const std::string message = ImportError(path);
  EXPECT_THAT(message, HasSubstr(path));
}

TEST(MeshImportTest, GarbageIsAnErrorNamingTheFile) {
  const std::string path = WriteFile(MakeTempDir() + "/garbage.dae", "this is not xml <<<");
  EXPECT_THAT(ImportError(path), HasSubstr(path));
}

}  // namespace
}  // namespace asmv::parts
