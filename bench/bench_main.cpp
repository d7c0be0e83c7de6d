// Benchmark entry point: records the commit and version in the benchmark context so every
// result file says what it measured.
#include <benchmark/benchmark.h>

#include "eaae/core/version.hpp"

int main(int argc, char** argv) {
  benchmark::AddCustomContext("eaae_version", eaae::Version());
  benchmark::AddCustomContext("eaae_commit", eaae::GitCommit());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
