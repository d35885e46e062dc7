#include "libs/perception/cloud_batch.h"

#include "absl/strings/str_cat.h"

namespace designate::perception {

absl::Status CloudBatch::AddLine(const Eigen::Isometry3d& X_MS, const Eigen::VectorXd& q,
                                 std::vector<Eigen::Vector3f> p_S, uint64_t received,
                                 uint64_t invalid) {
  summary_.received += received;
  summary_.invalid += invalid;
  if (summary_.received > options_.max_points) {
    return absl::ResourceExhaustedError(
        absl::StrCat("the cloud passes ", options_.max_points,
                     " points (perception.max_cloud_points); nothing was inserted"));
  }
  const Eigen::Isometry3f X = X_MS.cast<float>();
  for (Eigen::Vector3f& p : p_S) p = X * p;  // now p_M.
  if (self_filter_ != nullptr) summary_.self_filtered += self_filter_->Filter(q, &p_S);
  p_M_.insert(p_M_.end(), p_S.begin(), p_S.end());
  return absl::OkStatus();
}

absl::StatusOr<CloudBatchSummary> CloudBatch::Commit(VoxelMap& map, int64_t stamp_ns) {
  absl::StatusOr<uint64_t> outside = map.Insert(p_M_, stamp_ns);
  if (!outside.ok()) return outside.status();
  summary_.inserted = p_M_.size() - *outside;
  summary_.outside = *outside;
  return summary_;
}

}  // namespace designate::perception
