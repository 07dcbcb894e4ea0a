// Writes the object catalogue's meshes, models/<name>/<name>.{obj,mtl,png}, procedurally and
// deterministically (fixed seeds, fixed-precision text), so the committed bytes can be regenerated
// exactly. Usage: cogrec_make_models [output_dir]   (default: the source models/ folder)
//
// Mesh conventions: metres, z up, base at z = 0, centred on the z axis, triangles wound
// counter-clockwise seen from outside, outward `vn` normals. Texture coordinates follow OBJ/OpenGL:
// v = 0 is the bottom row of the PNG. Every texture is laid out the same way:
//   rows [0, H - cap_rows)         the side unrolled: u = angle from -x (or perimeter position)
//                                  counter-clockwise seen from above, v = height
//   rows [H - cap_rows, H), left   the bottom cap seen from below
//   rows [H - cap_rows, H), right  the top cap (and an open object's interior) seen from above
// The main label, u in [0, 0.5] or a box's first face, faces -y.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/input_error.h"

namespace {

namespace fs = std::filesystem;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr int kTextureWidth = 512;
constexpr int kTextureHeight = 256;
constexpr int kRevolutionSegments = 48;
constexpr int kMaxTriangles = 3000;
// Side and cap artwork is drawn this many times finer than the texture, then area-averaged down.
constexpr int kSupersample = 2;

// std::mt19937's sequence is fixed by the standard; the distributions are not, so map it by hand.
class Random {
 public:
  explicit Random(std::uint32_t seed) : engine_(seed) {}
  double Uniform(double lo, double hi) { return lo + (hi - lo) * (engine_() / 4294967296.0); }
  // In [lo, hi], both included.
  int Int(int lo, int hi) {
    return lo + static_cast<int>(engine_() % static_cast<std::uint32_t>(hi - lo + 1));
  }
  bool Chance(double p) { return Uniform(0.0, 1.0) < p; }

 private:
  std::mt19937 engine_;
};

// ---------------------------------------------------------------------------------------------
// Texture layout

// A pixel rectangle [x0, x1) x [y0, y1) of the texture; row 0 is the top of the PNG (v = 1).
struct Region {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

  cv::Rect Rect() const { return {x0, y0, x1 - x0, y1 - y0}; }
  // s runs along +u and t along +v, both in [0, 1], between the centres of the edge texels.
  Vector2d Uv(double s, double t) const {
    return {(x0 + 0.5 + s * (x1 - x0 - 1)) / kTextureWidth,
            1.0 - (y1 - 0.5 - t * (y1 - y0 - 1)) / kTextureHeight};
  }
};

struct TextureLayout {
  Region side, bottom, top;
};

// Caps are inset by a few texels so that filtering does not bleed the side into them.
TextureLayout MakeLayout(int cap_rows) {
  constexpr int kInset = 2;
  const int split = kTextureHeight - cap_rows;
  TextureLayout layout;
  layout.side = {0, 0, kTextureWidth, split};
  layout.bottom = {kInset, split + kInset, kTextureWidth / 2 - kInset, kTextureHeight - kInset};
  layout.top = {kTextureWidth / 2 + kInset, split + kInset, kTextureWidth - kInset,
                kTextureHeight - kInset};
  return layout;
}

// ---------------------------------------------------------------------------------------------
// Geometry

struct Vertex {
  Vector3d p;   // [m]
  Vector3d n;   // unit, outward
  Vector2d uv;  // v up
};

// The xy rectangle [m] a cap's texture region covers.
struct Extent {
  double x_min = 0, y_min = 0, x_max = 0, y_max = 0;
};

// A mesh plus what its texture painter needs to know about where each surface lands.
struct Shape {
  std::vector<Vertex> vertices;
  std::vector<std::array<int, 3>> triangles;
  double side_length_m = 0;  // circumference or perimeter: the unrolled side's width
  double height_m = 0;
  std::vector<std::pair<double, double>> panels;  // u ranges of the side's faces or label areas
  Extent bottom, top;
  bool round_caps = true;  // caps are discs (revolved) rather than polygons (extruded)

  int Add(const Vertex& v) {
    vertices.push_back(v);
    return static_cast<int>(vertices.size()) - 1;
  }
  void Triangle(int a, int b, int c) { triangles.push_back({a, b, c}); }
};

// Planar projection of (x, y) onto a cap region; the bottom is mirrored so it reads from below.
Vector2d CapUv(const Region& region, const Extent& e, double x, double y, bool from_below) {
  const double s = (x - e.x_min) / (e.x_max - e.x_min);
  const double t = (y - e.y_min) / (e.y_max - e.y_min);
  return region.Uv(s, from_below ? 1.0 - t : t);
}

enum class Part { kBottom, kSide, kTop };

// A stretch of a revolved profile with smooth normals; consecutive runs meet at sharp edges.
// Profiles start on the axis at the base, go outward, up, and back to the axis, so the solid is
// on the left of the walking direction in the (r, z) plane.
struct ProfileRun {
  Part part;
  std::vector<Vector2d> rz_m;  // (radius, height)
};

void Append(std::vector<Vector2d>* points, const Vector2d& p) {
  if (points->empty() || (points->back() - p).norm() > 1e-9) points->push_back(p);
}

// A circular arc around `centre` (r, z) [m]; angles [rad] are measured from +r towards +z.
void AppendArc(std::vector<Vector2d>* points, const Vector2d& centre, double radius,
               double from_rad, double to_rad, int steps) {
  for (int i = 0; i <= steps; ++i) {
    const double a = from_rad + (to_rad - from_rad) * i / steps;
    Append(points, centre + radius * Vector2d(std::cos(a), std::sin(a)));
  }
}

// A bottle shoulder from `from` to `to` (r, z) [m], vertical at both ends.
void AppendShoulder(std::vector<Vector2d>* points, const Vector2d& from, const Vector2d& to,
                    int steps) {
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    Append(points, {to.x() + (from.x() - to.x()) * 0.5 * (1.0 + std::cos(kPi * t)),
                    from.y() + (to.y() - from.y()) * t});
  }
}

// A rounded groove `depth_m` deep and `width_m` tall in a wall of radius `radius_m`.
void AppendGroove(std::vector<Vector2d>* points, double radius_m, double z_centre_m,
                  double width_m, double depth_m, int steps) {
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    Append(points, {radius_m - depth_m * 0.5 * (1.0 - std::cos(2.0 * kPi * t)),
                    z_centre_m - 0.5 * width_m + width_m * t});
  }
}

