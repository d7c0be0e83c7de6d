#pragma once
// Mesh files the tests write themselves: the boxes of a world as triangles, in each format.
#include <string>
#include <vector>

#include "eaae/world/world.hpp"

namespace eaae::test {

/// The 12 triangles of a box (yawed about +z), faces wound outwards.
TriangleMesh BoxTriangles(const Box& box);
/// Several meshes as one.
TriangleMesh Merged(const std::vector<TriangleMesh>& meshes);
/// The mesh with every vertex mapped by p -> R p + t.
TriangleMesh Moved(TriangleMesh mesh, const Mat3& R, const Vec3& t);

/// Binary STL; `header` fills the 80-byte header (a header beginning "solid" is legal).
void WriteBinaryStl(const std::string& path, const TriangleMesh& mesh,
                    const std::string& header = "eaae test");
void WriteAsciiStl(const std::string& path, const TriangleMesh& mesh);
void WriteObj(const std::string& path, const TriangleMesh& mesh);
void WriteAsciiPly(const std::string& path, const TriangleMesh& mesh);
/// Binary PLY, little or big endian: float vertices with a normal beside, uchar/int faces.
void WriteBinaryPly(const std::string& path, const TriangleMesh& mesh, bool big_endian);
/// COLLADA 1.4 with the given <unit meter> and up axis ("Z_UP" or "Y_UP"; for Y_UP the
/// vertices are written turned so that the file means the same solid).
void WriteCollada(const std::string& path, const TriangleMesh& mesh, double unit_m,
                  const std::string& up_axis);

}  // namespace eaae::test
