// SPDX-License-Identifier: Apache-2.0
#include "corner_generator.hpp"

#include <mpar/bim_model/mesh_loader.hpp>

#include "strict_yaml.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace mpar::bim::corner {
namespace {

// ---- the scene subset the BIM model describes (defaults as in sim_rig's scene schema) ----

struct Plane {
  std::string name;
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d y_axis = Eigen::Vector3d::UnitY();
  Eigen::Vector2d size_m{1.0, 1.0};
  Eigen::Vector3d albedo_rgb{0.85, 0.85, 0.85};
  int decal_layer = 0;
  cv::Rect region;  // texels of the atlas
};

struct Box {
  std::string name;
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_rpy_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m{0.1, 0.1, 0.1};
  Eigen::Vector3d albedo_rgb{0.7, 0.7, 0.7};
};

struct Cylinder {
  std::string name;
  Eigen::Vector3d base_centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double radius_m = 0.05;
  double height_m = 0.2;
  Eigen::Vector3d albedo_rgb{0.7, 0.7, 0.7};
  int segments = 96;  // sim_rig's default: the facets its renderer (and so the depth camera) sees
};

struct KeepOut {  // a tag and its quiet zone: projected light there would blind the detector
  Eigen::Vector3d centre_m, x_axis, y_axis;
  double half_m = 0.0;
};

struct Scene {
  std::vector<Plane> planes;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<KeepOut> keep_out;
};

Scene read_scene(const std::string& file) {
  yaml::Problems problems(file);
  const auto root_node = yaml::load_root_map(file, problems);
  problems.throw_if_any("scene file");
  yaml::Map root(*root_node, "", &problems);
  std::string name;
  root.text("name", name, true);
  Scene s;
  for (yaml::Map& r : root.map_list("planes", false)) {
    Plane p;
    r.text("name", p.name, true);
    r.vec3("centre_m", p.centre_m, true);
    r.vec3("x_axis", p.x_axis, false);
    r.vec3("y_axis", p.y_axis, false);
    r.vec2("size_m", p.size_m, true);
    r.vec3("albedo_rgb", p.albedo_rgb, false);
    r.integer("decal_layer", p.decal_layer, false);
    r.reject_unknown();
    if (p.decal_layer == 0) s.planes.push_back(p);  // decals (posters) lie on a host plane
  }
  for (yaml::Map& r : root.map_list("boxes", false)) {
    Box b;
    r.text("name", b.name, true);
    r.vec3("centre_m", b.centre_m, true);
    r.vec3("rotation_rpy_deg", b.rotation_rpy_deg, false);
    r.vec3("size_m", b.size_m, true);
    r.vec3("albedo_rgb", b.albedo_rgb, false);
    r.reject_unknown();
    s.boxes.push_back(b);
  }
  for (yaml::Map& r : root.map_list("cylinders", false)) {
    Cylinder c;
    r.text("name", c.name, true);
    r.vec3("base_centre_m", c.base_centre_m, true);
    r.vec3("axis", c.axis, false);
    r.number("radius_m", c.radius_m, true);
    r.number("height_m", c.height_m, true);
    r.vec3("albedo_rgb", c.albedo_rgb, false);
    r.integer("segments", c.segments, false);
    r.reject_unknown();
    if (c.segments < 8 || c.segments > 1024) problems.add(r.key_path("segments"), "must be in [8, 1024]");
    s.cylinders.push_back(c);
  }
  if (auto t = root.map("tags", false)) {
    std::string family;
    double size_m = 0.08;
    int unused = 0;
    t->text("family", family, true);
    t->number("size_m", size_m, true);
    t->integer("px_per_cell", unused, false);
    t->integer("decal_layer", unused, false);
    for (yaml::Map& r : t->map_list("items", true)) {
      KeepOut k;
      k.x_axis = Eigen::Vector3d::UnitX();
      k.y_axis = Eigen::Vector3d::UnitY();
      double item_size_m = size_m;
      r.integer("id", unused, true);
      r.vec3("centre_m", k.centre_m, true);
      r.vec3("x_axis", k.x_axis, false);
      r.vec3("y_axis", k.y_axis, false);
      r.number("size_m", item_size_m, false);
      r.reject_unknown();
      k.half_m = 0.75 * item_size_m;  // quiet zone of every supported family is < 1.5 × tag size
      s.keep_out.push_back(k);
    }
    t->reject_unknown();
  }
  root.reject_unknown();  // meshes / checkerboards: not part of this generator's scene
  if (s.planes.empty()) problems.add("planes", "the corner generator needs the scene's planes");
  problems.throw_if_any("scene file");
  return s;
}

// ---- the plan: features in world ----

struct Feature {
  std::string name;
  std::vector<Eigen::Vector3d> points_m;  // 1 = a point (drill), ≥ 2 = a polyline
  std::string surface;                    // "" when it crosses planes
  Eigen::Vector3d colour_rgb;
  int thickness_mm = 5;
};

const Eigen::Vector3d kGreen{0.0, 1.0, 0.0}, kRed{1.0, 0.0, 0.0}, kOrange{1.0, 0.55, 0.0}, kCyan{0.0, 0.9, 1.0};

void add_grid(std::vector<Feature>& out, const std::string& plane, const Eigen::Vector3d& origin,
              const Eigen::Vector3d& a, int na, const Eigen::Vector3d& b, int nb) {
  // Lines through origin + i·a (i = 0..na) along b·nb, and through origin + j·b along a·na.
  for (int i = 0; i <= na; ++i) {
    const Eigen::Vector3d p = origin + i * a;
    out.push_back({"grid_" + plane + "_a" + std::to_string(i), {p, p + nb * b}, plane, kGreen, 5});
  }
  for (int j = 0; j <= nb; ++j) {
    const Eigen::Vector3d p = origin + j * b;
    out.push_back({"grid_" + plane + "_b" + std::to_string(j), {p, p + na * a}, plane, kGreen, 5});
  }
}

// The corner's plan (world: origin in the floor corner, x along wall_a, y along wall_b, z up):
// a grid of 0.1 m cells on each plane clear of the tag and of the objects standing in front,
// four drill points per plane, a chalk layout line 0.1 m off both walls, and two pipe runs that
// cross plane edges (the piece-wise planar case of the paper's experiment 2).
std::vector<Feature> corner_plan() {
  std::vector<Feature> f;
  const Eigen::Vector3d X = 0.1 * Eigen::Vector3d::UnitX(), Y = 0.1 * Eigen::Vector3d::UnitY(),
                        Z = 0.1 * Eigen::Vector3d::UnitZ();
  add_grid(f, "wall_a", {0.85, 0.0, 0.35}, X, 5, Z, 6);
  add_grid(f, "wall_b", {0.0, 0.85, 0.35}, Y, 5, Z, 6);
  add_grid(f, "floor", {1.0, 1.0, 0.0}, X, 4, Y, 4);
  const std::vector<std::pair<std::string, std::vector<Eigen::Vector3d>>> drills = {
      {"wall_a", {{1.05, 0.0, 0.45}, {1.25, 0.0, 0.85}, {0.25, 0.0, 0.95}, {0.3, 0.0, 0.5}}},
      {"wall_b", {{0.0, 1.05, 0.45}, {0.0, 1.25, 0.85}, {0.0, 0.25, 0.95}, {0.0, 0.4, 0.5}}},
      // Floor points where the short-throw projector reaches from the sweep (it throws upward).
      {"floor", {{0.6, 0.15, 0.0}, {0.15, 0.65, 0.0}, {0.62, 0.6, 0.0}, {1.0, 0.15, 0.0}}}};
  for (const auto& [plane, points] : drills) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      f.push_back({"drill_" + plane + "_" + std::to_string(i + 1), {points[i]}, plane, kRed, 3});
    }
  }
  f.push_back({"layout_floor_offset", {{1.45, 0.1, 0.0}, {0.1, 0.1, 0.0}, {0.1, 1.45, 0.0}}, "floor", kCyan, 6});
  f.push_back({"pipe_wall_corner", {{1.45, 0.0, 1.1}, {0.0, 0.0, 1.1}, {0.0, 1.45, 1.1}}, "", kOrange, 20});
  f.push_back(
      {"pipe_riser_floor", {{0.0, 0.7, 1.1}, {0.0, 0.7, 0.0}, {0.7, 0.7, 0.0}, {0.7, 1.45, 0.0}}, "", kOrange, 20});
  return f;
}

