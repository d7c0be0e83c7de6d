#include "eaae/io/mesh_io.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "eaae/core/error.hpp"

namespace eaae::io {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string OneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// A binary STL names its triangle count in bytes 80..84 and is 84 + 50 n bytes long. Checked
// before the import, so a file claiming more than the world may hold is refused unread.
void CheckBinaryStlCount(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char header[84];
  if (!in.read(header, sizeof header)) return;
  std::uint32_t count = 0;
  std::memcpy(&count, header + 80, sizeof count);
  const auto size = std::filesystem::file_size(path);
  if (size == 84 + 50 * static_cast<std::uintmax_t>(count) && count > kMaxWorldTriangles) {
    throw InputError(path, 0,
                     fmt::format("holds {} triangles, more than {}", count, kMaxWorldTriangles));
  }
}

void Collect(const aiScene& scene, const std::string& path, TriangleMesh* out) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    if ((mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    const auto base = static_cast<int>(out->vertices_W.size());
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D& v = mesh.mVertices[i];
      const Vec3 p(v.x, v.y, v.z);
      if (!p.allFinite()) {
        throw InputError(
            path, 0,
            fmt::format("mesh {} vertex {} is not finite ({}, {}, {})", m, i, p.x(), p.y(), p.z()));
      }
      out->vertices_W.push_back(p);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by a mixed mesh
      Eigen::Vector3i t;
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices) {
          throw InputError(path, 0,
                           fmt::format("mesh {} face {} indexes vertex {} of {}", m, f,
                                       face.mIndices[k], mesh.mNumVertices));
        }
        t[k] = base + static_cast<int>(face.mIndices[k]);
      }
      out->triangles.push_back(t);
      if (out->triangles.size() > kMaxWorldTriangles) {
        throw InputError(path, 0, fmt::format("holds more than {} triangles", kMaxWorldTriangles));
      }
    }
  }
}

}  // namespace

Mat3 RotationFromRpy(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Vec3::UnitX()))
      .toRotationMatrix();
}

TriangleMesh LoadMesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path, 0, "no such mesh file");
  }
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  if (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".dae") {
    throw InputError(path, 0,
                     fmt::format("mesh format '{}' is not supported (STL, OBJ, PLY or DAE)", ext));
  }
  if (ext == ".stl") CheckBinaryStlCount(path);
  Assimp::Importer importer;
  // Points and lines are no obstacles; normals, materials and textures are not needed.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                aiProcess_PreTransformVertices | aiProcess_ValidateDataStructure);
  if (scene == nullptr) {
    throw InputError(
        path, 0,
        fmt::format("cannot read the mesh: {}", OneLine(importer.GetErrorString()).substr(0, 200)));
  }
  TriangleMesh mesh;
  mesh.source = path;
  Collect(*scene, path, &mesh);
  if (mesh.triangles.empty()) throw InputError(path, 0, "the mesh holds no triangle");
  // Assimp turns COLLADA's up axis (Z_UP, as Gazebo's meshes are) to +y; the world is +z up.
  if (ext == ".dae") {
    const Mat3 y_up_to_z_up = Eigen::AngleAxisd(0.5 * M_PI, Vec3::UnitX()).toRotationMatrix();
    for (Vec3& v : mesh.vertices_W) v = y_up_to_z_up * v;
  }
  return mesh;
}

TriangleMesh Placed(TriangleMesh mesh, const MeshPlacement& placement) {
  for (Vec3& v : mesh.vertices_W) {
    v = placement.R_WM * placement.scale.cwiseProduct(v) + placement.p_WM;
  }
  return mesh;
}

}  // namespace eaae::io
