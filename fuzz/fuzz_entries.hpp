#pragma once
// One entry per parser for libFuzzer (fuzz_main.cpp) and for the corpus replay test. Each takes
// arbitrary bytes; a clear InputError or ParameterError is the expected answer to bad input, and
// anything else (another exception, a crash, a sanitizer report, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace eaae::fuzz {

using Entry = int (*)(const std::uint8_t* data, std::size_t size);

int WorldYaml(const std::uint8_t* data, std::size_t size);
int Pcd(const std::uint8_t* data, std::size_t size);
int TrajectoryCsv(const std::uint8_t* data, std::size_t size);
int ConfigYaml(const std::uint8_t* data, std::size_t size);
int QuadrotorYaml(const std::uint8_t* data, std::size_t size);
int ResultsCsv(const std::uint8_t* data, std::size_t size);
// Mesh files by format (STL, OBJ and PLY from memory; COLLADA and SDF worlds through a
// temporary file).
int MeshStl(const std::uint8_t* data, std::size_t size);
int MeshObj(const std::uint8_t* data, std::size_t size);
int MeshPly(const std::uint8_t* data, std::size_t size);
int MeshDae(const std::uint8_t* data, std::size_t size);
int SdfWorld(const std::uint8_t* data, std::size_t size);
// A run's MCAP log (run.mcap).
int Mcap(const std::uint8_t* data, std::size_t size);

struct NamedEntry {
  const char* name;  ///< also the folder of its corpus, fuzz/corpus/<name>/
  Entry entry;
};
const std::vector<NamedEntry>& Entries();

}  // namespace eaae::fuzz
