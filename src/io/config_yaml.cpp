#include "eaae/io/config_yaml.hpp"

#include <fmt/format.h>

#include "eaae/core/error.hpp"
#include "eaae/io/params_yaml.hpp"
#include "eaae/io/quadrotor_yaml.hpp"
#include "eaae/io/yaml_reader.hpp"

namespace eaae::io {

void ApplyConfigYaml(const std::string& text, const std::string& file, MissionConfig* c) {
  const YAML::Node root_node = ParseYaml(text, file);
  // An empty file is more likely a truncated or wrong one than a wish for the defaults.
  if (root_node.IsNull())
    throw InputError(file, 0, "empty file: no sections (write {} to override nothing)");
  const YamlMap root(root_node, file, "");
  root.AllowOnly(FieldNames(*c));
  YamlReadArchive reader(root);
  c->Serialize(&reader);  // each section is checked where it is read
  ValidateAt(root, "", [&] { ValidateFields(*c, ""); });
}

std::string ConfigToYaml(const MissionConfig& config) {
  MissionConfig c = config;
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  e << YAML::BeginMap;
  YamlWriteArchive writer(&e);
  c.Serialize(&writer);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string ConfigReferenceMarkdown() {
  MissionConfig defaults;
  defaults.Finalize();
  return "| key | default | allowed | meaning |\n|---|---|---|---|\n" + MarkdownRows("", defaults);
}

}  // namespace eaae::io