Shape Revolve(const std::vector<ProfileRun>& runs, const TextureLayout& layout) {
  Shape shape;
  double side_radius = 0, bottom_radius = 0, top_radius = 0;
  for (const ProfileRun& run : runs) {
    for (const Vector2d& p : run.rz_m) {
      shape.height_m = std::max(shape.height_m, p.y());
      double& radius = run.part == Part::kSide     ? side_radius
                       : run.part == Part::kBottom ? bottom_radius
                                                   : top_radius;
      radius = std::max(radius, p.x());
    }
  }
  shape.side_length_m = 2.0 * kPi * side_radius;
  shape.panels = {{0.0, 0.5}, {0.5, 0.75}, {0.75, 1.0}};
  shape.bottom = {-bottom_radius, -bottom_radius, bottom_radius, bottom_radius};
  shape.top = {-top_radius, -top_radius, top_radius, top_radius};

  constexpr int kS = kRevolutionSegments;
  for (const ProfileRun& run : runs) {
    const std::vector<Vector2d>& rz = run.rz_m;
    const int n = static_cast<int>(rz.size());
    // Outward normal of segment i in the (r, z) plane: the walking direction turned clockwise.
    std::vector<Vector2d> segment_normals;
    for (int i = 0; i + 1 < n; ++i) {
      const Vector2d d = rz[i + 1] - rz[i];
      segment_normals.push_back(Vector2d(d.y(), -d.x()).normalized());
    }
    std::vector<int> first_of_ring;
    for (int i = 0; i < n; ++i) {
      Vector2d nrz = Vector2d::Zero();
      if (i > 0) nrz += segment_normals[i - 1];
      if (i + 1 < n) nrz += segment_normals[i];
      nrz.normalize();
      first_of_ring.push_back(static_cast<int>(shape.vertices.size()));
      // The seam is at -x so that the main label (u in [0, 0.5]) faces -y like a box's front;
      // j = kS repeats j = 0 with u = 1 so that the seam has both ends of the texture.
      for (int j = 0; j <= kS; ++j) {
        const double angle = kPi + 2.0 * kPi * (j % kS) / kS;
        const double c = std::cos(angle), s = std::sin(angle);
        Vertex v;
        v.p = {rz[i].x() * c, rz[i].x() * s, rz[i].y()};
        v.n = {nrz.x() * c, nrz.x() * s, nrz.y()};
        switch (run.part) {
          case Part::kSide:
            v.uv = {static_cast<double>(j) / kS,
                    layout.side.Uv(0.0, rz[i].y() / shape.height_m).y()};
            break;
          case Part::kBottom:
            v.uv = CapUv(layout.bottom, shape.bottom, v.p.x(), v.p.y(), true);
            break;
          case Part::kTop:
            v.uv = CapUv(layout.top, shape.top, v.p.x(), v.p.y(), false);
            break;
        }
        shape.Add(v);
      }
    }
    // Quad a0 a1 b1 b0 between profile points a = i and b = i + 1 is counter-clockwise seen from
    // outside; its triangle touching a point on the axis collapses and is left out.
    for (int i = 0; i + 1 < n; ++i) {
      for (int j = 0; j < kS; ++j) {
        const int a0 = first_of_ring[i] + j, a1 = a0 + 1;
        const int b0 = first_of_ring[i + 1] + j, b1 = b0 + 1;
        if (rz[i].x() > 1e-9) shape.Triangle(a0, a1, b1);
        if (rz[i + 1].x() > 1e-9) shape.Triangle(a0, b1, b0);
      }
    }
  }
  return shape;
}

// A vertical prism over a convex polygon given counter-clockwise seen from above.
Shape Extrude(const std::vector<Vector2d>& polygon_m, double height_m,
              const TextureLayout& layout) {
  Shape shape;
  shape.height_m = height_m;
  shape.round_caps = false;
  const int n = static_cast<int>(polygon_m.size());
  std::vector<double> perimeter_at{0.0};
  for (int k = 0; k < n; ++k) {
    perimeter_at.push_back(perimeter_at.back() + (polygon_m[(k + 1) % n] - polygon_m[k]).norm());
  }
  shape.side_length_m = perimeter_at.back();
  Extent extent{1e9, 1e9, -1e9, -1e9};
  for (const Vector2d& p : polygon_m) {
    extent = {std::min(extent.x_min, p.x()), std::min(extent.y_min, p.y()),
              std::max(extent.x_max, p.x()), std::max(extent.y_max, p.y())};
  }
  shape.bottom = shape.top = extent;

  const double v_bottom = layout.side.Uv(0.0, 0.0).y(), v_top = layout.side.Uv(0.0, 1.0).y();
  for (int k = 0; k < n; ++k) {
    const Vector2d& p = polygon_m[k];
    const Vector2d& q = polygon_m[(k + 1) % n];
    const Vector2d d = (q - p).normalized();
    const Vector3d normal(d.y(), -d.x(), 0.0);
    const double u0 = perimeter_at[k] / shape.side_length_m;
    const double u1 = perimeter_at[k + 1] / shape.side_length_m;
    shape.panels.push_back({u0, u1});
    const int a0 = shape.Add({{p.x(), p.y(), 0.0}, normal, {u0, v_bottom}});
    const int a1 = shape.Add({{q.x(), q.y(), 0.0}, normal, {u1, v_bottom}});
    const int b1 = shape.Add({{q.x(), q.y(), height_m}, normal, {u1, v_top}});
    const int b0 = shape.Add({{p.x(), p.y(), height_m}, normal, {u0, v_top}});
    shape.Triangle(a0, a1, b1);
    shape.Triangle(a0, b1, b0);
  }
  std::vector<int> top, bottom;
  for (const Vector2d& p : polygon_m) {
    top.push_back(shape.Add({{p.x(), p.y(), height_m}, Vector3d::UnitZ(),
                             CapUv(layout.top, extent, p.x(), p.y(), false)}));
    bottom.push_back(shape.Add({{p.x(), p.y(), 0.0}, -Vector3d::UnitZ(),
                                CapUv(layout.bottom, extent, p.x(), p.y(), true)}));
  }
  for (int k = 1; k + 1 < n; ++k) {
    shape.Triangle(top[0], top[k], top[k + 1]);
    shape.Triangle(bottom[0], bottom[k + 1], bottom[k]);
  }
  return shape;
}

std::vector<Vector2d> Rectangle(double width_x_m, double depth_y_m) {
  const double x = 0.5 * width_x_m, y = 0.5 * depth_y_m;
  return {{-x, -y}, {x, -y}, {x, y}, {-x, y}};
}

// ---------------------------------------------------------------------------------------------
// The objects' shapes [m]

Shape YellowCup(const TextureLayout& layout) {
  constexpr double kBottomR = 0.030, kTopR = 0.0425, kHeight = 0.095;
  constexpr double kWall = 0.003, kFloorZ = 0.006;
  const double slope = (kTopR - kBottomR) / kHeight;
  const double inner_floor_r = kBottomR - kWall + slope * kFloorZ;
  return Revolve({{Part::kBottom, {{0.0, 0.0}, {kBottomR, 0.0}}},
                  {Part::kSide, {{kBottomR, 0.0}, {kTopR, kHeight}}},
                  {Part::kTop, {{kTopR, kHeight}, {kTopR - kWall, kHeight}}},
                  {Part::kTop, {{kTopR - kWall, kHeight}, {inner_floor_r, kFloorZ}}},
                  {Part::kTop, {{inner_floor_r, kFloorZ}, {0.0, kFloorZ}}}},
                 layout);
}

