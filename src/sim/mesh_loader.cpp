#include "lidar_active_slam/sim/mesh_loader.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>

namespace lidar_active_slam::sim {

std::shared_ptr<const TriangleMesh> loadMeshFile(const std::string& path,
                                                 const Eigen::Vector3d& scale, std::string* error) {
  Assimp::Importer importer;
  // Pre-transforming bakes the node hierarchy (and COLLADA's up axis) into the vertices.
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    *error = importer.GetErrorString();
    return nullptr;
  }
  auto mesh = std::make_shared<TriangleMesh>();
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const int offset = static_cast<int>(mesh->vertices.size());
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      mesh->vertices.emplace_back(static_cast<float>(p.x * scale.x()),
                                  static_cast<float>(p.y * scale.y()),
                                  static_cast<float>(p.z * scale.z()));
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      mesh->triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                   offset + static_cast<int>(face.mIndices[1]),
                                   offset + static_cast<int>(face.mIndices[2]));
    }
  }
  if (mesh->triangles.empty()) {
    *error = "no triangles in " + path;
    return nullptr;
  }
  return mesh;
}

}  // namespace lidar_active_slam::sim
