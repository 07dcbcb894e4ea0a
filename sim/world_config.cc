#include "sim/world_config.h"

#include <cmath>
#include <initializer_list>
#include <map>
#include <numbers>
#include <sstream>

#include "core/yaml_reader.h"
#include "sim/catalogue.h"

namespace cogrec::sim {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
// Slack for "inside" tests, so that a value written to the millimetre on an edge passes.
constexpr double kEdgeSlackM = 1e-9;

// Declares the keys a mapping may hold and rejects any other before a value is read, so a
// misspelt key is reported as unknown rather than as a missing required one.
void AllowOnly(const YamlReader& reader, std::initializer_list<const char*> keys) {
  for (const char* key : keys) reader.Has(key);
  reader.Finish();
}

std::string Format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string Format(const std::vector<double>& values) {
  std::string out;
  for (double v : values) out += (out.empty() ? "" : ", ") + Format(v);
  return "[" + out + "]";
}

template <std::size_t N>
std::array<double, N> ToArray(const std::vector<double>& values) {
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = values[i];
  return out;
}

std::array<double, 3> Rgb(const YamlReader& reader, const std::string& key,
                          const std::array<double, 3>& fallback) {
  const std::vector<double> rgb =
      reader.Numbers(key, 3, std::vector<double>(fallback.begin(), fallback.end()));
  for (double c : rgb) {
    if (c < 0.0 || c > 1.0) reader.Fail(key, "must be 3 numbers in [0, 1], got " + Format(rgb));
  }
  return ToArray<3>(rgb);
}

// "x in [0, 2.2], y in [0, 3.6]", the room's floor for messages.
std::string RoomSpan(const RoomConfig& room) {
  return "x in [0, " + Format(room.width_m) + "], y in [0, " + Format(room.length_m) + "]";
}

bool OnFloor(const RoomConfig& room, double x_m, double y_m) {
  return x_m >= -kEdgeSlackM && x_m <= room.width_m + kEdgeSlackM && y_m >= -kEdgeSlackM &&
         y_m <= room.length_m + kEdgeSlackM;
}


std::string Describe(const TableConfig& table) {
  return "table '" + table.name + "' (" + Format(table.size_m[0]) + " x " +
         Format(table.size_m[1]) + " m)";
}

RoomConfig ReadRoom(const YamlReader& reader) {
  AllowOnly(reader,
            {"width_m", "length_m", "wall_height_m", "wall_thickness_m", "floor_rgb", "wall_rgb"});
  RoomConfig room;
  room.width_m = reader.PositiveNumber("width_m", room.width_m);
  room.length_m = reader.PositiveNumber("length_m", room.length_m);
  room.wall_height_m = reader.PositiveNumber("wall_height_m", room.wall_height_m);
  room.wall_thickness_m = reader.PositiveNumber("wall_thickness_m", room.wall_thickness_m);
  room.floor_rgb = Rgb(reader, "floor_rgb", room.floor_rgb);
  room.wall_rgb = Rgb(reader, "wall_rgb", room.wall_rgb);
  return room;
}

TableConfig ReadTable(const YamlReader& reader, const RoomConfig& room) {
  AllowOnly(reader, {"name", "center_m", "size_m", "yaw_deg", "top_thickness_m", "rgb"});
  TableConfig table;
  table.name = reader.String("name");
  if (table.name.empty()) reader.Fail("name", "must be a non-empty name");
  table.center_m = ToArray<2>(reader.Numbers("center_m", 2));
  table.size_m = ToArray<3>(reader.Numbers("size_m", 3, /*positive=*/true));
  table.yaw_rad = reader.Number("yaw_deg", 0.0) * kRadPerDeg;
  table.top_thickness_m = reader.PositiveNumber("top_thickness_m", table.top_thickness_m);
  if (table.top_thickness_m >= table.size_m[2]) {
    reader.Fail("top_thickness_m", "must be less than the table's height (size_m[2] = " +
                                       Format(table.size_m[2]) + "), got " +
                                       Format(table.top_thickness_m));
  }
  table.rgb = Rgb(reader, "rgb", table.rgb);

  const double c = std::cos(table.yaw_rad);
  const double s = std::sin(table.yaw_rad);
  for (const double sx : {-0.5, 0.5}) {
    for (const double sy : {-0.5, 0.5}) {
      const double ox = sx * table.size_m[0];
      const double oy = sy * table.size_m[1];
      const double x = table.center_m[0] + c * ox - s * oy;
      const double y = table.center_m[1] + s * ox + c * oy;
      if (!OnFloor(room, x, y)) {
        reader.Fail("", Describe(table) + " must lie fully inside the room (" + RoomSpan(room) +
                            " m); its corner (" + Format(x) + ", " + Format(y) + ") is outside");
      }
    }
  }
  return table;
}

// `on: OTHER`: dropped on an object named earlier, at `offset_m` from its base centre in its
// frame, turned by `yaw_deg` from it. Whether it stays there is the physics' to say.
void ReadStacked(const YamlReader& reader, const std::vector<ObjectConfig>& earlier,
                 ObjectPlacement* placement) {
  for (const char* key : {"table", "xy_m", "region"}) {
    if (reader.Has(key)) {
      reader.Fail(key, "does not go with on: a stacked object stands where its support does");
    }
  }
  placement->on_object = reader.String("on");
  std::string names;
  for (const ObjectConfig& other : earlier) {
    if (other.name == placement->on_object) placement->table = other.placement.table;
    names += (names.empty() ? "" : ", ") + other.name;
  }
  if (placement->table.empty()) {
    reader.Fail("on", "no object '" + placement->on_object + "' before this one (the support " +
                          "must come earlier in objects; earlier: " +
                          (names.empty() ? "none" : names) + ")");
  }
  placement->on_offset_m = ToArray<2>(reader.Numbers("offset_m", 2, std::vector<double>{0, 0}));
  placement->on_yaw_rad = reader.Number("yaw_deg", 0.0) * kRadPerDeg;
}

ObjectConfig ReadObject(const YamlReader& reader, const std::vector<TableConfig>& tables,
                        const std::vector<ObjectConfig>& earlier, const Catalogue& catalogue) {
  AllowOnly(reader, {"model", "name", "table", "xy_m", "yaw_deg", "region", "on", "offset_m"});
  ObjectConfig object;
  object.model = reader.String("model");
  catalogue.Get(object.model, reader.Where("model"));
  object.name = reader.String("name", object.model);
  if (object.name.empty()) reader.Fail("name", "must be a non-empty name");

  ObjectPlacement& placement = object.placement;
  if (reader.Has("on")) {
    ReadStacked(reader, earlier, &placement);
    return object;
  }
  if (reader.Has("offset_m")) reader.Fail("offset_m", "applies only with on (a stacked object)");
  placement.table = reader.String("table");
  const TableConfig* table = nullptr;
  std::string table_names;
  for (const auto& t : tables) {
    if (t.name == placement.table) table = &t;
    table_names += (table_names.empty() ? "" : ", ") + t.name;
  }
  if (table == nullptr) {
    reader.Fail("table", "unknown table '" + placement.table + "' (tables in this world: " +
                             (table_names.empty() ? "none" : table_names) + ")");
  }

  const bool fixed = reader.Has("xy_m");
  const bool region = reader.Has("region");
  if (fixed == region) {
    reader.Fail("", std::string("needs exactly one of xy_m (a fixed spot) or region (a random "
                                "spot), got ") +
                        (fixed ? "both" : "neither"));
  }
  const double half_x = 0.5 * table->size_m[0];
  const double half_y = 0.5 * table->size_m[1];
  if (fixed) {
    const std::vector<double> xy = reader.Numbers("xy_m", 2);
    const std::array<double, 2> p_T = InTableFrame(*table, xy[0], xy[1]);
    if (std::abs(p_T[0]) > half_x + kEdgeSlackM || std::abs(p_T[1]) > half_y + kEdgeSlackM) {
      reader.Fail("xy_m", "must lie on the top of " + Describe(*table) + " centred at " +
                              Format({table->center_m[0], table->center_m[1]}) + ", got " +
                              Format(xy));
    }
    placement.fixed_xy_m = ToArray<2>(xy);
    placement.fixed_yaw_rad = reader.Number("yaw_deg", 0.0) * kRadPerDeg;
  } else {
    if (reader.Has("yaw_deg")) reader.Fail("yaw_deg", "applies only with xy_m, not with region");
    const YamlReader area = reader.Map("region");
    AllowOnly(area, {"center_m", "size_m"});
    const std::vector<double> center = area.Numbers("center_m", 2);
    const std::vector<double> size = area.Numbers("size_m", 2, /*positive=*/true);
    const double x_lo = center[0] - 0.5 * size[0], x_hi = center[0] + 0.5 * size[0];
    const double y_lo = center[1] - 0.5 * size[1], y_hi = center[1] + 0.5 * size[1];
    if (x_lo < -half_x - kEdgeSlackM || x_hi > half_x + kEdgeSlackM ||
        y_lo < -half_y - kEdgeSlackM || y_hi > half_y + kEdgeSlackM) {
      area.Fail("", "must lie inside the top of " + Describe(*table) + ", i.e. within x in [" +
                        Format(-half_x) + ", " + Format(half_x) + "], y in [" + Format(-half_y) +
                        ", " + Format(half_y) + "] m of its centre; it spans x in [" +
                        Format(x_lo) + ", " + Format(x_hi) + "], y in [" + Format(y_lo) + ", " +
                        Format(y_hi) + "]");
    }
    placement.region_center_m = ToArray<2>(center);
    placement.region_size_m = ToArray<2>(size);
  }
  return object;
}

LightConfig ReadLight(const YamlReader& reader, const RoomConfig& room) {
  AllowOnly(reader, {"position_m", "intensity", "rgb"});
  LightConfig light;
  const std::vector<double> p = reader.Numbers("position_m", 3);
  if (!OnFloor(room, p[0], p[1]) || p[2] < -kEdgeSlackM ||
      p[2] > room.wall_height_m + kEdgeSlackM) {
    reader.Fail("position_m", "must be inside the room (" + RoomSpan(room) + ", z in [0, " +
                                  Format(room.wall_height_m) + "] m), got " + Format(p));
  }
  light.position_m = ToArray<3>(p);
  light.intensity = reader.NonNegativeNumber("intensity", light.intensity);
  light.rgb = Rgb(reader, "rgb", light.rgb);
  return light;
}

RobotConfig ReadRobot(const YamlReader& reader, const RoomConfig& room) {
  AllowOnly(reader, {"urdf", "start", "pan_deg", "tilt_deg"});
  RobotConfig robot;
  robot.urdf_path = reader.ExistingPath("urdf");
  const YamlReader start = reader.Map("start");
  AllowOnly(start, {"x_m", "y_m", "yaw_deg"});
  robot.start_x_m = start.Number("x_m");
  if (!(robot.start_x_m > 0.0 && robot.start_x_m < room.width_m)) {
    start.Fail("x_m", "must be inside the room (0 < x_m < " + Format(room.width_m) + "), got " +
                          Format(robot.start_x_m));
  }
  robot.start_y_m = start.Number("y_m");
  if (!(robot.start_y_m > 0.0 && robot.start_y_m < room.length_m)) {
    start.Fail("y_m", "must be inside the room (0 < y_m < " + Format(room.length_m) + "), got " +
                          Format(robot.start_y_m));
  }
  robot.start_yaw_rad = start.Number("yaw_deg", 0.0) * kRadPerDeg;
  robot.start_pan_rad = reader.Number("pan_deg", 0.0) * kRadPerDeg;
  robot.start_tilt_rad = reader.Number("tilt_deg", 0.0) * kRadPerDeg;
  return robot;
}

}  // namespace

