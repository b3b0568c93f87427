// mesh_io.cpp — assimp import into a TriangleMesh.
#include "physics/objects/mesh_io.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "core/common/child_process.h"
#include "core/io/cloud_io.h"

// Debian's assimp 5.2 is built with its internal assertions on, and a failed one calls abort():
// a malformed mesh file (tests/fuzz found a PLY that fails one in the triangulation step) would
// take the whole server down. This definition interposes on the library's (the executable's
// symbol wins at dynamic link time) and throws instead; Importer::ReadFile catches it and
// returns no scene, with the assertion as its error string.
namespace Assimp {
void aiAssertViolation(const char* expression, const char* file, int line) {
  throw std::runtime_error("assimp could not read it (internal check '" + std::string(expression) +
                           "' failed at " + file + ":" + std::to_string(line) + ")");
}
}  // namespace Assimp

namespace graspd {

namespace {

TriangleMesh import_with_assimp(const std::string& path) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Only geometry: no normals, UVs, materials or animations are needed.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_NORMALS | aiComponent_TEXCOORDS | aiComponent_COLORS |
                                  aiComponent_MATERIALS | aiComponent_ANIMATIONS |
                                  aiComponent_LIGHTS | aiComponent_CAMERAS);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_PreTransformVertices |
                                  aiProcess_RemoveComponent | aiProcess_SortByPType);
  if (!scene)
    throw std::runtime_error("cannot load mesh '" + path + "': " + importer.GetErrorString());

  TriangleMesh mesh;
  std::size_t vertices = 0, triangles = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    vertices += scene->mMeshes[m]->mNumVertices;
    for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces; ++f)
      triangles += scene->mMeshes[m]->mFaces[f].mNumIndices == 3;
  }
  if (triangles == 0) throw std::runtime_error("mesh '" + path + "' has no triangles");
  mesh.vertices.resize(3, static_cast<Eigen::Index>(vertices));
  mesh.triangles.resize(3, static_cast<Eigen::Index>(triangles));
  Eigen::Index v = 0, t = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const auto base = static_cast<std::uint32_t>(v);
    for (unsigned i = 0; i < part->mNumVertices; ++i, ++v) {
      const aiVector3D& p = part->mVertices[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw std::runtime_error("mesh '" + path + "' has a non-finite vertex coordinate");
      mesh.vertices.col(v) << p.x, p.y, p.z;
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      // assimp passes a file's face indices through unchecked (tests/fuzz found a PLY face
      // naming vertex 4 of 4); everything downstream indexes vertices by them.
      for (unsigned k = 0; k < 3; ++k)
        if (face.mIndices[k] >= part->mNumVertices)
          throw std::runtime_error("mesh '" + path + "' has a triangle naming vertex " +
                                   std::to_string(face.mIndices[k]) + " of " +
                                   std::to_string(part->mNumVertices));
      mesh.triangles.col(t++) << base + face.mIndices[0], base + face.mIndices[1],
          base + face.mIndices[2];
    }
  }
  return mesh;
}

// The mesh as bytes through the child's pipe: counts, then the two matrices as stored.
std::string to_bytes(const TriangleMesh& mesh) {
  const std::uint64_t counts[2] = {mesh.vertex_count(), mesh.triangle_count()};
  std::string bytes(reinterpret_cast<const char*>(counts), sizeof counts);
  bytes.append(reinterpret_cast<const char*>(mesh.vertices.data()),
               sizeof(float) * static_cast<std::size_t>(mesh.vertices.size()));
  bytes.append(reinterpret_cast<const char*>(mesh.triangles.data()),
               sizeof(std::uint32_t) * static_cast<std::size_t>(mesh.triangles.size()));
  return bytes;
}

TriangleMesh from_bytes(const std::string& bytes) {
  std::uint64_t counts[2] = {0, 0};
  if (bytes.size() < sizeof counts) throw std::runtime_error("short reply from the importer");
  std::memcpy(counts, bytes.data(), sizeof counts);
  const std::size_t vertex_bytes = 3 * sizeof(float) * counts[0];
  const std::size_t triangle_bytes = 3 * sizeof(std::uint32_t) * counts[1];
  if (bytes.size() != sizeof counts + vertex_bytes + triangle_bytes)
    throw std::runtime_error("malformed reply from the importer");
  TriangleMesh mesh;
  mesh.vertices.resize(3, static_cast<Eigen::Index>(counts[0]));
  mesh.triangles.resize(3, static_cast<Eigen::Index>(counts[1]));
  std::memcpy(mesh.vertices.data(), bytes.data() + sizeof counts, vertex_bytes);
  std::memcpy(mesh.triangles.data(), bytes.data() + sizeof counts + vertex_bytes, triangle_bytes);
  return mesh;
}

}  // namespace

TriangleMesh load_mesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error("cannot load mesh '" + path + "': no such file");
  if (std::filesystem::file_size(path, ec) == 0)
    throw std::runtime_error("cannot load mesh '" + path + "': the file is empty");
  // assimp 5.2's PLY importer can loop forever on a malformed header (found by
  // tests/fuzz/fuzz_mesh_reader), so a PLY file must first pass graspd's own PLY reader.
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".ply") {
    try {
      (void)read_point_cloud(path);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("cannot load mesh '" + path + "': " + e.what());
    }
  }
  // assimp runs in a child process: it has crashed (SIGBUS, found by tests/fuzz) and looped
  // on malformed files, and a model file must not be able to take the server down.
  try {
    return from_bytes(run_in_child([&] { return to_bytes(import_with_assimp(path)); },
                                   kMeshImportTimeoutS, kMeshImportMemoryBytes));
  } catch (const ChildProcessFailed& e) {
    throw std::runtime_error("cannot load mesh '" + path + "': " + e.what());
  }
}

}  // namespace graspd
