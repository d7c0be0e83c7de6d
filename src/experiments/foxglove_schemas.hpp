#pragma once
// The JSON schemas of the Foxglove message types that run.mcap carries, as Foxglove publishes
// them (foxglove.PoseInFrame, SceneUpdate, PointCloud, FrameTransforms, Log): Foxglove picks its
// panels by the schema name, and other readers can check the messages against the text.
#include <string>
#include <vector>

namespace eaae::foxglove {

std::string PoseInFrameSchema();
std::string SceneUpdateSchema();
std::string PointCloudSchema();
std::string FrameTransformsSchema();
std::string LogSchema();
/// A plain object of numbers (for plots), each property named with its unit: `title` is the
/// schema name, `fields` the number properties beside `timestamp`.
std::string NumbersSchema(const std::string& title, const std::string& description,
                          const std::vector<std::string>& fields);

}  // namespace eaae::foxglove
