// mesh_io.cpp — assimp import into a TriangleMesh.
#include "objects/mesh_io.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace graspd {

TriangleMesh load_mesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error("cannot load mesh '" + path + "': no such file");
  if (std::filesystem::file_size(path, ec) == 0)
    throw std::runtime_error("cannot load mesh '" + path + "': the file is empty");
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
      mesh.triangles.col(t++) << base + face.mIndices[0], base + face.mIndices[1],
          base + face.mIndices[2];
    }
  }
  return mesh;
}

}  // namespace graspd
