// JSON Schemas of the Foxglove message types saflip logs, built from small pieces so each shared
// type (time, vector, quaternion, pose, colour) is defined once.
#include "saflip/rt/log/foxglove.hpp"

namespace saflip::rt::log::foxglove {
namespace {

using nlohmann::json;

json number(const char* description) {
  return {{"type", "number"}, {"description", description}};
}

json object(const char* title, const char* description, json properties) {
  return {{"title", title}, {"description", description}, {"type", "object"}, {"properties", std::move(properties)}};
}

json time_schema(const char* description) {
  return {{"type", "object"},
          {"title", "time"},
          {"description", description},
          {"properties",
           {{"sec", {{"type", "integer"}, {"minimum", 0}}},
            {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}}};
}

json vector3(const char* description) {
  return object("foxglove.Vector3", description,
                {{"x", number("x coordinate")}, {"y", number("y coordinate")}, {"z", number("z coordinate")}});
}

json quaternion() {
  return object("foxglove.Quaternion", "Orientation as a unit quaternion",
                {{"x", number("x")}, {"y", number("y")}, {"z", number("z")}, {"w", number("w")}});
}

json pose_schema(const char* description) {
  return object("foxglove.Pose", description, {{"position", vector3("Position")}, {"orientation", quaternion()}});
}

json color(const char* description) {
  return object("foxglove.Color", description,
                {{"r", number("Red, 0 to 1")},
                 {"g", number("Green, 0 to 1")},
                 {"b", number("Blue, 0 to 1")},
                 {"a", number("Alpha, 0 to 1")}});
}

json array_of(json items, const char* description) {
  return {{"type", "array"}, {"items", std::move(items)}, {"description", description}};
}

json enum_of(const char* title, const char* description, std::initializer_list<std::pair<const char*, int>> values) {
  json one_of = json::array();
  for (const auto& [name, value] : values) {
    one_of.push_back({{"title", name}, {"const", value}});
  }
  return {{"title", title}, {"description", description}, {"oneOf", one_of}};
}

json string_field(const char* description) {
  return {{"type", "string"}, {"description", description}};
}

json scene_entity() {
  json sphere = object("foxglove.SpherePrimitive", "A sphere or ellipsoid",
                       {{"pose", pose_schema("Centre and orientation")},
                        {"size", vector3("Diameters along each axis")},
                        {"color", color("Colour")}});
  json arrow = object("foxglove.ArrowPrimitive", "An arrow along its pose's x axis",
                      {{"pose", pose_schema("Tail position and orientation")},
                       {"shaft_length", number("Shaft length")},
                       {"shaft_diameter", number("Shaft diameter")},
                       {"head_length", number("Head length")},
                       {"head_diameter", number("Head diameter")},
                       {"color", color("Colour")}});
  json text = object("foxglove.TextPrimitive", "A text label",
                     {{"pose", pose_schema("Position of the text")},
                      {"billboard", {{"type", "boolean"}, {"description", "Always face the camera"}}},
                      {"font_size", number("Font size")},
                      {"scale_invariant", {{"type", "boolean"}, {"description", "Constant size on screen"}}},
                      {"color", color("Colour")},
                      {"text", string_field("Text")}});
  json kv = object("foxglove.KeyValuePair", "A key and its value",
                   {{"key", string_field("Key")}, {"value", string_field("Value")}});
  json duration = {
      {"type", "object"},
      {"title", "duration"},
      {"description", "Lifetime; zero keeps the entity until replaced or deleted"},
      {"properties",
       {{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}}};
  // The remaining primitive arrays are always sent empty; declared so the schema names them.
  auto empty_primitives = [](const char* title) { return array_of({{"title", title}, {"type", "object"}}, title); };
  return object("foxglove.SceneEntity", "A visual element of a 3D scene",
                {{"timestamp", time_schema("Timestamp of the entity")},
                 {"frame_id", string_field("Frame of reference")},
                 {"id", string_field("Identifier; replaces an entity with the same id on the topic")},
                 {"lifetime", duration},
                 {"frame_locked", {{"type", "boolean"}, {"description", "Follow frame_id as it moves"}}},
                 {"metadata", array_of(kv, "Key-value metadata")},
                 {"arrows", array_of(arrow, "Arrows")},
                 {"cubes", empty_primitives("foxglove.CubePrimitive")},
                 {"spheres", array_of(sphere, "Spheres")},
                 {"cylinders", empty_primitives("foxglove.CylinderPrimitive")},
                 {"lines", empty_primitives("foxglove.LinePrimitive")},
                 {"triangles", empty_primitives("foxglove.TriangleListPrimitive")},
                 {"texts", array_of(text, "Texts")},
                 {"models", empty_primitives("foxglove.ModelPrimitive")}});
}

json make(Schema s) {
  switch (s) {
    case Schema::kPoseInFrame:
      return object("foxglove.PoseInFrame", "A timestamped pose in a reference frame",
                    {{"timestamp", time_schema("Timestamp of the pose")},
                     {"frame_id", string_field("Frame of reference")},
                     {"pose", pose_schema("Pose in 3D space")}});
    case Schema::kPosesInFrame:
      return object("foxglove.PosesInFrame", "An array of timestamped poses in a reference frame",
                    {{"timestamp", time_schema("Timestamp of the poses")},
                     {"frame_id", string_field("Frame of reference")},
                     {"poses", array_of(pose_schema("A pose"), "Poses in 3D space")}});
    case Schema::kPointCloud: {
      json field = object("foxglove.PackedElementField", "A field of each packed point",
                          {{"name", string_field("Field name")},
                           {"offset", {{"type", "integer"}, {"minimum", 0}, {"description", "Byte offset in a point"}}},
                           {"type", enum_of("foxglove.NumericType", "Type of the field",
                                            {{"UNKNOWN", 0},
                                             {"UINT8", 1},
                                             {"INT8", 2},
                                             {"UINT16", 3},
                                             {"INT16", 4},
                                             {"UINT32", 5},
                                             {"INT32", 6},
                                             {"FLOAT32", 7},
                                             {"FLOAT64", 8}})}});
      return object("foxglove.PointCloud", "A collection of N-dimensional points",
                    {{"timestamp", time_schema("Timestamp of the cloud")},
                     {"frame_id", string_field("Frame of reference")},
                     {"pose", pose_schema("Origin of the cloud in the frame")},
                     {"point_stride", {{"type", "integer"}, {"minimum", 0}, {"description", "Bytes between points"}}},
                     {"fields", array_of(field, "Fields in data")},
                     {"data", {{"type", "string"}, {"contentEncoding", "base64"}, {"description", "Packed points"}}}});
    }
    case Schema::kSceneUpdate: {
      json deletion = object(
          "foxglove.SceneEntityDeletion", "Removes entities",
          {{"timestamp", time_schema("Only entities older than this are removed")},
           {"type", enum_of("foxglove.SceneEntityDeletionType", "What to remove", {{"MATCHING_ID", 0}, {"ALL", 1}})},
           {"id", string_field("Entity id for MATCHING_ID")}});
      return object("foxglove.SceneUpdate", "An update to the entities of a 3D scene",
                    {{"deletions", array_of(deletion, "Entities to remove")},
                     {"entities", array_of(scene_entity(), "Entities to add or replace")}});
    }
    case Schema::kLog:
      return object(
          "foxglove.Log", "A log message",
          {{"timestamp", time_schema("Timestamp of the message")},
           {"level", enum_of("foxglove.LogLevel", "Severity",
                             {{"UNKNOWN", 0}, {"DEBUG", 1}, {"INFO", 2}, {"WARNING", 3}, {"ERROR", 4}, {"FATAL", 5}})},
           {"message", string_field("Message")},
           {"name", string_field("Process or node name")},
           {"file", string_field("Source file")},
           {"line", {{"type", "integer"}, {"minimum", 0}, {"description", "Source line"}}}});
  }
  return {};
}

}  // namespace

std::string_view schema_name(Schema s) {
  switch (s) {
    case Schema::kPoseInFrame:
      return "foxglove.PoseInFrame";
    case Schema::kPosesInFrame:
      return "foxglove.PosesInFrame";
    case Schema::kPointCloud:
      return "foxglove.PointCloud";
    case Schema::kSceneUpdate:
      return "foxglove.SceneUpdate";
    case Schema::kLog:
      return "foxglove.Log";
  }
  return "";
}

std::string schema_text(Schema s) {
  return make(s).dump();
}

}  // namespace saflip::rt::log::foxglove
