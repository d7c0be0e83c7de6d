#pragma once
// Error types shared by all modules. Expected failures (no path, no frontier) are results, not
// exceptions; these are for bad input and invalid parameters only.
#include <stdexcept>
#include <string>

namespace eaae {

/// Bad user input (a file or a value read from one). what() is a one-line message naming the
/// file and, where known, the line: "FILE:LINE: message" or "FILE: message".
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 0 when no line applies.
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string message_;
};

/// A parameter struct's Validate() found an out-of-range value. what() names the parameter and
/// the offending value, e.g. "quadrotor.mass = -1 must be > 0".
class ParameterError : public std::invalid_argument {
 public:
  explicit ParameterError(const std::string& message) : std::invalid_argument(message) {}
};

/// Throws ParameterError("NAME = VALUE must be WHAT") unless ok.
void Require(bool ok, const std::string& name, double value, const std::string& what);

}  // namespace eaae
