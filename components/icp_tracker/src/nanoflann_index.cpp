// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <nanoflann.hpp>

#include "neighbour_index.hpp"

namespace mpar::icp {
namespace {

struct PointsAdaptor {
  const std::vector<Eigen::Vector3f>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  float kdtree_get_pt(std::uint32_t i, std::size_t dim) const { return (*points)[i][static_cast<Eigen::Index>(dim)]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox& /*bb*/) const {
    return false;
  }
};

using Tree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor, float, std::uint32_t>,
                                        PointsAdaptor, 3, std::uint32_t>;

class NanoflannIndex final : public NeighbourIndex {
 public:
  explicit NanoflannIndex(const std::vector<Eigen::Vector3f>& points)
      : points_(points), adaptor_{&points_}, tree_(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(12)) {}

  void nearest(const std::vector<Eigen::Vector3f>& queries, float max_distance_sq, std::vector<std::uint32_t>& indices,
               std::vector<float>& distances_sq, bool indices_are_hints) const override {
    const bool hints = indices_are_hints && indices.size() == queries.size();
    indices.resize(queries.size());
    distances_sq.resize(queries.size());
    const nanoflann::SearchParams params(32, 0.0F, false);
    for (std::size_t i = 0; i < queries.size(); ++i) {
      float bound = max_distance_sq;
      if (hints && indices[i] != kNoNeighbour) {
        // Slightly above the hint's distance so that the hint itself (or a closer point) is found.
        const float h = (points_[indices[i]] - queries[i]).squaredNorm() * 1.0001F + 1e-12F;
        bound = std::min(bound, h);
      }
      std::uint32_t index = kNoNeighbour;
      float d2 = bound;
      nanoflann::KNNResultSet<float, std::uint32_t, std::size_t> result(1);
      result.init(&index, &d2);
      // Starting from the bound (instead of +inf) prunes every branch farther than it.
      d2 = bound;
      tree_.findNeighbors(result, queries[i].data(), params);
      if (index == kNoNeighbour) d2 = max_distance_sq;
      indices[i] = index;
      distances_sq[i] = d2;
    }
  }

 private:
  std::vector<Eigen::Vector3f> points_;
  PointsAdaptor adaptor_;
  Tree tree_;
};

}  // namespace

std::unique_ptr<NeighbourIndex> make_nanoflann_index(const std::vector<Eigen::Vector3f>& points) {
  return std::make_unique<NanoflannIndex>(points);
}

}  // namespace mpar::icp
