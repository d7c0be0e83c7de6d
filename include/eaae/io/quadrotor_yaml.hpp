#pragma once
// The quadrotor file (the format of shared/reference/quadrotor.yaml).
#include <string>

#include "eaae/dynamics/quadrotor_params.hpp"
#include "eaae/io/yaml_reader.hpp"

namespace eaae::io {

/// Reads every key of a quadrotor mapping (all required but `controller` and
/// `collision_radius_m`), then validates; InputError naming file and line on any defect.
QuadrotorParams ReadQuadrotor(const YamlMap& map);
QuadrotorParams ParseQuadrotorYaml(const std::string& text, const std::string& file);
QuadrotorParams LoadQuadrotorYaml(const std::string& path);
/// The parameters as YAML in the same format, which ReadQuadrotor accepts back.
YAML::Node QuadrotorToYaml(const QuadrotorParams& q);

/// Runs validate(); converts a ParameterError "PREFIX.key... = v must be ..." into an InputError
/// at the line of `key` in `map`.
template <typename F>
void ValidateAt(const YamlMap& map, const std::string& prefix, F&& validate);

}  // namespace eaae::io

#include "eaae/io/quadrotor_yaml_impl.hpp"
