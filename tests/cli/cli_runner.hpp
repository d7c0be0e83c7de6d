#pragma once
// Runs the eaae CLI as a user would and captures what it prints.
#include <string>

namespace eaae::test {

struct CliResult {
  int status{-1};  ///< exit status, or 128 + signal when killed
  std::string out;
  std::string err;
};

/// Runs `EAAE_CLI args` through the shell, killed after 600 s (status 124).
CliResult RunCli(const std::string& args);
/// A fresh temporary directory for one test.
std::string TempDir(const std::string& name);
void WriteFile(const std::string& path, const std::string& content);
std::string ReadFile(const std::string& path);

}  // namespace eaae::test
