#include "parts/mesh_import.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "tools/base/error.h"

namespace asmv::parts {
namespace {

namespace fs = std::filesystem;

std::string LowerExtension(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::string ReadPrefix(const std::string& path, size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string prefix(bytes, '\0');
  in.read(prefix.data(), static_cast<std::streamsize>(bytes));
  prefix.resize(static_cast<size_t>(in.gcount()));
  return prefix;
}

// assimp's messages for a damaged STL do not say what is wrong ("Failed to determine STL
// storage representation" for a short binary file), and an ASCII file cut between two
// facets reads as complete: STL is checked here first.
void CheckStlIsComplete(const std::string& path, std::uintmax_t size) {
  const std::string head = ReadPrefix(path, 84);
  std::uint32_t count = 0;
  if (head.size() == 84) std::memcpy(&count, head.data() + 80, sizeof(count));
  const bool binary_size_matches = head.size() == 84 && size == 84 + 50ull * count;
  size_t first = head.find_first_not_of(" \t\r\n");
  const bool says_solid = first != std::string::npos && head.compare(first, 5, "solid") == 0;
  if (says_solid && !binary_size_matches) {
    // ASCII: it must end with "endsolid" (optionally followed by a name).
    std::ifstream in(path, std::ios::binary);
    const std::uintmax_t tail_size = std::min<std::uintmax_t>(size, 4096);
    in.seekg(static_cast<std::streamoff>(size - tail_size));
    std::string tail(tail_size, '\0');
    in.read(tail.data(), static_cast<std::streamsize>(tail_size));
    if (tail.find("endsolid") == std::string::npos) {
      throw Error(path + ": truncated ASCII STL: no 'endsolid' at the end of the file");
    }
    return;
  }
  if (head.size() < 84) {
    throw Error(path + ": truncated binary STL: " + std::to_string(size) +
                " bytes, shorter than the 84-byte header");
  }
  if (count == 0) throw Error(path + ": binary STL with no triangles");
  const std::uintmax_t expected = 84 + 50ull * count;
  if (size < expected) {
    throw Error(path + ": truncated binary STL: the header announces " + std::to_string(count) +
                " triangles (" + std::to_string(expected) + " bytes) but the file has " +
                std::to_string(size) + " bytes");
  }
  if (size > expected) {
    // assimp cannot tell such a file from a broken one either and refuses it.
    throw Error(path + ": binary STL of " + std::to_string(size) +
                " bytes, but its header announces " + std::to_string(count) + " triangles (" +
                std::to_string(expected) + " bytes): not a complete binary STL");
  }
}

// assimp only logs a missing material library; say so to the user. Materials are not used.
void WarnAboutMissingMtl(const std::string& path, std::vector<std::string>& warnings) {
  std::ifstream in(path);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword) || keyword != "mtllib") continue;
    std::string name;
    std::getline(words >> std::ws, name);
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
    if (name.empty()) continue;
    const fs::path library = fs::path(path).parent_path() / name;
    if (!fs::exists(library)) {
      warnings.push_back(path + ":" + std::to_string(line_number) + ": material library '" + name +
                         "' not found (materials are not used; geometry is read)");
    }
  }
}

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d result;
  result << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return result;
}

struct PositionHash {
  size_t operator()(const Eigen::Vector3d& p) const {
    size_t hash = 0;
    for (int c = 0; c < 3; ++c) {
      std::uint64_t bits;
      std::memcpy(&bits, &p[c], sizeof(bits));
      hash ^= std::hash<std::uint64_t>()(bits) + 0x9e3779b97f4a7c15ull + (hash << 6) + (hash >> 2);
    }
    return hash;
  }
};

