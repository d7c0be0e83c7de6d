#pragma once
#include "eaae/core/error.hpp"

namespace eaae::io {

int LineForParameter(const YamlMap& map, const std::string& prefix, const std::string& message);

template <typename F>
void ValidateAt(const YamlMap& map, const std::string& prefix, F&& validate) {
  try {
    validate();
  } catch (const ParameterError& e) {
    throw InputError(map.file(), LineForParameter(map, prefix, e.what()), e.what());
  }
}

}  // namespace eaae::io