Shape RedCan(const TextureLayout& layout) {
  constexpr double kR = 0.033, kHeight = 0.122, kRound = 0.003;
  std::vector<Vector2d> side;
  AppendArc(&side, {kR - kRound, kRound}, kRound, -0.5 * kPi, 0.0, 3);
  AppendArc(&side, {kR - kRound, kHeight - kRound}, kRound, 0.0, 0.5 * kPi, 3);
  return Revolve({{Part::kBottom, {{0.0, 0.0}, {kR - kRound, 0.0}}},
                  {Part::kSide, side},
                  {Part::kTop, {{kR - kRound, kHeight}, {0.0, kHeight}}}},
                 layout);
}

Shape GreenBottle(const TextureLayout& layout) {
  constexpr double kBodyR = 0.0325, kNeckR = 0.0125, kHeight = 0.19, kRound = 0.003;
  std::vector<Vector2d> side;
  AppendArc(&side, {kBodyR - kRound, kRound}, kRound, -0.5 * kPi, 0.0, 3);
  AppendShoulder(&side, {kBodyR, 0.130}, {kNeckR, 0.165}, 8);
  AppendArc(&side, {kNeckR - kRound, kHeight - kRound}, kRound, 0.0, 0.5 * kPi, 3);
  return Revolve({{Part::kBottom, {{0.0, 0.0}, {kBodyR - kRound, 0.0}}},
                  {Part::kSide, side},
                  {Part::kTop, {{kNeckR - kRound, kHeight}, {0.0, kHeight}}}},
                 layout);
}

// Outer and inner walls are spherical zones; the rim is a flat ring.
Shape WhiteBowl(const TextureLayout& layout) {
  constexpr double kFootR = 0.035, kRimR = 0.075, kHeight = 0.06, kRim = 0.004, kFloorZ = 0.006;
  const double outer_zc = (kRimR * kRimR + kHeight * kHeight - kFootR * kFootR) / (2 * kHeight);
  const double outer_r = std::hypot(kFootR, outer_zc);
  const double inner_rim_r = kRimR - kRim, depth = kHeight - kFloorZ;
  const double inner_r = (inner_rim_r * inner_rim_r + depth * depth) / (2 * depth);
  const double inner_zc = kFloorZ + inner_r;
  std::vector<Vector2d> outer, inner;
  const double outer_from = std::atan2(kFootR, outer_zc);
  const double outer_to = std::atan2(kRimR, outer_zc - kHeight);
  for (int i = 0; i <= 10; ++i) {
    const double a = outer_from + (outer_to - outer_from) * i / 10;
    Append(&outer, {outer_r * std::sin(a), outer_zc - outer_r * std::cos(a)});
  }
  const double inner_from = std::atan2(inner_rim_r, inner_zc - kHeight);
  for (int i = 0; i <= 12; ++i) {
    const double a = inner_from * (12 - i) / 12;
    Append(&inner, {inner_r * std::sin(a), inner_zc - inner_r * std::cos(a)});
  }
  return Revolve({{Part::kBottom, {{0.0, 0.0}, {kFootR, 0.0}}},
                  {Part::kSide, outer},
                  {Part::kTop, {{kRimR, kHeight}, {inner_rim_r, kHeight}}},
                  {Part::kTop, inner}},
                 layout);
}

// A body and a screw lid separated by a small groove.
Shape OrangeJar(const TextureLayout& layout) {
  constexpr double kR = 0.045, kGrooveR = 0.0425, kHeight = 0.08;
  constexpr double kBodyTop = 0.064, kLidBottom = 0.067, kRound = 0.002;
  std::vector<Vector2d> body, lid;
  AppendArc(&body, {kR - kRound, kRound}, kRound, -0.5 * kPi, 0.0, 3);
  Append(&body, {kR, kBodyTop});
  Append(&lid, {kR, kLidBottom});
  AppendArc(&lid, {kR - kRound, kHeight - kRound}, kRound, 0.0, 0.5 * kPi, 3);
  return Revolve({{Part::kBottom, {{0.0, 0.0}, {kR - kRound, 0.0}}},
                  {Part::kSide, body},
                  {Part::kSide, {{kR, kBodyTop}, {kGrooveR, kBodyTop}}},
                  {Part::kSide, {{kGrooveR, kBodyTop}, {kGrooveR, kLidBottom}}},
                  {Part::kSide, {{kGrooveR, kLidBottom}, {kR, kLidBottom}}},
                  {Part::kSide, lid},
                  {Part::kTop, {{kR - kRound, kHeight}, {0.0, kHeight}}}},
                 layout);
}

// Corners on the x axis: 7 cm across corners (x), 6.06 cm across flats (y).
Shape PurplePrism(const TextureLayout& layout) {
  constexpr double kCornerR = 0.035, kHeight = 0.11;
  std::vector<Vector2d> hexagon;
  for (int k = 0; k < 6; ++k) {
    hexagon.push_back(kCornerR * Vector2d(std::cos(k * kPi / 3), std::sin(k * kPi / 3)));
  }
  return Extrude(hexagon, kHeight, layout);
}

Shape BlueBox(const TextureLayout& layout) {
  return Extrude(Rectangle(0.10, 0.06), 0.14, layout);
}
Shape CerealBoxA(const TextureLayout& layout) {
  return Extrude(Rectangle(0.19, 0.07), 0.28, layout);
}
Shape CerealBoxB(const TextureLayout& layout) {
  return Extrude(Rectangle(0.24, 0.08), 0.32, layout);
}

// A brown glass bottle with a long neck and a lip.
Shape TallBottleA(const TextureLayout& layout) {
  constexpr double kBodyR = 0.045, kNeckR = 0.0145, kHeight = 0.30, kRound = 0.004;
  std::vector<Vector2d> side;
  AppendArc(&side, {kBodyR - kRound, kRound}, kRound, -0.5 * kPi, 0.0, 3);
  AppendShoulder(&side, {kBodyR, 0.190}, {kNeckR, 0.245}, 8);
  Append(&side, {kNeckR, 0.286});
  Append(&side, {0.0160, 0.2885});
  Append(&side, {0.0160, 0.2985});
  Append(&side, {0.0150, kHeight});
  return Revolve({{Part::kBottom, {{0.0, 0.0}, {kBodyR - kRound, 0.0}}},
                  {Part::kSide, side},
                  {Part::kTop, {{0.0150, kHeight}, {0.0, kHeight}}}},
                 layout);
}