// ---- plane geometry ----

Eigen::Vector3d corner_of(const Plane& p, double a, double b) {  // a, b ∈ [0, 1] from bottom-left
  return p.centre_m + (a - 0.5) * p.size_m.x() * p.x_axis + (b - 0.5) * p.size_m.y() * p.y_axis;
}

bool on_plane(const Plane& p, const Eigen::Vector3d& q) {
  const Eigen::Vector3d d = q - p.centre_m;
  const Eigen::Vector3d n = p.x_axis.cross(p.y_axis);
  return std::abs(d.dot(n)) < 1e-9 && std::abs(d.dot(p.x_axis)) <= 0.5 * p.size_m.x() + 1e-9 &&
         std::abs(d.dot(p.y_axis)) <= 0.5 * p.size_m.y() + 1e-9;
}

const Plane* plane_holding(const std::vector<Plane>& planes, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           const std::string& preferred) {
  for (const Plane& p : planes) {
    if ((preferred.empty() || p.name == preferred) && on_plane(p, a) && on_plane(p, b)) return &p;
  }
  return nullptr;
}

// Continuous texel coordinates (OpenCV pixel-centre convention) inside the plane's region.
cv::Point2d texel_of(const Plane& p, const Eigen::Vector3d& q) {
  const Eigen::Vector3d d = q - p.centre_m;
  const double right_m = d.dot(p.x_axis) + 0.5 * p.size_m.x();
  const double down_m = 0.5 * p.size_m.y() - d.dot(p.y_axis);
  return {right_m * p.region.width / p.size_m.x() - 0.5, down_m * p.region.height / p.size_m.y() - 0.5};
}

