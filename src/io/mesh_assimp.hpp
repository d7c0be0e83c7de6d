#pragma once
// COLLADA through assimp, run in a child process that is bounded in memory and time.
#include <string>

#include "eaae/io/mesh_io.hpp"

namespace eaae::io::detail {

/// detail::ImportWithAssimp(path) in a forked child with `limits`; the triangles come back over
/// a pipe. InputError naming the file when the import fails, passes a limit or the child dies.
TriangleMesh ImportWithAssimpBounded(const std::string& path, const ImporterLimits& limits);

}  // namespace eaae::io::detail
