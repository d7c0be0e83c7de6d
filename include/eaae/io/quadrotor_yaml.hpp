#pragma once
// The quadrotor file (the format of shared/reference/quadrotor.yaml).
#include <string>

#include "eaae/dynamics/quadrotor_params.hpp"
#include "eaae/io/yaml_reader.hpp"

namespace eaae::io {

/// Reads a quadrotor mapping by QuadrotorParams' field list (every key required but
/// `controller` and `collision_radius_m`), then validates; InputError naming file and line on
/// any defect. io/params_yaml's WriteSection writes the same format.
QuadrotorParams ReadQuadrotor(const YamlMap& map);
QuadrotorParams ParseQuadrotorYaml(const std::string& text, const std::string& file);
QuadrotorParams LoadQuadrotorYaml(const std::string& path);

/// Runs validate(); converts a ParameterError "PREFIX.key... = v must be ..." into an InputError
/// at the line of `key` in `map`.
template <typename F>
void ValidateAt(const YamlMap& map, const std::string& prefix, F&& validate);

}  // namespace eaae::io

#include "eaae/io/quadrotor_yaml_impl.hpp"