double segment_keep_out_distance(const KeepOut& k, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  double best = 1e9;
  for (int i = 0; i <= 100; ++i) {
    const Eigen::Vector3d q = a + (i / 100.0) * (b - a) - k.centre_m;
    const double n = k.x_axis.cross(k.y_axis).dot(q);
    const double u = std::max(0.0, std::abs(q.dot(k.x_axis)) - k.half_m);
    const double v = std::max(0.0, std::abs(q.dot(k.y_axis)) - k.half_m);
    best = std::min(best, std::sqrt(u * u + v * v + n * n));
  }
  return best;
}

// ---- drawing ----

constexpr int kShift = 4;  // sub-texel line positions
cv::Point fixed(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * (1 << kShift))), static_cast<int>(std::lround(p.y * (1 << kShift)))};
}

cv::Scalar bgr(const Eigen::Vector3d& rgb) { return {255.0 * rgb.z(), 255.0 * rgb.y(), 255.0 * rgb.x()}; }

void draw(const std::vector<Plane>& planes, const Feature& f, double px_per_m, cv::Mat& atlas) {
  const int width_px = std::max(1, static_cast<int>(std::lround(f.thickness_mm * 1e-3 * px_per_m)));
  if (f.points_m.size() == 1) {
    const Plane& p = *plane_holding(planes, f.points_m[0], f.points_m[0], f.surface);
    cv::Mat roi = atlas(p.region);
    const cv::Point2d c = texel_of(p, f.points_m[0]);
    const double arm = 0.03 * px_per_m;
    cv::line(roi, fixed(c + cv::Point2d(-arm, 0)), fixed(c + cv::Point2d(arm, 0)), bgr(f.colour_rgb), width_px,
             cv::LINE_AA, kShift);
    cv::line(roi, fixed(c + cv::Point2d(0, -arm)), fixed(c + cv::Point2d(0, arm)), bgr(f.colour_rgb), width_px,
             cv::LINE_AA, kShift);
    cv::circle(roi, fixed(c), static_cast<int>(std::lround(0.6 * arm * (1 << kShift))), bgr(f.colour_rgb), width_px,
               cv::LINE_AA, kShift);
    return;
  }
  for (std::size_t s = 0; s + 1 < f.points_m.size(); ++s) {
    const Plane& p = *plane_holding(planes, f.points_m[s], f.points_m[s + 1], f.surface);
    cv::Mat roi = atlas(p.region);
    cv::line(roi, fixed(texel_of(p, f.points_m[s])), fixed(texel_of(p, f.points_m[s + 1])), bgr(f.colour_rgb), width_px,
             cv::LINE_AA, kShift);
  }
}