// A plastic water bottle: two grip grooves, a short neck and a screw cap.
Shape TallBottleB(const TextureLayout& layout) {
  constexpr double kBodyR = 0.0375, kNeckR = 0.0135, kCapR = 0.0165, kHeight = 0.28;
  constexpr double kNeckTop = 0.252, kRound = 0.003;
  std::vector<Vector2d> side;
  AppendArc(&side, {kBodyR - kRound, kRound}, kRound, -0.5 * kPi, 0.0, 3);
  AppendGroove(&side, kBodyR, 0.080, 0.012, 0.0015, 4);
  AppendGroove(&side, kBodyR, 0.170, 0.012, 0.0015, 4);
  AppendShoulder(&side, {kBodyR, 0.200}, {kNeckR, 0.240}, 7);
  Append(&side, {kNeckR, kNeckTop});
  return Revolve({{Part::kBottom, {{0.0, 0.0}, {kBodyR - kRound, 0.0}}},
                  {Part::kSide, side},
                  {Part::kSide, {{kNeckR, kNeckTop}, {kCapR, kNeckTop}}},
                  {Part::kSide, {{kCapR, kNeckTop}, {kCapR, kHeight}}},
                  {Part::kTop, {{kCapR, kHeight}, {0.0, kHeight}}}},
                 layout);
}

// ---------------------------------------------------------------------------------------------
// Textures

struct Rgb {
  int r, g, b;
};

cv::Scalar Bgr(const Rgb& c) { return {double(c.b), double(c.g), double(c.r)}; }
Rgb Darker(const Rgb& c, double f) {
  return {int(std::lround(c.r * f)), int(std::lround(c.g * f)), int(std::lround(c.b * f))};
}
Rgb Lighter(const Rgb& c, double f) {
  return {int(std::lround(c.r + (255 - c.r) * f)), int(std::lround(c.g + (255 - c.g) * f)),
          int(std::lround(c.b + (255 - c.b) * f))};
}

// Print colours derived from the dominant one, so the dominant hue stays the largest cluster.
struct Palette {
  cv::Scalar base, dark, light, accent, ink;
};

Palette MakePalette(const Rgb& base, const Rgb& accent) {
  const double luma = 0.299 * base.r + 0.587 * base.g + 0.114 * base.b;
  Palette p;
  p.base = Bgr(base);
  p.dark = Bgr(Darker(base, 0.45));
  p.light = Bgr(Lighter(base, 0.55));
  p.accent = Bgr(accent);
  p.ink = luma > 140 ? Bgr(Darker(base, 0.25)) : Bgr(Lighter(base, 0.85));
  return p;
}

const cv::Scalar kWhite(250, 250, 250);
const cv::Scalar kBlack(20, 20, 20);

std::string BrandWord(Random& rng) {
  static const char* const kSyllables[] = {
      "KA", "RO", "MI", "ZEN", "TOR", "VEL", "LU", "NA", "PRI", "STO", "QUA", "BEL", "DOR",
      "FIN", "GRA", "LIX", "MO", "NY", "OS", "PE", "RI", "SA", "TU", "VO", "XI", "BRA", "KE"};
  constexpr int kCount = sizeof(kSyllables) / sizeof(kSyllables[0]);
  std::string word;
  for (int i = rng.Int(2, 3); i > 0; --i) word += kSyllables[rng.Int(0, kCount - 1)];
  return word;
}

// Lower-case filler words and numbers, like the small print on a label.
std::string SmallPrint(Random& rng, int words) {
  static const char* const kWords[] = {
      "net", "wt", "fresh", "natural", "since", "original", "recipe", "best", "before", "store",
      "cool", "dry", "place", "made", "with", "care", "quality", "classic", "extra", "light",
      "organic", "pure", "taste", "serve", "chilled", "mix", "daily", "value", "pack", "new"};
  constexpr int kCount = sizeof(kWords) / sizeof(kWords[0]);
  std::string text;
  for (int i = 0; i < words; ++i) {
    if (!text.empty()) text += ' ';
    if (rng.Chance(0.2)) {
      text += std::to_string(rng.Int(10, 999)) + (rng.Chance(0.5) ? "g" : "ml");
    } else {
      text += kWords[rng.Int(0, kCount - 1)];
    }
  }
  return text;
}

int RandomFont(Random& rng) {
  static const int kFonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX,
                               cv::FONT_HERSHEY_COMPLEX, cv::FONT_HERSHEY_TRIPLEX,
                               cv::FONT_HERSHEY_COMPLEX_SMALL};
  return kFonts[rng.Int(0, 4)] | (rng.Chance(0.25) ? cv::FONT_ITALIC : 0);
}

// `text` centred in `box`, as large as fits; with `outline`, drawn over a thicker outline first.
void DrawFittedText(cv::Mat& img, const std::string& text, const cv::Rect& box, int font,
                    const cv::Scalar& color, const cv::Scalar* outline = nullptr) {
  if (box.width < 4 || box.height < 4) return;
  int baseline = 0;
  const cv::Size unit = cv::getTextSize(text, font, 1.0, 1, &baseline);
  const double scale = std::min(box.width / double(unit.width),
                                box.height / double(unit.height + baseline));
  const int thickness = std::max(1, int(std::lround(scale * 1.4)));
  const cv::Size size = cv::getTextSize(text, font, scale, thickness, &baseline);
  const cv::Point origin(box.x + (box.width - size.width) / 2,
                         box.y + (box.height + size.height - baseline) / 2);
  if (outline != nullptr) {
    cv::putText(img, text, origin, font, scale, *outline, thickness + 2 + thickness / 2,
                cv::LINE_AA);
  }
  cv::putText(img, text, origin, font, scale, color, thickness, cv::LINE_AA);
}

cv::Rect SubRect(const cv::Rect& box, double x0, double y0, double x1, double y1) {
  return {box.x + int(std::lround(x0 * box.width)), box.y + int(std::lround(y0 * box.height)),
          int(std::lround((x1 - x0) * box.width)), int(std::lround((y1 - y0) * box.height))};
}

void DrawBarcode(cv::Mat& img, const cv::Rect& box, Random& rng) {
  cv::rectangle(img, box, kWhite, cv::FILLED);
  const int unit = std::max(2, box.width / 70);
  const int top = box.y + box.height / 10, bottom = box.y + box.height * 7 / 10;
  bool bar = true;
  for (int x = box.x + box.width / 10; x < box.x + box.width * 9 / 10;) {
    const int w = unit * rng.Int(1, 3);
    if (bar) cv::rectangle(img, {x, top}, {x + w - 1, bottom}, kBlack, cv::FILLED);
    x += w;
    bar = !bar;
  }
  std::string digits;
  for (int i = 0; i < 12; ++i) digits += char('0' + rng.Int(0, 9));
  DrawFittedText(img, digits, SubRect(box, 0.1, 0.72, 0.9, 0.97), cv::FONT_HERSHEY_SIMPLEX,
                 kBlack);
}

