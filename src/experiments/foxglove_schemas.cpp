#include "foxglove_schemas.hpp"

#include <nlohmann/json.hpp>

namespace eaae::foxglove {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// The shared pieces of Foxglove's definitions: each published schema inlines them.
ordered_json Typed(const char* type, const std::string& description) {
  return {{"type", type}, {"description", description}};
}
ordered_json Time(const std::string& description) {
  return {{"type", "object"},
          {"title", "time"},
          {"properties",
           {{"sec", {{"type", "integer"}, {"minimum", 0}}},
            {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}},
          {"description", description}};
}
ordered_json Duration(const std::string& description) {
  return {{"type", "object"},
          {"title", "duration"},
          {"properties",
           {{"sec", {{"type", "integer"}}},
            {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}},
          {"description", description}};
}
ordered_json Object(const char* title, const std::string& description, ordered_json properties) {
  return {{"title", title},
          {"description", description},
          {"type", "object"},
          {"properties", std::move(properties)}};
}
ordered_json Vector3(const std::string& description) {
  return Object("foxglove.Vector3", description,
                {{"x", Typed("number", "x coordinate length")},
                 {"y", Typed("number", "y coordinate length")},
                 {"z", Typed("number", "z coordinate length")}});
}
ordered_json Point3(const std::string& description) {
  return Object("foxglove.Point3", description,
                {{"x", Typed("number", "x coordinate position")},
                 {"y", Typed("number", "y coordinate position")},
                 {"z", Typed("number", "z coordinate position")}});
}
ordered_json Quaternion(const std::string& description) {
  return Object("foxglove.Quaternion", description,
                {{"x", Typed("number", "x value")},
                 {"y", Typed("number", "y value")},
                 {"z", Typed("number", "z value")},
                 {"w", Typed("number", "w value")}});
}
ordered_json Pose(const std::string& description) {
  return Object("foxglove.Pose", description,
                {{"position", Vector3("Point denoting position in 3D space")},
                 {"orientation", Quaternion("Quaternion denoting orientation in 3D space")}});
}
ordered_json Color(const std::string& description) {
  return Object("foxglove.Color", description,
                {{"r", Typed("number", "Red value between 0 and 1")},
                 {"g", Typed("number", "Green value between 0 and 1")},
                 {"b", Typed("number", "Blue value between 0 and 1")},
                 {"a", Typed("number", "Alpha value between 0 and 1")}});
}
ordered_json ArrayOf(ordered_json items, const std::string& description) {
  return {{"type", "array"}, {"items", std::move(items)}, {"description", description}};
}
ordered_json Enum(const char* title, const std::string& description,
                  const std::vector<std::pair<const char*, const char*>>& values) {
  ordered_json one_of = ordered_json::array();
  int k = 0;
  for (const auto& [name, what] : values) {
    ordered_json v = {{"title", name}, {"const", k++}};
    if (what[0] != '\0') v["description"] = what;
    one_of.push_back(std::move(v));
  }
  return {{"title", title}, {"description", description}, {"oneOf", std::move(one_of)}};
}
std::string Schema(const char* title, const std::string& description, ordered_json properties) {
  return ordered_json{{"title", title},
                      {"description", description},
                      {"type", "object"},
                      {"properties", std::move(properties)}}
      .dump();
}

ordered_json Colors(const std::string& what) {
  return ArrayOf(Color("A color in RGBA format"),
                 "Per-" + what +
                     " colors (if specified, must have the same length as `points`). "
                     "One of `color` or `colors` must be provided.");
}
ordered_json Indices() {
  return ArrayOf({{"type", "integer"}, {"minimum", 0}},
                 "Indices into the `points` and `colors` attribute arrays, which can be used to "
                 "avoid duplicating attribute data.\n\nIf omitted or empty, indexing will not be "
                 "used. This default behavior is equivalent to specifying [0, 1, ..., N-1] for the "
                 "indices (where N is the number of `points` provided).");
}
ordered_json Shape(const char* title, const std::string& description, const std::string& pose,
                   const std::string& size, const std::string& color) {
  return Object(title, description,
                {{"pose", Pose(pose)}, {"size", Vector3(size)}, {"color", Color(color)}});
}

}  // namespace

std::string PoseInFrameSchema() {
  return Schema(
      "foxglove.PoseInFrame", "A timestamped pose for an object or reference frame in 3D space",
      {{"timestamp", Time("Timestamp of pose")},
       {"frame_id", Typed("string", "Frame of reference for pose position and orientation")},
       {"pose", Pose("Pose in 3D space")}});
}

std::string FrameTransformsSchema() {
  const ordered_json transform =
      Object("foxglove.FrameTransform", "A transform between two reference frames in 3D space",
             {{"timestamp", Time("Timestamp of transform")},
              {"parent_frame_id", Typed("string", "Name of the parent frame")},
              {"child_frame_id", Typed("string", "Name of the child frame")},
              {"translation", Vector3("Translation component of the transform")},
              {"rotation", Quaternion("Rotation component of the transform")}});
  return Schema("foxglove.FrameTransforms", "An array of FrameTransform messages",
                {{"transforms", ArrayOf(transform, "Array of transforms")}});
}

std::string LogSchema() {
  return Schema(
      "foxglove.Log", "A log message",
      {{"timestamp", Time("Timestamp of log message")},
       {"level", Enum("foxglove.LogLevel", "Log level",
                      {{"UNKNOWN", ""},
                       {"DEBUG", ""},
                       {"INFO", ""},
                       {"WARNING", ""},
                       {"ERROR", ""},
                       {"FATAL", ""}})},
       {"message", Typed("string", "Log message")},
       {"name", Typed("string", "Process or node name")},
       {"file", Typed("string", "Filename")},
       {"line",
        {{"type", "integer"}, {"minimum", 0}, {"description", "Line number in the file"}}}});
}

std::string PointCloudSchema() {
  const ordered_json field = Object(
      "foxglove.PackedElementField",
      "A field present within each element in a byte array of packed elements.",
      {{"name", Typed("string", "Name of the field")},
       {"offset",
        {{"type", "integer"},
         {"minimum", 0},
         {"description", "Byte offset from start of data buffer"}}},
       {"type",
        Enum("foxglove.NumericType",
             "Type of data in the field. Integers are stored using little-endian byte order.",
             {{"UNKNOWN", ""},
              {"UINT8", ""},
              {"INT8", ""},
              {"UINT16", ""},
              {"INT16", ""},
              {"UINT32", ""},
              {"INT32", ""},
              {"FLOAT32", ""},
              {"FLOAT64", ""}})}});
  return Schema(
      "foxglove.PointCloud",
      "A collection of N-dimensional points, which may contain additional fields with information "
      "like normals, intensity, etc.",
      {{"timestamp", Time("Timestamp of point cloud")},
       {"frame_id", Typed("string", "Frame of reference")},
       {"pose", Pose("The origin of the point cloud relative to the frame of reference")},
       {"point_stride",
        {{"type", "integer"},
         {"minimum", 0},
         {"description", "Number of bytes between points in the `data`"}}},
       {"fields", ArrayOf(field,
                          "Fields in `data`. At least 2 coordinate fields from `x`, `y`, and `z` "
                          "are required for each point's position; `red`, `green`, `blue`, and "
                          "`alpha` are optional for customizing each point's color.")},
       {"data",
        {{"type", "string"},
         {"contentEncoding", "base64"},
         {"description", "Point data, interpreted using `fields`"}}}});
}

std::string SceneUpdateSchema() {
  const ordered_json deletion = Object(
      "foxglove.SceneEntityDeletion", "Command to remove previously published entities",
      {{"timestamp", Time("Timestamp of the deletion. Only matching entities earlier than this "
                          "timestamp will be deleted.")},
       {"type", Enum("foxglove.SceneEntityDeletionType", "Type of deletion action to perform",
                     {{"MATCHING_ID",
                       "Delete the existing entity on the same topic that has the provided `id`"},
                      {"ALL", "Delete all existing entities on the same topic"}})},
       {"id", Typed("string", "Identifier which must match if `type` is `MATCHING_ID`.")}});
  const ordered_json key_value =
      Object("foxglove.KeyValuePair", "A key with its associated value",
             {{"key", Typed("string", "Key")}, {"value", Typed("string", "Value")}});
  const ordered_json arrow =
      Object("foxglove.ArrowPrimitive", "A primitive representing an arrow",
             {{"pose", Pose("Position of the arrow's tail and orientation of the arrow. Identity "
                            "orientation means the arrow points in the +x direction.")},
              {"shaft_length", Typed("number", "Length of the arrow shaft")},
              {"shaft_diameter", Typed("number", "Diameter of the arrow shaft")},
              {"head_length", Typed("number", "Length of the arrow head")},
              {"head_diameter", Typed("number", "Diameter of the arrow head")},
              {"color", Color("Color of the arrow")}});
  const ordered_json cube =
      Shape("foxglove.CubePrimitive", "A primitive representing a cube or rectangular prism",
            "Position of the center of the cube and orientation of the cube",
            "Size of the cube along each axis", "Color of the cube");
  const ordered_json sphere =
      Shape("foxglove.SpherePrimitive", "A primitive representing a sphere or ellipsoid",
            "Position of the center of the sphere and orientation of the sphere",
            "Size (diameter) of the sphere along each axis", "Color of the sphere");
  ordered_json cylinder = Shape(
      "foxglove.CylinderPrimitive",
      "A primitive representing a cylinder, elliptic cylinder, or truncated cone",
      "Position of the center of the cylinder and orientation of the cylinder. The flat face(s) "
      "are perpendicular to the z-axis.",
      "Size of the cylinder's bounding box", "Color of the cylinder");
  cylinder["properties"]["bottom_scale"] =
      Typed("number",
            "0-1, ratio of the diameter of the cylinder's bottom face (min z) to the bottom of the "
            "bounding box");
  cylinder["properties"]["top_scale"] = Typed("number",
                                              "0-1, ratio of the diameter of the cylinder's top "
                                              "face (max z) to the top of the bounding box");
  const ordered_json line = Object(
      "foxglove.LinePrimitive", "A primitive representing a series of points connected by lines",
      {{"type", Enum("foxglove.LineType", "Drawing primitive to use for lines",
                     {{"LINE_STRIP", "Connected line segments: 0-1, 1-2, ..., (n-1)-n"},
                      {"LINE_LOOP", "Closed polygon: 0-1, 1-2, ..., (n-1)-n, n-0"},
                      {"LINE_LIST", "Individual line segments: 0-1, 2-3, 4-5, ..."}})},
       {"pose", Pose("Origin of lines relative to reference frame")},
       {"thickness", Typed("number", "Line thickness")},
       {"scale_invariant",
        Typed("boolean",
              "Indicates whether `thickness` is a fixed size in screen pixels (true), "
              "or specified in world coordinates and scales with distance from the "
              "camera (false)")},
       {"points",
        ArrayOf(Point3("A point representing a position in 3D space"), "Points along the line")},
       {"color",
        Color(
            "Solid color to use for the whole line. One of `color` or `colors` must be provided.")},
       {"colors", Colors("point")},
       {"indices", Indices()}});
  const ordered_json triangles = Object(
      "foxglove.TriangleListPrimitive",
      "A primitive representing a set of triangles or a surface tiled by triangles",
      {{"pose", Pose("Origin of triangles relative to reference frame")},
       {"points",
        ArrayOf(
            Point3("A point representing a position in 3D space"),
            "Vertices to use for triangles, interpreted as a list of triples (0-1-2, 3-4-5, ...)")},
       {"color", Color("Solid color to use for the whole shape. One of `color` or `colors` must be "
                       "provided.")},
       {"colors", Colors("vertex")},
       {"indices", Indices()}});
  const ordered_json text = Object(
      "foxglove.TextPrimitive", "A primitive representing a text label",
      {{"pose", Pose("Position of the center of the text box and orientation of the text. "
                     "Identity orientation means the text is oriented in the xy-plane and flows "
                     "from -x to +x.")},
       {"billboard", Typed("boolean",
                           "Whether the text should respect `pose.orientation` (false) or always "
                           "face the camera (true)")},
       {"font_size", Typed("number", "Font size (height of one line of text)")},
       {"scale_invariant",
        Typed("boolean",
              "Indicates whether `font_size` is a fixed size in screen pixels (true), "
              "or specified in world coordinates and scales with distance from the "
              "camera (false)")},
       {"color", Color("Color of the text")},
       {"text", Typed("string", "Text")}});
  const ordered_json entity = Object(
      "foxglove.SceneEntity",
      "A visual element in a 3D scene. An entity may be composed of multiple primitives which all "
      "share the same frame of reference.",
      {{"timestamp", Time("Timestamp of the entity")},
       {"frame_id", Typed("string", "Frame of reference")},
       {"id", Typed("string",
                    "Identifier for the entity. A entity will replace any prior entity "
                    "on the same topic with the same `id`.")},
       {"lifetime", Duration("Length of time (relative to `timestamp`) after which the entity "
                             "should be automatically removed. Zero value indicates the entity "
                             "should remain visible until it is replaced or deleted.")},
       {"frame_locked",
        Typed("boolean",
              "Whether the entity should keep its location in the fixed frame (false) "
              "or follow the frame specified in `frame_id` as it moves relative to "
              "the fixed frame (true)")},
       {"metadata", ArrayOf(key_value,
                            "Additional user-provided metadata associated with the "
                            "entity. Keys must be unique.")},
       {"arrows", ArrayOf(arrow, "Arrow primitives")},
       {"cubes", ArrayOf(cube, "Cube primitives")},
       {"spheres", ArrayOf(sphere, "Sphere primitives")},
       {"cylinders", ArrayOf(cylinder, "Cylinder primitives")},
       {"lines", ArrayOf(line, "Line primitives")},
       {"triangles", ArrayOf(triangles, "Triangle list primitives")},
       {"texts", ArrayOf(text, "Text primitives")}});
  return Schema("foxglove.SceneUpdate", "An update to the entities displayed in a 3D scene",
                {{"deletions", ArrayOf(deletion, "Scene entities to delete")},
                 {"entities", ArrayOf(entity, "Scene entities to add or replace")}});
}

std::string NumbersSchema(const std::string& title, const std::string& description,
                          const std::vector<std::string>& fields) {
  ordered_json properties = {{"timestamp", Time("Mission time from the run's epoch")}};
  for (const std::string& f : fields) properties[f] = Typed("number", f);
  return ordered_json{{"title", title},
                      {"description", description},
                      {"type", "object"},
                      {"properties", std::move(properties)}}
      .dump();
}

}  // namespace eaae::foxglove
