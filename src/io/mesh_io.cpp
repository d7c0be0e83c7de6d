#include "eaae/io/mesh_io.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string_view>

#include "eaae/core/error.hpp"
#include "mesh_assimp.hpp"

namespace eaae::io {
namespace {

constexpr std::size_t kStlPreambleBytes = 84;  // 80-byte header, 32-bit triangle count
constexpr std::size_t kStlCountOffset = 80;
constexpr std::uint64_t kStlTriangleBytes = 50;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// A binary STL names its triangle count in bytes 80..84 and is 84 + 50 n bytes long. Checked
// before the file is read, so a file claiming more than the world may hold is refused unread.
void CheckBinaryStlCount(const std::string& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  char header[kStlPreambleBytes];
  if (!in.read(header, sizeof header)) return;
  std::uint32_t count = 0;
  std::memcpy(&count, header + kStlCountOffset, sizeof count);
  if (size == kStlPreambleBytes + kStlTriangleBytes * count && count > kMaxWorldTriangles) {
    throw InputError(path, 0,
                     fmt::format("holds {} triangles, more than {}", count, kMaxWorldTriangles));
  }
}

// The whole file, unfilled before it is read (a fill would cost as much as a binary parse).
std::unique_ptr<char[]> ReadBytes(const std::string& path, std::uintmax_t size) {
  if (size > kMaxMeshFileBytes) {
    throw InputError(
        path, 0,
        fmt::format("is {} bytes, more than the {} a mesh file may be", size, kMaxMeshFileBytes));
  }
  std::ifstream in(path, std::ios::binary);
  std::unique_ptr<char[]> bytes(new char[size]);
  if (!in || !in.read(bytes.get(), static_cast<std::streamsize>(size)) ||
      in.peek() != std::ifstream::traits_type::eof()) {
    throw InputError(path, 0, "cannot read the file (or it changed while it was read)");
  }
  return bytes;
}

}  // namespace

Mat3 RotationFromRpy(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Vec3::UnitX()))
      .toRotationMatrix();
}

TriangleMesh LoadMesh(const std::string& path, const ImporterLimits& limits) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path, 0, "no such mesh file");
  }
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  TriangleMesh mesh;
  if (ext == ".dae") {
    mesh = detail::ImportWithAssimpBounded(path, limits);
  } else {
    MeshFormat format = MeshFormat::kStl;
    if (ext == ".obj") {
      format = MeshFormat::kObj;
    } else if (ext == ".ply") {
      format = MeshFormat::kPly;
    } else if (ext != ".stl") {
      throw InputError(
          path, 0, fmt::format("mesh format '{}' is not supported (STL, OBJ, PLY or DAE)", ext));
    }
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) throw InputError(path, 0, fmt::format("cannot read the file: {}", ec.message()));
    if (format == MeshFormat::kStl) CheckBinaryStlCount(path, size);
    const std::unique_ptr<char[]> bytes = ReadBytes(path, size);
    mesh = ParseMesh(std::string_view(bytes.get(), size), format, path);
  }
  mesh.source = path;
  if (mesh.triangles.empty()) throw InputError(path, 0, "the mesh holds no triangle");
  return mesh;
}

TriangleMesh Placed(TriangleMesh mesh, const MeshPlacement& placement) {
  for (Vec3& v : mesh.vertices_W) {
    v = placement.R_WM * placement.scale.cwiseProduct(v) + placement.p_WM;
  }
  return mesh;
}

}  // namespace eaae::io