void DrawLogo(cv::Mat& img, const cv::Point& c, int r, const Palette& p, Random& rng) {
  const std::string letter(1, char('A' + rng.Int(0, 25)));
  const cv::Rect letter_box(c.x - r / 2, c.y - r / 2, r, r);
  switch (rng.Int(0, 2)) {
    case 0:
      cv::circle(img, c, r, p.accent, cv::FILLED, cv::LINE_AA);
      cv::circle(img, c, r, p.dark, std::max(2, r / 8), cv::LINE_AA);
      cv::circle(img, c, r * 2 / 3, p.base, std::max(1, r / 12), cv::LINE_AA);
      DrawFittedText(img, letter, letter_box, cv::FONT_HERSHEY_TRIPLEX, p.dark);
      break;
    case 1: {
      const int points = rng.Int(5, 8);
      std::vector<cv::Point> star;
      for (int k = 0; k < 2 * points; ++k) {
        const double a = kPi * k / points - 0.5 * kPi;
        const double radius = (k % 2 == 0) ? r : 0.45 * r;
        star.emplace_back(c.x + int(std::lround(radius * std::cos(a))),
                          c.y + int(std::lround(radius * std::sin(a))));
      }
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{star}, p.accent, cv::LINE_AA);
      cv::polylines(img, std::vector<std::vector<cv::Point>>{star}, true, p.dark,
                    std::max(2, r / 10), cv::LINE_AA);
      cv::circle(img, c, r / 4, p.light, cv::FILLED, cv::LINE_AA);
      break;
    }
    default: {
      const std::vector<cv::Point> diamond{{c.x, c.y - r}, {c.x + r, c.y}, {c.x, c.y + r},
                                           {c.x - r, c.y}};
      cv::fillConvexPoly(img, diamond, p.dark, cv::LINE_AA);
      const std::vector<cv::Point> inner{{c.x, c.y - r * 3 / 4}, {c.x + r * 3 / 4, c.y},
                                         {c.x, c.y + r * 3 / 4}, {c.x - r * 3 / 4, c.y}};
      cv::fillConvexPoly(img, inner, p.accent, cv::LINE_AA);
      DrawFittedText(img, letter, letter_box, cv::FONT_HERSHEY_DUPLEX, p.dark);
      break;
    }
  }
}

// Small dots, rings, tiles and strokes in shades of the base, a few in the accent colour.
void ScatterShapes(cv::Mat& img, const cv::Rect& box, const Palette& p, Random& rng, int count) {
  const int size = std::max(4, std::min(box.width, box.height) / 10);
  for (int i = 0; i < count; ++i) {
    const double pick = rng.Uniform(0.0, 1.0);
    const cv::Scalar& color = pick < 0.4 ? p.dark : pick < 0.8 ? p.light : p.accent;
    const cv::Point c(box.x + rng.Int(0, box.width - 1), box.y + rng.Int(0, box.height - 1));
    const int r = std::max(2, int(size * rng.Uniform(0.3, 1.0)));
    switch (rng.Int(0, 3)) {
      case 0:
        cv::circle(img, c, r, color, cv::FILLED, cv::LINE_AA);
        break;
      case 1:
        cv::circle(img, c, r, color, std::max(1, r / 4), cv::LINE_AA);
        break;
      case 2:
        cv::rectangle(img, {c.x - r, c.y - r / 2}, {c.x + r, c.y + r / 2}, color, cv::FILLED);
        break;
      default: {
        const cv::Point e(box.x + rng.Int(0, box.width - 1), box.y + rng.Int(0, box.height - 1));
        cv::line(img, c, e, color, rng.Int(1, 3), cv::LINE_AA);
        break;
      }
    }
  }
}

// The front of a package: brand, logo, tagline, small print and decoration.
void DrawMainPanel(cv::Mat& img, const cv::Rect& box, const Palette& p, bool label_paper,
                   Random& rng) {
  Palette print = p;
  if (label_paper) {
    cv::rectangle(img, box, p.accent, cv::FILLED);
    cv::rectangle(img, box, p.dark, std::max(2, box.width / 60));
    print.base = p.accent;
    print.ink = p.dark;
    print.accent = p.base;
  }
  ScatterShapes(img, SubRect(box, 0.05, 0.05, 0.95, 0.95), print, rng, 14);
  const bool logo_left = rng.Chance(0.5);
  const cv::Scalar& brand_color = rng.Chance(0.5) ? print.accent : print.ink;
  const int font = RandomFont(rng);
  DrawFittedText(img, BrandWord(rng), SubRect(box, 0.08, 0.06, 0.92, 0.32), font, brand_color,
                 &print.dark);
  const cv::Rect logo_area = logo_left ? SubRect(box, 0.05, 0.36, 0.45, 0.76)
                                       : SubRect(box, 0.55, 0.36, 0.95, 0.76);
  DrawLogo(img, {logo_area.x + logo_area.width / 2, logo_area.y + logo_area.height / 2},
           std::min(logo_area.width, logo_area.height) * 2 / 5, print, rng);
  const double text_x0 = logo_left ? 0.5 : 0.06, text_x1 = logo_left ? 0.94 : 0.5;
  for (int line = 0; line < 3; ++line) {
    const double y = 0.38 + 0.12 * line;
    DrawFittedText(img, SmallPrint(rng, rng.Int(1, 2)), SubRect(box, text_x0, y, text_x1, y + 0.09),
                   RandomFont(rng), line == 0 ? print.accent : print.ink);
  }
  const cv::Rect badge = SubRect(box, 0.15, 0.80, 0.85, 0.94);
  cv::rectangle(img, badge, print.dark, cv::FILLED);
  DrawFittedText(img, SmallPrint(rng, 3), SubRect(badge, 0.05, 0.1, 0.95, 0.9),
                 cv::FONT_HERSHEY_SIMPLEX, print.light);
}

// A side or back panel: a title, rows of small print with rules, optionally a barcode.
void DrawInfoPanel(cv::Mat& img, const cv::Rect& box, const Palette& p, bool barcode,
                   Random& rng) {
  DrawFittedText(img, BrandWord(rng), SubRect(box, 0.1, 0.03, 0.9, 0.14), RandomFont(rng), p.ink);
  const double rows_end = barcode ? 0.62 : 0.95;
  const int rows = std::max(3, int(box.height * (rows_end - 0.18) / std::max(14, box.width / 6)));
  const double row_h = (rows_end - 0.18) / rows;
  for (int i = 0; i < rows; ++i) {
    const double y = 0.18 + row_h * i;
    DrawFittedText(img, SmallPrint(rng, rng.Int(1, 2)),
                   SubRect(box, 0.06, y, 0.62, y + row_h * 0.8), cv::FONT_HERSHEY_SIMPLEX, p.ink);
    DrawFittedText(img, std::to_string(rng.Int(1, 99)) + (rng.Chance(0.5) ? "%" : "g"),
                   SubRect(box, 0.68, y, 0.94, y + row_h * 0.8), cv::FONT_HERSHEY_PLAIN, p.ink);
    const cv::Rect rule = SubRect(box, 0.05, y + row_h * 0.9, 0.95, y + row_h * 0.9);
    cv::line(img, {rule.x, rule.y}, {rule.x + rule.width, rule.y}, p.dark, 1, cv::LINE_AA);
  }
  if (barcode) DrawBarcode(img, SubRect(box, 0.12, 0.66, 0.88, 0.94), rng);
}

enum class Look { kPackaged, kPorcelain };

