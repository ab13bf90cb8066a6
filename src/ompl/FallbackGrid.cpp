#include "FallbackGrid.h"

#include "OmplConversions.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/Exception.h>
#include <ompl/util/String.h>

#include <algorithm>
#include <cmath>

namespace skyplan {

namespace ob = ompl::base;

class FallbackGrid::MotionChecker : public SegmentChecker {
 public:
  MotionChecker(const ob::SpaceInformation* si, unsigned int dim) : si_(si), dim_(dim) {}
  bool visible(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const override {
    ob::State* a = si_->allocState();
    ob::State* b = si_->allocState();
    detail::fromEigen(p, a, dim_);
    detail::fromEigen(q, b, dim_);
    const bool ok = si_->isValid(b) && si_->checkMotion(a, b);
    si_->freeState(a);
    si_->freeState(b);
    return ok;
  }

 private:
  const ob::SpaceInformation* si_;
  unsigned int dim_;
};

FallbackGrid::FallbackGrid(const ob::SpaceInformation* si, unsigned int dim)
    : si_(si), dim_(dim), checker_(std::make_unique<MotionChecker>(si, dim)) {}

FallbackGrid::~FallbackGrid() = default;

const SegmentChecker* FallbackGrid::segmentChecker() const { return checker_.get(); }

std::unique_ptr<VoxelGrid> FallbackGrid::discretise(double resolution,
                                                    const ob::PlannerTerminationCondition& ptc,
                                                    const std::string& who) const {
  const auto& b = si_->getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds();
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), ext = Eigen::Vector3d::Zero();
  for (unsigned int i = 0; i < dim_; ++i) {
    lo[i] = b.low[i];
    ext[i] = b.high[i] - b.low[i];
  }
  double res = resolution;
  if (res <= 0.0) {
    res = ext.maxCoeff() / 100.0;
    auto cells = [&](double r) {
      double n = 1.0;
      for (unsigned int i = 0; i < dim_; ++i) n *= std::ceil(ext[i] / r);
      return n;
    };
    while (cells(res) > 2.5e5) res *= 1.25;
  }
  int n[3] = {1, 1, 1};
  double total = 1.0;
  for (unsigned int i = 0; i < dim_; ++i) {
    total *= std::max(1.0, std::ceil(ext[i] / res));
    n[i] = static_cast<int>(std::min(1e9, std::max(1.0, std::ceil(ext[i] / res))));
  }
  if (total > 2e8)
    throw ompl::Exception(who, "resolution " + ompl::toString(res) + " gives " +
                                   ompl::toString(total) +
                                   " cells for these bounds; use a coarser resolution");
  if (dim_ == 2) lo[2] = -0.5 * res;  // 2D: one layer whose centres lie at z = 0
  auto grid = std::make_unique<VoxelGrid>(n[0], n[1], n[2], res, lo);
  ob::State* s = si_->allocState();
  bool interrupted = false;
  for (int k = 0; k < n[2] && !interrupted; ++k) {
    for (int j = 0; j < n[1]; ++j) {
      if (ptc) {
        interrupted = true;
        break;
      }
      for (int i = 0; i < n[0]; ++i) {
        const Eigen::Vector3d c = grid->cellCenter(i, j, k);
        detail::fromEigen(c, s, dim_);
        const bool ok = si_->satisfiesBounds(s) && si_->isValid(s);
        grid->set(i, j, k, ok ? Voxel::Free : Voxel::Obstacle);
      }
    }
  }
  si_->freeState(s);
  if (interrupted) return nullptr;
  return grid;
}

}  // namespace skyplan
