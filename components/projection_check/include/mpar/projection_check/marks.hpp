// SPDX-License-Identifier: Apache-2.0
#pragma once

// Planned verification marks on a planar surface (issue 14, "Measurement"): a grid of filled dots
// over the content rectangle, and the projector image that shows them where a surface -> projector
// homography puts them. Dots rather than crosses: a dot's centre is the intensity centroid of all
// its pixels, and blur, gamma and a uniform gain or offset keep a symmetric blob symmetric, so they
// move none of it; a cross needs two line fits whose arms the blur merges at the centre, and it
// uses only the pixels along its edges. Middleware-free.

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>

namespace mpar::projection_check {

/// The grid of dots over the content rectangle, in the surface frame (x, y in metres, z = 0; for
/// the tag-map homography this is the tag map's board frame). Each comment says what it trades.
struct MarkSettings {
  /// Rows and columns of dots (>= 2 each: the grid spans the rectangle edge to edge). More: the
  /// error field is sampled finer, but the dots get closer and the search windows smaller.
  int rows = 4;
  int cols = 5;
  /// Corner of the content rectangle with the smallest x and y (surface frame).
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  /// Extent of the content rectangle; the outer dots sit on its edges.
  double width_m = 0.6;
  double height_m = 0.4;
  /// Radius of one dot. Larger: more pixels in the centroid (less noise) and easier to find, but
  /// more perspective bias (the image of a disc's centre is not its image's centroid, ~r^2) and
  /// more content hidden.
  double mark_radius_mm = 6.0;
  /// Grey level of a dot in the projector image (mono8, background 0).
  int intensity = 255;

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "") const;
};

/// The parameter table of MarkSettings: validate() and the README table come from it.
const params::Table<MarkSettings>& mark_parameters();

/// One planned mark.
struct PlannedMark {
  int index = 0;  ///< row * cols + col
  int row = 0;
  int col = 0;
  Eigen::Vector2d surface_m{0, 0};  ///< planned position in the surface frame
};

/// The planned marks of a layout (settings validated on construction).
class MarkLayout {
 public:
  /// Throws std::invalid_argument if the settings break a rule.
  explicit MarkLayout(const MarkSettings& settings = MarkSettings{});
  const MarkSettings& settings() const { return settings_; }
  /// Row-major, index = row * cols + col; row 0 at origin_y_m.
  const std::vector<PlannedMark>& marks() const { return marks_; }

 private:
  MarkSettings settings_;
  std::vector<PlannedMark> marks_;
};

/// Where one planned mark lands in the projector image.
struct RenderedMark {
  /// ok; insufficient_data: the dot is not wholly inside the projector image (the projector cannot
  /// reach it, it is not drawn); invalid_input: the homography maps it to infinity or behind.
  Outcome outcome;
  Eigen::Vector2d projector_px{0, 0};  ///< H * planned centre (OpenCV convention, integer = pixel centre)
};

/// The projector image (mono8, black, the dots at `intensity`) and each mark's projector pixel.
struct MarkImage {
  cv::Mat image;
  std::vector<RenderedMark> marks;  ///< same order as layout.marks()
};

/// Draws each dot as the image of the disc on the surface through `H_projector_surface` (surface
/// metres -> projector px), antialiased by 4x4 supersampling of each pixel's footprint on the
/// surface, so a dot is the exact perspective image of a disc. Throws std::invalid_argument for an
/// empty size or a non-finite or singular homography.
MarkImage render_marks(const MarkLayout& layout, const Eigen::Matrix3d& H_projector_surface,
                       cv::Size projector_size_px);

}  // namespace mpar::projection_check
