#pragma once
// Reading part meshes from the files users export from CAD (through assimp).

#include <string>
#include <vector>

#include "parts/mesh.h"

namespace asmv::parts {

/// Options of ImportMesh.
struct MeshImportOptions {
  /// Multiplies every coordinate after the file's own unit has been applied, e.g. 0.001
  /// for an STL written in millimetres (STL, OBJ and PLY carry no unit). Positive.
  double scale = 1.0;
};

/// A mesh read from a file, with what the reader noticed but tolerated.
struct ImportedMesh {
  TriangleMesh mesh;                  ///< metres, in the file's (part) frame, z up
  std::vector<std::string> warnings;  ///< readable lines, each naming the file
};

/// Reads STL (binary or ASCII), Wavefront OBJ, PLY, COLLADA (.dae) or glTF (.gltf, .glb).
/// Every node transform of the file is applied and all its meshes are merged into one;
/// vertices at exactly the same position are joined (so that a closed surface exported
/// as a triangle soup or split into groups is closed). COLLADA's unit and up axis are
/// applied, and Y-up files (COLLADA with Y_UP, glTF always) are turned to the project's
/// z up. Points and lines are dropped with a warning; an OBJ whose MTL file is missing
/// gives a warning (materials are not used).
/// Throws asmv::Error naming `path` for a missing or unreadable file, an unsupported
/// extension, an empty, truncated or unparsable file, a file without triangles, or a
/// non-finite coordinate.
ImportedMesh ImportMesh(const std::string& path, const MeshImportOptions& options = {});

}  // namespace asmv::parts
