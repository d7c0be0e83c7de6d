#include "eaae/io/quadrotor_yaml.hpp"

#include "eaae/io/params_yaml.hpp"

namespace eaae::io {

int LineForParameter(const YamlMap& map, const std::string& prefix, const std::string& message) {
  // "quadrotor.mass = -1 must be > 0" -> key "mass" -> its line in the map; at the top level
  // (no prefix) "seed = ..." -> key "seed".
  const std::string head = prefix.empty() ? std::string() : prefix + ".";
  if (message.rfind(head, 0) != 0) return map.Line();
  const size_t start = head.size();
  const size_t end = message.find_first_of(".[ ", start);
  const std::string key = message.substr(start, end - start);
  return map.LineOf(key.c_str());
}

QuadrotorParams ReadQuadrotor(const YamlMap& m) {
  QuadrotorParams q;
  ReadSection(m, "quadrotor", &q);
  return q;
}

QuadrotorParams ParseQuadrotorYaml(const std::string& text, const std::string& file) {
  const YAML::Node root = ParseYaml(text, file);
  return ReadQuadrotor(YamlMap(root, file, ""));
}

QuadrotorParams LoadQuadrotorYaml(const std::string& path) {
  return ParseQuadrotorYaml(ReadTextFile(path), path);
}

}  // namespace eaae::io