struct ObjectSpec {
  std::string name;
  std::uint32_t seed;
  Shape (*build)(const TextureLayout&);
  Rgb base;    // the dominant colour a colour recognizer clusters on
  Rgb accent;  // the one secondary print colour
  Look look = Look::kPackaged;
  double label_z0_m = 0, label_z1_m = 0;  // where the side's print sits
  int cap_rows = 64;                       // texture rows given to the caps
  bool label_paper = false;  // the label is a sheet of accent colour (glass bottles)
  bool open_top = false;     // the top region shows a plain interior
  double ridged_z0_m = 0, ridged_z1_m = 0;  // a ridged lid band, when z1 > z0
};

// The unrolled side at kSupersample x the texture's width, rows proportional to height.
struct Canvas {
  cv::Mat img;
  double px_per_m;
  int Row(double z_m, double height_m) const {
    return int(std::lround((height_m - z_m) * px_per_m));
  }
};

Canvas NewSideCanvas(const Shape& shape, const cv::Scalar& fill) {
  Canvas canvas;
  canvas.px_per_m = kSupersample * kTextureWidth / shape.side_length_m;
  const int rows = std::max(8, int(std::lround(shape.height_m * canvas.px_per_m)));
  canvas.img = cv::Mat(rows, kSupersample * kTextureWidth, CV_8UC3, fill);
  return canvas;
}

cv::Mat PaintPackagedSide(const ObjectSpec& spec, const Shape& shape, const Palette& p,
                          Random& rng) {
  Canvas canvas = NewSideCanvas(shape, p.base);
  cv::Mat& img = canvas.img;
  const int w = img.cols;
  const int y0 = canvas.Row(spec.label_z1_m, shape.height_m);
  const int y1 = canvas.Row(spec.label_z0_m, shape.height_m);
  // Trim lines just outside the print.
  const int trim = std::max(2, (y1 - y0) / 60);
  cv::rectangle(img, {0, y0 - 3 * trim}, {w - 1, y0 - 2 * trim}, p.dark, cv::FILLED);
  cv::rectangle(img, {0, y1 + 2 * trim}, {w - 1, y1 + 3 * trim}, p.dark, cv::FILLED);
  if (spec.ridged_z1_m > spec.ridged_z0_m) {
    const int r0 = canvas.Row(spec.ridged_z1_m, shape.height_m);
    const int r1 = canvas.Row(spec.ridged_z0_m, shape.height_m);
    cv::rectangle(img, {0, r0}, {w - 1, r1}, p.dark, cv::FILLED);
    for (int x = 0; x < w; x += 8) cv::line(img, {x, r0}, {x, r1}, p.base, 2, cv::LINE_AA);
  }
  double widest = 0;
  for (const auto& [u0, u1] : shape.panels) widest = std::max(widest, u1 - u0);
  for (std::size_t k = 0; k < shape.panels.size(); ++k) {
    const auto [u0, u1] = shape.panels[k];
    const int x0 = int(std::lround(u0 * w)), x1 = int(std::lround(u1 * w));
    const int margin = std::max(4, (x1 - x0) / 16);
    const cv::Rect box(x0 + margin, y0, x1 - x0 - 2 * margin, y1 - y0);
    if (k == 1) {
      DrawInfoPanel(img, box, p, true, rng);
    } else if (u1 - u0 > 0.8 * widest) {
      DrawMainPanel(img, box, p, spec.label_paper, rng);
    } else {
      DrawInfoPanel(img, box, p, false, rng);
    }
  }
  return img;
}

// Blue-on-cream porcelain: rim bands, a zigzag and a ring of flowers.
cv::Mat PaintPorcelainSide(const Shape& shape, const Palette& p, Random& rng) {
  Canvas canvas = NewSideCanvas(shape, p.base);
  cv::Mat& img = canvas.img;
  const int w = img.cols, h = img.rows;
  cv::rectangle(img, {0, 0}, {w - 1, h / 12}, p.accent, cv::FILLED);
  cv::rectangle(img, {0, h / 7}, {w - 1, h / 7 + 2}, p.accent, cv::FILLED);
  cv::rectangle(img, {0, h - h / 10}, {w - 1, h - h / 10 + 2}, p.accent, cv::FILLED);
  const int teeth = 36;
  for (int k = 0; k < teeth; ++k) {
    const int x = k * w / teeth, step = w / teeth;
    const std::vector<cv::Point> tooth{
        {x, h / 7 + 3}, {x + step / 2, h / 4}, {x + step, h / 7 + 3}};
    cv::fillConvexPoly(img, tooth, p.accent, cv::LINE_AA);
  }
  const int flowers = 8;
  for (int k = 0; k < flowers; ++k) {
    const cv::Point c((2 * k + 1) * w / (2 * flowers), h * 55 / 100 + rng.Int(-h / 20, h / 20));
    const int r = h / 7;
    const int petals = rng.Int(5, 7);
    for (int i = 0; i < petals; ++i) {
      const double a = 2 * kPi * i / petals + rng.Uniform(0.0, 1.0);
      cv::circle(img, {c.x + int(0.6 * r * std::cos(a)), c.y + int(0.6 * r * std::sin(a))}, r / 3,
                 p.accent, cv::FILLED, cv::LINE_AA);
    }
    cv::circle(img, c, r / 5, p.base, cv::FILLED, cv::LINE_AA);
    cv::circle(img, c, r / 9, p.accent, cv::FILLED, cv::LINE_AA);
    const cv::Point leaf(c.x + w / (2 * flowers), c.y + rng.Int(-r / 2, r / 2));
    cv::ellipse(img, leaf, {r / 2, r / 5}, rng.Uniform(-40.0, 40.0), 0, 360, p.accent, 2,
                cv::LINE_AA);
    cv::line(img, {leaf.x - r / 2, leaf.y}, {leaf.x + r / 2, leaf.y}, p.accent, 1, cv::LINE_AA);
    for (int i = 0; i < 3; ++i) {
      cv::circle(img, {leaf.x + rng.Int(-r, r), leaf.y + rng.Int(-r, r)}, rng.Int(2, 5), p.accent,
                 cv::FILLED, cv::LINE_AA);
    }
  }
  return img;
}

// A cap canvas covering the cap's xy extent, row 0 at the region's top edge.
cv::Mat NewCapCanvas(const Extent& e, const cv::Scalar& fill) {
  const int cols = kSupersample * kTextureWidth / 2;
  const int rows = std::max(8, int(std::lround(cols * (e.y_max - e.y_min) / (e.x_max - e.x_min))));
  return cv::Mat(rows, cols, CV_8UC3, fill);
}

