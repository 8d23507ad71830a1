// SPDX-License-Identifier: Apache-2.0
#include <filesystem>
#include <set>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "mpar/planar_pose/yaml_reader.hpp"
#include "mpar/projection_planar/content.hpp"

namespace mpar::projection_planar {
namespace {

using planar_pose::detail::YamlReader;

std::optional<cv::Scalar> colour(YamlReader& reader, const YAML::Node& node, const std::string& path, const char* key) {
  const auto v = reader.numbers(node, path, key, 3, false);
  if (!v) return std::nullopt;
  return cv::Scalar((*v)[0], (*v)[1], (*v)[2]);
}

std::optional<PatternSpec> read_pattern(YamlReader& reader, const YAML::Node& node, const std::string& path) {
  if (!reader.check_map(
          node, path, {"type", "width_px", "height_px", "cell_px", "line_px", "color_bgr", "background_bgr", "text"})) {
    return std::nullopt;
  }
  PatternSpec spec;
  if (auto v = reader.text(node, path, "type")) spec.type = *v;
  if (auto v = reader.integer(node, path, "width_px")) spec.width_px = *v;
  if (auto v = reader.integer(node, path, "height_px")) spec.height_px = *v;
  if (auto v = reader.integer(node, path, "cell_px", false)) spec.cell_px = *v;
  if (auto v = reader.integer(node, path, "line_px", false)) spec.line_px = *v;
  if (auto v = colour(reader, node, path, "color_bgr")) spec.color_bgr = *v;
  if (auto v = colour(reader, node, path, "background_bgr")) spec.background_bgr = *v;
  if (auto v = reader.text(node, path, "text", false)) spec.text = *v;
  try {
    spec.validate(path);
  } catch (const std::invalid_argument& e) {
    reader.error(path, e.what() + path.size() + 2);
    return std::nullopt;
  }
  return spec;
}

}  // namespace

Content parse_content(const std::string& yaml_text, const std::string& source, const std::string& base_dir) {
  const YAML::Node root = planar_pose::detail::load_yaml_text(yaml_text, source);
  YamlReader reader(source);
  Content content;
  if (reader.check_map(root, "", {"content"})) {
    const YAML::Node node = root["content"];
    const std::string path = "content";
    if (!node.IsDefined()) {
      reader.error(path, "required");
    } else if (reader.check_map(node, path, {"frame_id", "planarity_tolerance_m", "items"})) {
      if (auto v = reader.text(node, path, "frame_id", false)) content.frame_id = *v;
      double tolerance = 5e-4;
      if (auto v = reader.number(node, path, "planarity_tolerance_m", false)) tolerance = *v;
      if (!(tolerance > 0.0)) reader.error(path + ".planarity_tolerance_m", "must be > 0");
      const YAML::Node items = node["items"];
      if (!items.IsDefined() || !items.IsSequence() || items.size() == 0) {
        reader.error(path + ".items", "required non-empty sequence of items");
      } else {
        std::set<std::string> names;
        for (std::size_t i = 0; i < items.size(); ++i) {
          const std::string key = path + ".items[" + std::to_string(i) + "]";
          const YAML::Node it = items[i];
          if (!reader.check_map(it, key, {"name", "image", "pattern", "corners_world_m"})) continue;
          const auto name = reader.text(it, key, "name");
          if (name && !names.insert(*name).second) reader.error(key + ".name", "duplicate item name '" + *name + "'");
          const bool has_image = reader.has(it, "image"), has_pattern = reader.has(it, "pattern");
          cv::Mat image;
          if (has_image == has_pattern) {
            reader.error(key, "give exactly one of image or pattern");
          } else if (has_image) {
            if (const auto file = reader.text(it, key, "image")) {
              const std::filesystem::path p = std::filesystem::path(*file).is_absolute()
                                                  ? std::filesystem::path(*file)
                                                  : std::filesystem::path(base_dir) / *file;
              image = cv::imread(p.string(), cv::IMREAD_COLOR);
              if (image.empty()) reader.error(key + ".image", "cannot read image '" + p.string() + "'");
            }
          } else if (const auto spec = read_pattern(reader, it["pattern"], key + ".pattern")) {
            image = render_pattern(*spec);
          }
          const auto corners = reader.points3(it, key, "corners_world_m", 4);
          if (!name || image.empty() || !corners) continue;
          std::array<Eigen::Vector3d, 4> c;
          for (int k = 0; k < 4; ++k) c[k] = Eigen::Vector3d((*corners)[k][0], (*corners)[k][1], (*corners)[k][2]);
          try {
            content.items.push_back(make_content_item(*name, image, c, key, tolerance));
          } catch (const std::invalid_argument& e) {
            reader.error(key, e.what() + key.size() + 2);
          }
        }
      }
    }
  }
  reader.finish();
  return content;
}

Content load_content(const std::string& path) {
  const std::string base = std::filesystem::path(path).parent_path().string();
  return parse_content(planar_pose::detail::read_text_file(path), path, base);
}

}  // namespace mpar::projection_planar
