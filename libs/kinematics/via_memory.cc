#include "libs/kinematics/via_memory.h"

#include <algorithm>

namespace designate::kinematics {
namespace {

bool Same(const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
                      return x.size() == y.size() && x == y;
                    });
}

}  // namespace

void ViaMemory::Remember(const std::vector<Eigen::VectorXd>& path) {
  if (path.size() < 3 || capacity_ == 0) return;
  std::vector<Eigen::VectorXd> via(path.begin() + 1, path.end() - 1);
  MutexLock lock(&mutex_);
  std::erase_if(newest_first_, [&](const auto& kept) { return Same(kept, via); });
  newest_first_.insert(newest_first_.begin(), std::move(via));
  if (newest_first_.size() > capacity_) newest_first_.resize(capacity_);
}

std::vector<std::vector<Eigen::VectorXd>> ViaMemory::Hints() const {
  MutexLock lock(&mutex_);
  return newest_first_;
}

}  // namespace designate::kinematics