std::array<double, 2> InTableFrame(const TableConfig& table, double x_W, double y_W) {
  const double dx = x_W - table.center_m[0];
  const double dy = y_W - table.center_m[1];
  const double c = std::cos(table.yaw_rad);
  const double s = std::sin(table.yaw_rad);
  return {c * dx + s * dy, -s * dx + c * dy};
}

WorldConfig LoadWorldConfig(const std::string& path) {
  const YamlReader root = YamlReader::LoadFile(path);
  AllowOnly(root, {"seed", "catalogue", "room", "tables", "objects", "ambient", "lights", "robot",
                   "kinect"});
  WorldConfig world;
  world.file = path;
  const int seed = root.Integer("seed", static_cast<int>(world.seed));
  if (seed < 0) root.Fail("seed", "must be a whole number >= 0, got " + std::to_string(seed));
  world.seed = static_cast<unsigned>(seed);

  world.catalogue_path = root.ExistingPath("catalogue");
  const Catalogue catalogue = LoadCatalogue(world.catalogue_path);
  world.room = ReadRoom(root.OptionalMap("room"));

  std::map<std::string, std::string> table_where;  // name -> "tables[i]"
  for (const YamlReader& reader : root.MapList("tables")) {
    TableConfig table = ReadTable(reader, world.room);
    const auto [it, added] = table_where.emplace(table.name, reader.key_path());
    if (!added) reader.Fail("name", "'" + table.name + "' is already used by " + it->second);
    world.tables.push_back(std::move(table));
  }

  std::map<std::string, std::string> object_where;
  for (const YamlReader& reader : root.MapList("objects")) {
    ObjectConfig object = ReadObject(reader, world.tables, world.objects, catalogue);
    const auto [it, added] = object_where.emplace(object.name, reader.key_path());
    if (!added) {
      reader.Fail("name", "'" + object.name + "' is already used by " + it->second +
                              " (names default to the model; give each a unique name)");
    }
    world.objects.push_back(std::move(object));
  }

  world.ambient = root.NonNegativeNumber("ambient", world.ambient);
  for (const YamlReader& reader : root.MapList("lights", /*required=*/true)) {
    world.lights.push_back(ReadLight(reader, world.room));
  }
  if (world.lights.empty()) root.Fail("lights", "must list at least one light");

  world.robot = ReadRobot(root.Map("robot"), world.room);
  ReadKinectParams(root.OptionalMap("kinect"), &world.kinect);
  return world;
}

}  // namespace cogrec::sim
