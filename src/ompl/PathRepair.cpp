#include "PathRepair.h"

#include "OmplConversions.h"

#include <algorithm>
#include <utility>

namespace skyplan {

namespace ob = ompl::base;

namespace {

class RepairedChecker : public SegmentChecker {
 public:
  RepairedChecker(const VoxelGrid& grid, const SegmentChecker* also) : grid_(grid), also_(also) {}
  bool visible(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const override {
    return lineOfSight(grid_, p, q) && (also_ == nullptr || also_->visible(p, q));
  }

 private:
  const VoxelGrid& grid_;
  const SegmentChecker* also_;
};

}  // namespace

std::size_t PathRepair::firstInvalidSegment(const std::vector<Eigen::Vector3d>& waypoints,
                                            double resolution, Eigen::Vector3d& hit) const {
  std::size_t bad = 0;
  std::pair<ob::State*, double> last_valid(nullptr, 0.0);
  ob::State* a = si_->allocState();
  ob::State* b = si_->allocState();
  for (std::size_t i = 1; i < waypoints.size() && bad == 0; ++i) {
    detail::fromEigen(waypoints[i - 1], a, dim_);
    detail::fromEigen(waypoints[i], b, dim_);
    if (!si_->checkMotion(a, b, last_valid)) bad = i;
  }
  si_->freeState(a);
  si_->freeState(b);
  if (bad == 0) return 0;
  const Eigen::Vector3d p = waypoints[bad - 1], q = waypoints[bad];
  const double len = (q - p).norm();
  const double t = len > 0.0 ? std::min(1.0, last_valid.second + 0.25 * resolution / len) : 1.0;
  hit = p + t * (q - p);
  return bad;
}

bool PathRepair::block(VoxelGrid& grid, const Eigen::Vector3d& hit) {
  CellIndex c;
  if (!grid.worldToCell(hit, c) || grid.at(c) == Voxel::Obstacle || ++repairs_ > 100000)
    return false;
  grid.set(c.i, c.j, c.k, Voxel::Obstacle);
  return true;
}

std::unique_ptr<SegmentChecker> PathRepair::repairedChecker(const VoxelGrid& copy,
                                                            const SegmentChecker* also) {
  return std::make_unique<RepairedChecker>(copy, also);
}

}  // namespace skyplan
