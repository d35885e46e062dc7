// PointCloud2 decoding: a serialized PointCloudChunk (its layout and bytes) to x, y, z.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "services/perception/cloud_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  designate::v1::PointCloudChunk chunk;
  if (!chunk.ParseFromArray(data, static_cast<int>(size))) return 0;
  absl::StatusOr<designate::perception_service::XyzDecoder> decoder =
      designate::perception_service::XyzDecoder::Create(chunk.layout());
  if (!decoder.ok()) return 0;
  std::vector<Eigen::Vector3f> points;
  uint64_t invalid = 0;
  (void)decoder->Append(chunk.data(), &points, &invalid);
  (void)decoder->Append(chunk.layout().data(), &points, &invalid);
  return 0;
}