cv::Mat PaintPackagedCap(const Shape& shape, bool top, const Palette& p, bool plain_interior,
                         Random& rng) {
  cv::Mat img = NewCapCanvas(top ? shape.top : shape.bottom, p.base);
  const int w = img.cols, h = img.rows;
  const cv::Point c(w / 2, h / 2);
  const int r = std::min(w, h) / 2;
  if (plain_interior) {
    cv::circle(img, c, r, p.light, std::max(2, r / 12), cv::LINE_AA);
    return img;
  }
  if (shape.round_caps) {
    cv::circle(img, c, r * 9 / 10, p.dark, std::max(2, r / 25), cv::LINE_AA);
    cv::circle(img, c, r * 7 / 10, p.light, std::max(2, r / 30), cv::LINE_AA);
    DrawLogo(img, c, r / 4, p, rng);
    DrawFittedText(img, BrandWord(rng), {c.x - r / 2, c.y + r / 3, r, r / 5},
                   cv::FONT_HERSHEY_SIMPLEX, p.ink);
    std::string lot = "L";
    lot += std::to_string(rng.Int(1000, 9999));
    DrawFittedText(img, lot, {c.x - r / 3, c.y - r / 2, 2 * r / 3, r / 7}, cv::FONT_HERSHEY_PLAIN,
                   p.ink);
  } else {
    const cv::Rect all(0, 0, w, h);
    cv::line(img, {0, h / 2}, {w - 1, h / 2}, p.dark, std::max(2, h / 40), cv::LINE_AA);
    DrawFittedText(img, BrandWord(rng), SubRect(all, 0.15, 0.08, 0.85, 0.42), RandomFont(rng),
                   p.ink, &p.dark);
    DrawFittedText(img, SmallPrint(rng, 3), SubRect(all, 0.1, 0.58, 0.9, 0.75),
                   cv::FONT_HERSHEY_SIMPLEX, p.ink);
    ScatterShapes(img, SubRect(all, 0.05, 0.78, 0.95, 0.95), p, rng, 8);
  }
  return img;
}

// The bowl's inside seen from above: rim band, rings, a ring of flowers and a medallion.
cv::Mat PaintPorcelainInterior(const Shape& shape, const Palette& p, Random& rng) {
  cv::Mat img = NewCapCanvas(shape.top, p.base);
  const cv::Point c(img.cols / 2, img.rows / 2);
  const int r = std::min(img.cols, img.rows) / 2;
  cv::circle(img, c, r, p.accent, r / 10, cv::LINE_AA);
  cv::circle(img, c, r * 82 / 100, p.accent, 3, cv::LINE_AA);
  cv::circle(img, c, r * 78 / 100, p.accent, 1, cv::LINE_AA);
  const int flowers = 10;
  for (int k = 0; k < flowers; ++k) {
    const double a = 2 * kPi * k / flowers;
    const cv::Point f(c.x + int(0.6 * r * std::cos(a)), c.y + int(0.6 * r * std::sin(a)));
    for (int i = 0; i < 5; ++i) {
      const double b = a + 2 * kPi * i / 5;
      cv::circle(img, {f.x + int(0.06 * r * std::cos(b)), f.y + int(0.06 * r * std::sin(b))},
                 r / 22, p.accent, cv::FILLED, cv::LINE_AA);
    }
    const double d = a + kPi / flowers;
    cv::ellipse(img, {c.x + int(0.6 * r * std::cos(d)), c.y + int(0.6 * r * std::sin(d))},
                {r / 14, r / 30}, d * 180 / kPi + rng.Uniform(-30.0, 30.0), 0, 360, p.accent, 2,
                cv::LINE_AA);
  }
  cv::circle(img, c, r / 4, p.accent, 2, cv::LINE_AA);
  const int points = 8;
  std::vector<cv::Point> star;
  for (int k = 0; k < 2 * points; ++k) {
    const double a = kPi * k / points;
    const double radius = (k % 2 == 0) ? 0.2 * r : 0.09 * r;
    star.emplace_back(c.x + int(radius * std::cos(a)), c.y + int(radius * std::sin(a)));
  }
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{star}, p.accent, cv::LINE_AA);
  return img;
}

cv::Mat PaintTexture(const ObjectSpec& spec, const Shape& shape, const TextureLayout& layout) {
  Random rng(spec.seed);
  const Palette p = MakePalette(spec.base, spec.accent);
  cv::Mat texture(kTextureHeight, kTextureWidth, CV_8UC3, p.base);
  const bool porcelain = spec.look == Look::kPorcelain;
  const cv::Mat side = porcelain ? PaintPorcelainSide(shape, p, rng)
                                 : PaintPackagedSide(spec, shape, p, rng);
  const cv::Mat bottom = PaintPackagedCap(shape, false, p, false, rng);
  const cv::Mat top = porcelain ? PaintPorcelainInterior(shape, p, rng)
                                : PaintPackagedCap(shape, true, p, spec.open_top, rng);
  for (const auto& [art, region] : {std::pair{&side, layout.side},
                                    std::pair{&bottom, layout.bottom},
                                    std::pair{&top, layout.top}}) {
    cv::Mat target = texture(region.Rect());
    cv::resize(*art, target, target.size(), 0, 0, cv::INTER_AREA);
  }
  return texture;
}

// ---------------------------------------------------------------------------------------------
// Output

// Rounded to the printed precision, without "-0.00000".
double Clean(double x) {
  const double r = std::round(x * 1e5) / 1e5;
  return r == 0.0 ? 0.0 : r;
}