// Collects the triangles of every node, in file order, with joined vertices.
class MeshCollector {
 public:
  MeshCollector(const std::string& path, const aiScene& scene) : path_(path), scene_(scene) {
    size_t corners = 0;
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) corners += scene.mMeshes[m]->mNumVertices;
    joined_.reserve(corners);
  }

  void AddNode(const aiNode& node, const Eigen::Matrix4d& X_FParent) {
    const Eigen::Matrix4d X_FNode = X_FParent * ToEigen(node.mTransformation);
    // A mirroring transform turns the winding inside out: undo it.
    const bool mirrored = X_FNode.topLeftCorner<3, 3>().determinant() < 0.0;
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      AddMesh(*scene_.mMeshes[node.mMeshes[k]], X_FNode, mirrored);
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) AddNode(*node.mChildren[c], X_FNode);
  }

  TriangleMesh TakeMesh() { return std::move(mesh_); }
  size_t skipped_faces() const { return skipped_faces_; }

 private:
  void AddMesh(const aiMesh& source, const Eigen::Matrix4d& X_FNode, bool mirrored) {
    std::vector<int> index_of(source.mNumVertices);
    for (unsigned v = 0; v < source.mNumVertices; ++v) {
      const aiVector3D& q = source.mVertices[v];
      const Eigen::Vector3d p_node(q.x, q.y, q.z);
      if (!p_node.allFinite()) {
        std::ostringstream message;
        message << path_ << ": mesh '" << source.mName.C_Str() << "' vertex " << v
                << " has a non-finite coordinate (" << q.x << ", " << q.y << ", " << q.z << ")";
        throw Error(message.str());
      }
      Eigen::Vector3d p = (X_FNode * p_node.homogeneous()).hnormalized();
      for (int c = 0; c < 3; ++c) p[c] += 0.0;  // -0 becomes +0, so that both join
      const auto [it, inserted] = joined_.try_emplace(p, static_cast<int>(mesh_.vertices.size()));
      if (inserted) mesh_.vertices.push_back(p);
      index_of[v] = it->second;
    }
    for (unsigned f = 0; f < source.mNumFaces; ++f) {
      const aiFace& face = source.mFaces[f];
      if (face.mNumIndices != 3) {
        ++skipped_faces_;
        continue;
      }
      Eigen::Vector3i t(index_of[face.mIndices[0]], index_of[face.mIndices[1]],
                        index_of[face.mIndices[2]]);
      if (mirrored) std::swap(t[1], t[2]);
      mesh_.triangles.push_back(t);
    }
  }

  const std::string& path_;
  const aiScene& scene_;
  TriangleMesh mesh_;
  std::unordered_map<Eigen::Vector3d, int, PositionHash> joined_;
  size_t skipped_faces_ = 0;
};

}  // namespace

ImportedMesh ImportMesh(const std::string& path, const MeshImportOptions& options) {
  if (!(options.scale > 0.0) || !std::isfinite(options.scale)) {
    throw Error(path + ": mesh scale must be positive and finite, got " +
                std::to_string(options.scale));
  }
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw Error(path + ": mesh file not found");
  }
  const std::uintmax_t size = fs::file_size(path, error);
  if (error) throw Error(path + ": cannot read mesh file: " + error.message());
  const std::string extension = LowerExtension(path);
  static const char* const kSupported[] = {".stl", ".obj", ".ply", ".dae", ".gltf", ".glb"};
  if (std::find(std::begin(kSupported), std::end(kSupported), extension) == std::end(kSupported)) {
    throw Error(path + ": unsupported mesh format '" + extension +
                "' (supported: .stl, .obj, .ply, .dae, .gltf, .glb)");
  }
  if (size == 0) throw Error(path + ": empty mesh file");

  ImportedMesh result;
  if (extension == ".stl") CheckStlIsComplete(path, size);
  if (extension == ".obj") WarnAboutMissingMtl(path, result.warnings);

  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_ValidateDataStructure);
  if (scene == nullptr) {
    throw Error(path + ": cannot read mesh: " + importer.GetErrorString());
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mRootNode == nullptr) {
    throw Error(path + ": the file holds no complete scene (no geometry?)");
  }

  // assimp turns COLLADA into its own Y-up convention (applying the file's up axis) and
  // glTF is Y-up by definition; the project is z up: rotate +y onto +z.
  Eigen::Matrix4d X_ZupYup = Eigen::Matrix4d::Identity();
  if (extension == ".dae" || extension == ".gltf" || extension == ".glb") {
    X_ZupYup.topLeftCorner<3, 3>() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  }
  MeshCollector collector(path, *scene);
  collector.AddNode(*scene->mRootNode, X_ZupYup);
  result.mesh = collector.TakeMesh();
  if (collector.skipped_faces() > 0) {
    result.warnings.push_back(path + ": " + std::to_string(collector.skipped_faces()) +
                              " point or line primitives ignored");
  }
  if (result.mesh.triangles.empty()) throw Error(path + ": the file holds no triangles");
  if (options.scale != 1.0) {
    for (Eigen::Vector3d& v : result.mesh.vertices) v *= options.scale;
  }
  return result;
}

}  // namespace asmv::parts