// ---- text output ----

std::string num(double v) {
  if (std::abs(v) < 5e-13) v = 0.0;  // no "-0" or 1e-17 noise in files people read
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

std::string vec(const Eigen::Vector3d& v) { return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]"; }

class ObjWriter {
 public:
  void object(const std::string& name, const std::string& material) {
    obj_ << "\no " << name << "\nusemtl " << material << "\n";
  }
  std::size_t vertex(const Eigen::Vector3d& p) {
    obj_ << "v " << num(p.x()) << " " << num(p.y()) << " " << num(p.z()) << "\n";
    return ++vertices_;
  }
  std::size_t uv(double s, double v) {
    obj_ << "vt " << num(s) << " " << num(v) << "\n";
    return ++uvs_;
  }
  void face(std::size_t a, std::size_t b, std::size_t c) { obj_ << "f " << a << " " << b << " " << c << "\n"; }
  void face_uv(const std::size_t (&v)[3], const std::size_t (&t)[3]) {
    obj_ << "f " << v[0] << "/" << t[0] << " " << v[1] << "/" << t[1] << " " << v[2] << "/" << t[2] << "\n";
  }
  std::ostringstream& stream() { return obj_; }

 private:
  std::ostringstream obj_;
  std::size_t vertices_ = 0, uvs_ = 0;
};

void write_plane(ObjWriter& w, const Plane& p, const cv::Size& atlas) {
  // Front = x_axis × y_axis: bottom-left, bottom-right, top-right, top-left is counter-clockwise.
  const double ab[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::size_t v[4], t[4];
  for (int k = 0; k < 4; ++k) {
    v[k] = w.vertex(corner_of(p, ab[k][0], ab[k][1]));
    const double s = (p.region.x + ab[k][0] * p.region.width) / atlas.width;
    const double t_down = (p.region.y + (1.0 - ab[k][1]) * p.region.height) / atlas.height;
    t[k] = w.uv(s, 1.0 - t_down);  // OBJ's v grows upwards
  }
  w.face_uv({v[0], v[1], v[2]}, {t[0], t[1], t[2]});
  w.face_uv({v[0], v[2], v[3]}, {t[0], t[2], t[3]});
}

void write_box(ObjWriter& w, const Box& b) {
  const Eigen::Matrix3d R = rotation_from_rpy_deg(b.rotation_rpy_deg);
  for (int axis = 0; axis < 3; ++axis) {
    for (double side : {-1.0, 1.0}) {
      const Eigen::Vector3d n = side * R.col(axis);
      Eigen::Vector3d u = R.col((axis + 1) % 3) * (0.5 * b.size_m((axis + 1) % 3));
      Eigen::Vector3d v = R.col((axis + 2) % 3) * (0.5 * b.size_m((axis + 2) % 3));
      if (u.cross(v).dot(n) < 0.0) std::swap(u, v);  // outward front face
      const Eigen::Vector3d c = b.centre_m + 0.5 * b.size_m(axis) * n;
      const std::size_t q0 = w.vertex(c - u - v), q1 = w.vertex(c + u - v), q2 = w.vertex(c + u + v),
                        q3 = w.vertex(c - u + v);
      w.face(q0, q1, q2);
      w.face(q0, q2, q3);
    }
  }
}

void write_cylinder(ObjWriter& w, const Cylinder& c) {
  // Same rim frame and facet phase as render::make_cylinder, so the facets coincide with the sim's.
  const Eigen::Vector3d z = c.axis.normalized();
  const Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = z.cross(helper).normalized();
  const Eigen::Vector3d y = z.cross(x);
  const Eigen::Vector3d top = c.base_centre_m + c.height_m * z;
  std::vector<std::size_t> bottom_rim, top_rim;
  for (int i = 0; i < c.segments; ++i) {
    const double phi = 2.0 * M_PI * static_cast<double>(i) / c.segments;
    const Eigen::Vector3d r = c.radius_m * (std::cos(phi) * x + std::sin(phi) * y);
    bottom_rim.push_back(w.vertex(c.base_centre_m + r));
    top_rim.push_back(w.vertex(top + r));
  }
  const std::size_t bottom_centre = w.vertex(c.base_centre_m), top_centre = w.vertex(top);
  for (int i = 0; i < c.segments; ++i) {
    const std::size_t j = (i + 1) % c.segments;
    w.face(bottom_rim[i], bottom_rim[j], top_rim[j]);
    w.face(bottom_rim[i], top_rim[j], top_rim[i]);
    w.face(top_centre, top_rim[i], top_rim[j]);
    w.face(bottom_centre, bottom_rim[j], bottom_rim[i]);
  }
}

std::string rgb_text(const Eigen::Vector3d& c) { return num(c.x()) + " " + num(c.y()) + " " + num(c.z()); }

}  // namespace

CornerBimFiles generate_corner_bim(const std::string& scene_yaml, const CornerBimOptions& options) {
  if (!(options.texture_px_per_m >= 50.0 && options.texture_px_per_m <= 4000.0)) {
    throw std::invalid_argument("corner generator: texture_px_per_m must be in [50, 4000]");
  }
  Scene scene = read_scene(scene_yaml);
  const std::vector<Feature> plan = corner_plan();

  std::vector<std::string> problems;
  for (const Feature& f : plan) {
    for (std::size_t s = 0; s < f.points_m.size(); ++s) {
      const Eigen::Vector3d& a = f.points_m[s];
      const Eigen::Vector3d& b = f.points_m[std::min(s + 1, f.points_m.size() - 1)];
      if (plane_holding(scene.planes, a, b, f.surface) == nullptr) {
        problems.push_back(f.name + ": " + vec(a) + " → " + vec(b) + " lies on no plane" +
                           (f.surface.empty() ? std::string() : " named " + f.surface));
      }
      for (const KeepOut& k : scene.keep_out) {
        if (segment_keep_out_distance(k, a, b) < 0.02) problems.push_back(f.name + ": comes within 2 cm of a tag");
      }
    }
  }
  if (!problems.empty()) {
    std::string msg = scene_yaml + ": the corner plan does not fit the scene:";
    for (const std::string& p : problems) msg += "\n  " + p;
    throw std::invalid_argument(msg);
  }

  // Atlas: the planes side by side, each at texture_px_per_m, separated by black gaps.
  int x = options.atlas_gap_px, height = 0;
  for (Plane& p : scene.planes) {
    const int w = static_cast<int>(std::lround(p.size_m.x() * options.texture_px_per_m));
    const int h = static_cast<int>(std::lround(p.size_m.y() * options.texture_px_per_m));
    p.region = cv::Rect(x, options.atlas_gap_px, w, h);
    x += w + options.atlas_gap_px;
    height = std::max(height, h + 2 * options.atlas_gap_px);
  }
  CornerBimFiles out;
  out.texture_bgr = cv::Mat(height, x, CV_8UC3, cv::Scalar::all(0));
  for (const Plane& p : scene.planes) {  // a thin outline shows the plane edges when projected
    cv::rectangle(out.texture_bgr(p.region), cv::Rect(0, 0, p.region.width, p.region.height), cv::Scalar::all(90), 1);
  }
  for (const Feature& f : plan) draw(scene.planes, f, options.texture_px_per_m, out.texture_bgr);

  ObjWriter w;
  w.stream() << "# As-planned BIM model of the simulated corner scene ("
             << std::filesystem::path(scene_yaml).filename().string()
             << "): world metres, z up.\n# GENERATED by make_corner_bim (components/bim_model/tools): do not edit.\n"
             << "mtllib " << options.mtl_name << "\n";
  std::ostringstream mtl;
  mtl << "# Materials of " << options.obj_name << " (GENERATED by make_corner_bim)\n";
  for (const Plane& p : scene.planes) {
    w.object(p.name, "plan_" + p.name);
    write_plane(w, p, out.texture_bgr.size());
    mtl << "\nnewmtl plan_" << p.name << "\nKa 0 0 0\nKd 1 1 1\nKs 0 0 0\nd 1\nillum 1\nmap_Kd " << options.texture_name
        << "\n";
  }
  for (const Box& b : scene.boxes) {
    w.object(b.name, b.name);
    write_box(w, b);
    mtl << "\nnewmtl " << b.name << "\nKa 0 0 0\nKd " << rgb_text(b.albedo_rgb) << "\nKs 0 0 0\nd 1\nillum 1\n";
  }
  for (const Cylinder& c : scene.cylinders) {
    w.object(c.name, c.name);
    write_cylinder(w, c);
    mtl << "\nnewmtl " << c.name << "\nKa 0 0 0\nKd " << rgb_text(c.albedo_rgb) << "\nKs 0 0 0\nd 1\nillum 1\n";
  }
  out.obj_text = w.stream().str();
  out.mtl_text = mtl.str();

  std::ostringstream y;
  y << "# As-planned BIM of the simulated corner scene (params/scene_corner.yaml), world frame: origin\n"
       "# at the floor corner, x along wall_a, y along wall_b, z up; metres.\n"
       "# GENERATED by make_corner_bim (components/bim_model/tools, see its README): do not edit.\n"
       "# planned: the plan drawn in the model's texture, for the line-pattern projection (paper\n"
       "# 4.2.2.1: grid of points and lines on each plane) and for accuracy checks. Every feature lies\n"
       "# on the model surface; surface names are the model's meshes, omitted when a polyline crosses\n"
       "# plane edges.\n"
    << "name: corner\nmodel:\n  file: " << options.model_path_in_yaml
    << "\n  translation_m: [0.0, 0.0, 0.0]\n  rotation_rpy_deg: [0.0, 0.0, 0.0]\n  scale: 1.0\n"
    << "  sample_spacing_m: " << num(options.sample_spacing_m) << "\n  sample_seed: " << options.sample_seed
    << "\nplanned:\n  points:\n";
  for (const Feature& f : plan) {
    if (f.points_m.size() != 1) continue;
    y << "    - {name: " << f.name << ", position_m: " << vec(f.points_m[0]) << ", surface: " << f.surface
      << ", colour_rgb: " << vec(f.colour_rgb) << "}\n";
  }
  y << "  polylines:\n";
  for (const Feature& f : plan) {
    if (f.points_m.size() < 2) continue;
    y << "    - {name: " << f.name << (f.surface.empty() ? "" : ", surface: " + f.surface)
      << ", colour_rgb: " << vec(f.colour_rgb) << ",\n       points_m: [";
    for (std::size_t i = 0; i < f.points_m.size(); ++i) y << (i ? ", " : "") << vec(f.points_m[i]);
    y << "]}\n";
  }
  out.yaml_text = y.str();
  return out;
}

void write_corner_bim(const CornerBimFiles& files, const std::string& out_dir, const std::string& yaml_path,
                      const CornerBimOptions& options) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  auto write_text = [](const fs::path& file, const std::string& text) {
    std::ofstream o(file, std::ios::binary);
    o << text;
    if (!o) throw std::runtime_error("cannot write " + file.string());
  };
  write_text(fs::path(out_dir) / options.obj_name, files.obj_text);
  write_text(fs::path(out_dir) / options.mtl_name, files.mtl_text);
  const fs::path png = fs::path(out_dir) / options.texture_name;
  if (!cv::imwrite(png.string(), files.texture_bgr, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
    throw std::runtime_error("cannot write " + png.string());
  }
  write_text(yaml_path, files.yaml_text);
}

}  // namespace mpar::bim::corner