class File {
 public:
  explicit File(const fs::path& path) : path_(path), f_(std::fopen(path.c_str(), "wb")) {
    if (f_ == nullptr) throw cogrec::InputError(path.string() + ": cannot open for writing");
  }
  ~File() {
    if (f_ != nullptr) std::fclose(f_);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  void Print(const std::string& text) { std::fputs(text.c_str(), f_); }
  void Close() {
    const bool failed = std::ferror(f_) != 0;
    if (std::fclose(f_) != 0 || failed) {
      f_ = nullptr;
      throw cogrec::InputError(path_.string() + ": write failed");
    }
    f_ = nullptr;
  }

 private:
  fs::path path_;
  std::FILE* f_;
};

std::string Format(const char* format, double a, double b, double c = 0.0) {
  char line[96];
  std::snprintf(line, sizeof(line), format, Clean(a), Clean(b), Clean(c));
  return line;
}

// Index of `line` in an OBJ attribute list, adding it on first use (identical lines are shared).
int Intern(const std::string& line, std::map<std::string, int>* index,
           std::vector<const std::string*>* order) {
  const auto [it, added] = index->emplace(line, int(order->size()) + 1);
  if (added) order->push_back(&it->first);
  return it->second;
}

std::string GeneratedHeader(const ObjectSpec& spec) {
  return "# " + spec.name + ": generated by cogrec_make_models (models/generator), do not edit\n";
}

void WriteObj(const fs::path& path, const ObjectSpec& spec, const Shape& shape) {
  std::map<std::string, int> v_index, vt_index, vn_index;
  std::vector<const std::string*> v_order, vt_order, vn_order;
  std::vector<std::array<int, 3>> corners;  // v, vt, vn per vertex
  for (const Vertex& v : shape.vertices) {
    corners.push_back({Intern(Format("v %.5f %.5f %.5f\n", v.p.x(), v.p.y(), v.p.z()), &v_index,
                              &v_order),
                       Intern(Format("vt %.5f %.5f\n", v.uv.x(), v.uv.y()), &vt_index, &vt_order),
                       Intern(Format("vn %.5f %.5f %.5f\n", v.n.x(), v.n.y(), v.n.z()), &vn_index,
                              &vn_order)});
  }
  File out(path);
  out.Print(GeneratedHeader(spec));
  out.Print("# metres, z up, base at z = 0, counter-clockwise faces, " +
            std::to_string(shape.triangles.size()) + " triangles\n");
  out.Print("mtllib " + spec.name + ".mtl\n");
  out.Print("o " + spec.name + "\n");
  for (const auto* lines : {&v_order, &vt_order, &vn_order}) {
    for (const std::string* line : *lines) out.Print(*line);
  }
  out.Print("usemtl " + spec.name + "\n");
  char face[128];
  for (const auto& t : shape.triangles) {
    const auto& a = corners[t[0]];
    const auto& b = corners[t[1]];
    const auto& c = corners[t[2]];
    std::snprintf(face, sizeof(face), "f %d/%d/%d %d/%d/%d %d/%d/%d\n", a[0], a[1], a[2], b[0],
                  b[1], b[2], c[0], c[1], c[2]);
    out.Print(face);
  }
  out.Close();
}

void WriteMtl(const fs::path& path, const ObjectSpec& spec) {
  File out(path);
  out.Print(GeneratedHeader(spec));
  out.Print("newmtl " + spec.name + "\n");
  out.Print("Ka 0.00000 0.00000 0.00000\n");
  // White, so that viewers which multiply Kd by the texture show the texture as it is.
  out.Print("Kd 1.00000 1.00000 1.00000\n");
  out.Print("Ks 0.10000 0.10000 0.10000\n");
  out.Print("Ns 20.00000\n");
  out.Print("illum 2\n");
  out.Print("map_Kd " + spec.name + ".png\n");
  out.Close();
}

void WriteObject(const ObjectSpec& spec, const fs::path& out_dir) {
  const TextureLayout layout = MakeLayout(spec.cap_rows);
  const Shape shape = spec.build(layout);
  COGREC_CHECK(!shape.triangles.empty() && int(shape.triangles.size()) <= kMaxTriangles,
               spec.name + ": " + std::to_string(shape.triangles.size()) +
                   " triangles, outside (0, " + std::to_string(kMaxTriangles) + "]");
  const cv::Mat texture = PaintTexture(spec, shape, layout);

  const fs::path dir = out_dir / spec.name;
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw cogrec::InputError(dir.string() + ": cannot create folder: " + error.message());
  WriteObj(dir / (spec.name + ".obj"), spec, shape);
  WriteMtl(dir / (spec.name + ".mtl"), spec);
  const fs::path png = dir / (spec.name + ".png");
  if (!cv::imwrite(png.string(), texture, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
    throw cogrec::InputError(png.string() + ": cannot write PNG");
  }

  Vector3d lo = Vector3d::Constant(1e9), hi = Vector3d::Constant(-1e9);
  for (const Vertex& v : shape.vertices) {
    lo = lo.cwiseMin(v.p);
    hi = hi.cwiseMax(v.p);
  }
  const Vector3d size = hi - lo;
  std::printf("%-14s %5zu triangles  %.4f x %.4f x %.4f m\n", spec.name.c_str(),
              shape.triangles.size(), size.x(), size.y(), size.z());
}

// Seven targets and four occluders; sizes are in the shape functions above.
std::vector<ObjectSpec> Objects() {
  std::vector<ObjectSpec> objects;
  ObjectSpec cup{"yellow_cup", 1001, YellowCup, {236, 196, 24}, {30, 60, 150}};
  cup.label_z0_m = 0.012;
  cup.label_z1_m = 0.084;
  cup.open_top = true;
  objects.push_back(cup);

  ObjectSpec can{"red_can", 1002, RedCan, {200, 22, 30}, {245, 245, 245}};
  can.label_z0_m = 0.010;
  can.label_z1_m = 0.112;
  objects.push_back(can);

  ObjectSpec bottle{"green_bottle", 1003, GreenBottle, {28, 140, 58}, {240, 236, 220}};
  bottle.label_z0_m = 0.016;
  bottle.label_z1_m = 0.118;
  objects.push_back(bottle);

  ObjectSpec box{"blue_box", 1004, BlueBox, {28, 68, 190}, {215, 30, 40}};
  box.label_z0_m = 0.006;
  box.label_z1_m = 0.134;
  objects.push_back(box);

  ObjectSpec bowl{"white_bowl", 1005, WhiteBowl, {244, 238, 222}, {36, 80, 168}};
  bowl.look = Look::kPorcelain;
  bowl.cap_rows = 128;
  objects.push_back(bowl);

  ObjectSpec jar{"orange_jar", 1006, OrangeJar, {242, 118, 18}, {20, 96, 44}};
  jar.label_z0_m = 0.010;
  jar.label_z1_m = 0.058;
  jar.ridged_z0_m = 0.067;
  jar.ridged_z1_m = 0.080;
  objects.push_back(jar);

  ObjectSpec prism{"purple_prism", 1007, PurplePrism, {118, 38, 150}, {245, 245, 245}};
  prism.label_z0_m = 0.006;
  prism.label_z1_m = 0.104;
  objects.push_back(prism);

  ObjectSpec cereal_a{"cereal_box_a", 2001, CerealBoxA, {198, 30, 34}, {250, 208, 30}};
  cereal_a.label_z0_m = 0.008;
  cereal_a.label_z1_m = 0.272;
  objects.push_back(cereal_a);

  ObjectSpec cereal_b{"cereal_box_b", 2002, CerealBoxB, {40, 138, 60}, {248, 248, 244}};
  cereal_b.label_z0_m = 0.008;
  cereal_b.label_z1_m = 0.312;
  objects.push_back(cereal_b);

  ObjectSpec brown{"tall_bottle_a", 2003, TallBottleA, {108, 58, 24}, {228, 212, 168}};
  brown.label_z0_m = 0.060;
  brown.label_z1_m = 0.160;
  brown.label_paper = true;
  objects.push_back(brown);

  ObjectSpec water{"tall_bottle_b", 2004, TallBottleB, {138, 198, 234}, {20, 50, 130}};
  water.label_z0_m = 0.095;
  water.label_z1_m = 0.160;
  objects.push_back(water);
  return objects;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string arg = argc > 1 ? argv[1] : "";
  if (argc > 2 || arg == "-h" || arg == "--help") {
    std::fprintf(stderr, "usage: cogrec_make_models [output_dir]   (default: %s)\n",
                 COGREC_MODELS_DIR);
    return argc > 2 ? 2 : 0;
  }
  try {
    const fs::path out_dir = argc == 2 ? fs::path(arg) : fs::path(COGREC_MODELS_DIR);
    for (const ObjectSpec& spec : Objects()) WriteObject(spec, out_dir);
  } catch (const cogrec::InputError& e) {
    std::fprintf(stderr, "cogrec_make_models: %s\n", e.what());
    return 1;
  }
  return 0;
}
