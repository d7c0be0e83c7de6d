#include "parse_util.hpp"

#include <fmt/format.h>
#include <charconv>
#include <cmath>

#include "eaae/core/error.hpp"
#include "eaae/io/config_yaml.hpp"
#include "eaae/io/yaml_reader.hpp"

namespace eaae::cli {

std::vector<double> ParseNumberList(const std::string& text, size_t count,
                                    const std::string& option) {
  std::vector<double> out;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string field =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double v = 0.0;
    const char* first = field.data();
    if (!field.empty() && *first == '+') ++first;
    const auto [p, ec] = std::from_chars(first, field.data() + field.size(), v);
    if (field.empty() || ec != std::errc() || p != field.data() + field.size() ||
        !std::isfinite(v)) {
      throw InputError(option, 0, fmt::format("'{}' is not a finite number", field));
    }
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != count) {
    throw InputError(option, 0,
                     fmt::format("expected {} comma-separated numbers, got {}", count, out.size()));
  }
  return out;
}

std::optional<double> ParseFinite(const std::string& input) {
  double v = 0.0;
  const char* first = input.data();
  const char* last = input.data() + input.size();
  if (first != last && *first == '+') ++first;
  const auto [p, ec] = std::from_chars(first, last, v);
  if (input.empty() || ec != std::errc() || p != last || !std::isfinite(v)) return std::nullopt;
  return v;
}

CLI::Validator FiniteRange(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& input) -> std::string {
        const std::optional<double> parsed = ParseFinite(input);
        if (!parsed) return fmt::format("'{}' is not a finite number", input);
        const double v = *parsed;
        if (v < lo || v > hi) return fmt::format("{} is not in [{}, {}]", input, lo, hi);
        return std::string();
      },
      fmt::format("FLOAT in [{} - {}]", lo, hi));
}

void CheckPose(const World& world, const Vec3& p_W, double radius_m, const std::string& option) {
  if (!world.bounds().Contains(p_W)) {
    const Aabb& b = world.bounds();
    throw InputError(option, 0,
                     fmt::format("({}, {}, {}) is outside the bounds [{}, {}, {}] to [{}, {}, {}]",
                                 p_W.x(), p_W.y(), p_W.z(), b.min_W.x(), b.min_W.y(), b.min_W.z(),
                                 b.max_W.x(), b.max_W.y(), b.max_W.z()));
  }
  if (world.InCollision(p_W, radius_m)) {
    throw InputError(option, 0,
                     fmt::format("({}, {}, {}) is within {} m of an obstacle", p_W.x(), p_W.y(),
                                 p_W.z(), radius_m));
  }
}

std::optional<StartPose> ParseStart(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const std::vector<double> v = ParseNumberList(text, 4, "--start");
  return StartPose{Vec3(v[0], v[1], v[2]), v[3]};
}

MissionConfig LoadMissionConfig(const std::string& path,
                                const std::function<void(MissionConfig&)>& adjust) {
  MissionConfig config;
  if (!path.empty()) io::ApplyConfigYaml(io::ReadTextFile(path), path, &config);
  adjust(config);
  try {
    config.Finalize();
  } catch (const ParameterError& e) {
    throw InputError(path.empty() ? "--config" : path, 0, e.what());
  }
  return config;
}

}  // namespace eaae::cli
