#include "libs/perception/voxel_map.h"

#include <malloc.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "libs/geometry/grid_key.h"
#include "libs/geometry/guarded.h"

namespace designate::perception {
namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
constexpr int kBlockPoints = 18;  // points per block; a point's index is block * 18 + slot.

using Key = uint64_t;
using Cell = geometry::GridCell;

Key KeyOf(const Cell& cell) { return geometry::GridKey(cell); }

// The brick of 8x8x8 cells a cell lies in (floor division: the shift rounds towards -infinity).
constexpr int kBrickBits = 3;
Key BrickOf(const Cell& cell) {
  return KeyOf(cell.unaryExpr([](int64_t c) { return c >> kBrickBits; }));
}

Cell CellOf(const Eigen::Vector3d& p, double resolution) {
  return (p / resolution).array().floor().cast<int64_t>();
}

Eigen::Vector3d CenterOf(const Cell& cell, double resolution) {
  return (cell.cast<double>().array() + 0.5) * resolution;
}

// Entry and exit distances of a ray through an axis-aligned box; empty when it misses.
bool ClipToBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
               const Eigen::Vector3d& hi, double* t_enter, double* t_exit) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    double a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  *t_enter = t0;
  *t_exit = t1;
  return t0 <= t1;
}

/// Calls visit(cell, t_enter) for every grid cell the ray o + t d (d unit) passes
/// through for t in [t0, t1], in order, until visit returns false (Amanatides and Woo's traversal,
/// "A Fast Voxel Traversal Algorithm", 1987). A ray lying in a boundary plane (within a micrometre
/// all along) touches the cells on both sides of it, and visits both: a camera's centre column,
/// say, lies in the plane y = 0 of a map anchored at its base, give or take the rounding of its
/// pose.
template <typename Visit>
void WalkCells(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0, double t1,
               double resolution, const Visit& visit) {
  const Eigen::Vector3d start = o + t0 * d;
  Cell cell = CellOf(start, resolution);
  Eigen::Vector3d t_max, t_delta;
  Eigen::Vector3i step;
  Cell lower_side = Cell::Zero();    // 1 on each axis whose boundary plane holds the ray.
  constexpr double kInPlane = 1e-6;  // m: a ray this close to a plane all along lies in it.
  for (int i = 0; i < 3; ++i) {
    const double plane = std::round(start[i] / resolution) * resolution;
    const double end = start[i] + (t1 - t0) * d[i];
    lower_side[i] = std::abs(start[i] - plane) < kInPlane && std::abs(end - plane) < kInPlane;
    if (lower_side[i]) cell[i] = std::llround(plane / resolution);  // the upper side; lower: -1.
    if (lower_side[i] || std::abs(d[i]) < 1e-15) {
      step[i] = 0;
      t_max[i] = t_delta[i] = std::numeric_limits<double>::infinity();
      continue;
    }
    step[i] = d[i] > 0 ? 1 : -1;
    const double boundary = (cell[i] + (d[i] > 0 ? 1 : 0)) * resolution;
    t_max[i] = t0 + (boundary - start[i]) / d[i];
    t_delta[i] = resolution / std::abs(d[i]);
  }
  double t = t0;
  while (t <= t1) {
    if (!visit(cell, t)) return;
    for (int64_t x = 0; x <= lower_side.x(); ++x) {
      for (int64_t y = 0; y <= lower_side.y(); ++y) {
        for (int64_t z = 0; z <= lower_side.z(); ++z) {
          if (x + y + z > 0 && !visit(Cell(cell - Cell(x, y, z)), t)) return;
        }
      }
    }
    int axis = 0;
    if (t_max[1] < t_max[axis]) axis = 1;
    if (t_max[2] < t_max[axis]) axis = 2;
    if (!std::isfinite(t_max[axis])) break;
    t = t_max[axis];
    cell[axis] += step[axis];
    t_max[axis] += t_delta[axis];
  }
}

struct Scan {
  int64_t stamp_ns = 0;
  uint32_t id = 0;  // the blocks holding its points carry it.
};

// A point is kept as its place in its voxel, in 65536ths of the voxel's side on each axis: to
// within 1/131072 of the side (0.6 um at 7.6 cm, about a float's own step 8 m from the origin), in
// 6 bytes where a float vector takes 12.
using Offset = std::array<uint16_t, 3>;
constexpr double kOffsetSteps = 65536.0;

Offset OffsetIn(const Eigen::Vector3d& p_over_resolution, const Cell& cell) {
  Offset offset;
  for (int axis = 0; axis < 3; ++axis) {
    const double steps = (p_over_resolution[axis] - cell[axis]) * kOffsetSteps;
    offset[axis] = static_cast<uint16_t>(std::clamp(steps, 0.0, kOffsetSteps - 1));
  }
  return offset;
}

// Up to 18 points of one voxel and one scan in two cache lines; a voxel's blocks are a list,
// newest first.
struct alignas(64) Block {
  Key key = 0;  // the voxel's: its corner anchors the offsets.
  uint32_t next = kNone;
  uint32_t scan = 0;
  uint16_t count = 0;
  std::array<Offset, kBlockPoints> offsets;
};
static_assert(sizeof(Block) == 128, "a block is two cache lines");

// Turns a block's offsets back into points in M. In float: the corner rounds once to a float and
// the sum once more, an error of at most one float step (4 um 50 m from the origin) on top of the
// offset's own.
class BlockPoints {
 public:
  BlockPoints(const Block& block, double resolution)
      : corner_((geometry::CellOfGridKey(block.key).cast<double>() * resolution).cast<float>()),
        step_(static_cast<float>(resolution / kOffsetSteps)) {}
  Eigen::Vector3f operator()(const Offset& offset) const {
    const Eigen::Array3f steps(offset[0], offset[1], offset[2]);
    return corner_ + ((steps + 0.5f) * step_).matrix();
  }

 private:
  Eigen::Vector3f corner_;
  float step_;
};

// Asks the memory for a block's two cache lines, without waiting.
void Prefetch(const Block& block) {
  __builtin_prefetch(&block);
  __builtin_prefetch(reinterpret_cast<const char*>(&block) + 64);
}

struct Voxel {
  uint32_t head = kNone;  // newest block.
  uint32_t points = 0;
};

/// Blocks in chunks that never move: growing the map never copies it (a vector's doubling copied
/// the whole map, a pause of hundreds of milliseconds at 10^7 points). Freed blocks are reused.
class BlockPool {
 public:
  Block& operator[](uint32_t b) { return chunks_[b >> kChunkBits][b & kChunkMask]; }
  const Block& operator[](uint32_t b) const { return chunks_[b >> kChunkBits][b & kChunkMask]; }

  uint32_t Allocate() {
    if (!free_.empty()) {
      const uint32_t b = free_.back();
      free_.pop_back();
      return b;
    }
    if ((size_ & kChunkMask) == 0) chunks_.push_back(std::make_unique<Block[]>(kChunk));
    return size_++;
  }
  void Free(uint32_t b) { free_.push_back(b); }
  size_t bytes() const {
    return chunks_.size() * kChunk * sizeof(Block) + free_.capacity() * sizeof(uint32_t);
  }

 private:
  static constexpr int kChunkBits = 12;
  static constexpr uint32_t kChunk = 1u << kChunkBits, kChunkMask = kChunk - 1;
  std::vector<std::unique_ptr<Block[]>> chunks_;
  std::vector<uint32_t> free_;
  uint32_t size_ = 0;
};

/// Point indices per cell at another resolution than the map's, with what they occupy (counted
/// once, when built: Stats() is called for every cast).
struct SecondIndex {
  double resolution = 0;  // 0: none.
  absl::flat_hash_map<Key, std::vector<int>> cells;
  uint64_t bytes = 0;
};

}  // namespace

struct VoxelMap::Impl {
  double resolution = 0;
  Eigen::Vector3d lo, hi;  // the box.
  uint32_t max_points_per_voxel = 0;
  BlockPool blocks;
  absl::flat_hash_map<Key, Voxel> voxels;
  // How many occupied voxels each brick holds (those holding none are absent): a ray through
  // empty space asks this table, a few hundred times smaller than the voxels', once a brick.
  absl::flat_hash_map<Key, uint32_t> bricks;
  uint64_t points = 0;
  std::vector<Scan> scans;
  uint32_t next_scan_id = 0;
  Eigen::Vector3f min_point, max_point;
  SecondIndex other;  // IndexAt's.

  const Voxel* Find(Key key) const {
    const auto found = voxels.find(key);
    return found == voxels.end() ? nullptr : &found->second;
  }

  /// The voxel at `key`, made (and counted in its brick) if there is none. The brick is counted
  /// first: running out of memory between the two leaves a brick counted without its voxel (it is
  /// asked about in vain), never a voxel its brick does not count.
  Voxel& FindOrAdd(Key key) {
    auto found = voxels.find(key);
    if (found == voxels.end()) {
      ++bricks[BrickOf(geometry::CellOfGridKey(key))];
      found = voxels.try_emplace(key).first;
    }
    return found->second;
  }

  /// Removes the voxel `it` points at from the table and from its brick's count.
  void Erase(absl::flat_hash_map<Key, Voxel>::iterator it) {
    const auto brick = bricks.find(BrickOf(geometry::CellOfGridKey(it->first)));
    if (brick != bricks.end() && --brick->second == 0) bricks.erase(brick);
    voxels.erase(it);
  }

  void ResetBounds() {
    min_point = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
    max_point = -min_point;
  }

  uint32_t NewBlock(Key key, uint32_t scan, uint32_t next) {
    const uint32_t b = blocks.Allocate();
    blocks[b].key = key;
    blocks[b].next = next;
    blocks[b].scan = scan;
    blocks[b].count = 0;
    return b;
  }

  void Add(Voxel& voxel, Key key, const Offset& offset, uint32_t scan) {
    if (voxel.head == kNone || blocks[voxel.head].scan != scan ||
        blocks[voxel.head].count == kBlockPoints) {
      voxel.head = NewBlock(key, scan, voxel.head);
    }
    Block& block = blocks[voxel.head];
    block.offsets[block.count++] = offset;
    ++voxel.points;
    ++points;
  }

  template <typename Visit>
  void ForEachIndex(const Voxel& voxel, const Visit& visit) const {
    for (uint32_t b = voxel.head; b != kNone; b = blocks[b].next) {
      const Block& block = blocks[b];
      const BlockPoints decode(block, resolution);
      for (uint32_t slot = 0; slot < block.count; ++slot) {
        visit(static_cast<int>(b * kBlockPoints + slot), decode(block.offsets[slot]));
      }
    }
  }

  /// Calls visit(b, block) for every block of the voxels at `keys` (absent ones hold none), in no
  /// set order, having told `total` how many points they hold. One voxel's blocks are a chain of
  /// dependent fetches from memory, each waiting for the one before; here the chains of all the
  /// voxels are walked side by side, a block of each at a time, every block of a round asked for
  /// before the first is read, so the fetches overlap (a cast reads about 60 voxels of 2 or 3
  /// blocks each).
  template <typename Total, typename Visit>
  void ForEachBlockOf(const std::vector<Key>& keys, const Total& total, const Visit& visit) const {
    for (Key key : keys) voxels.prefetch(key);
    std::vector<uint32_t> live;  // each voxel's next block to read.
    live.reserve(keys.size());
    uint64_t points = 0;
    for (Key key : keys) {
      const Voxel* voxel = Find(key);
      if (voxel == nullptr || voxel->head == kNone) continue;
      live.push_back(voxel->head);
      points += voxel->points;
    }
    total(points);
    while (!live.empty()) {
      for (uint32_t b : live) Prefetch(blocks[b]);
      size_t kept = 0;
      for (uint32_t b : live) {
        visit(b, blocks[b]);
        if (blocks[b].next != kNone) live[kept++] = blocks[b].next;
      }
      live.resize(kept);
    }
  }

  /// Drops the blocks of the scans in `old` (and voxels left empty), then recomputes the bounds.
  void DropScans(const absl::flat_hash_set<uint32_t>& old);
  /// Drops the scans more than max_scan_age_s behind the newest.
  void AgeOut(double max_scan_age_s);

  /// Points of a cloud as their voxels' keys and their offsets in them, and the box of cells
  /// they fill.
  struct Chunk {
    std::vector<Key> keys;
    std::vector<Offset> offsets;
    Cell low, high;
  };
  /// The points in [begin, end) that lie inside the box, as a chunk (the points' bounds grow by
  /// them); returns how many lay outside.
  uint64_t ChunkOf(const Eigen::Vector3f* begin, const Eigen::Vector3f* end, Chunk* chunk);
  /// Adds a chunk's points to scan `scan`, run by run (a run: points of one voxel side by side).
  /// With voxels capped, `touched` gets each voxel the scan adds to for the first time.
  void AddRuns(const Chunk& chunk, uint32_t scan, std::vector<Key>* touched);

  /// Unlinks and frees the voxel's blocks for which drop(block) is true, asked newest first.
  template <typename Drop>
  void UnlinkBlocks(Voxel& voxel, const Drop& drop) {
    uint32_t* link = &voxel.head;
    while (*link != kNone) {
      Block& block = blocks[*link];
      if (!drop(block)) {
        link = &block.next;
        continue;
      }
      const uint32_t dropped = *link;
      voxel.points -= block.count;
      points -= block.count;
      *link = block.next;
      blocks.Free(dropped);
    }
  }

  /// Frees the oldest blocks of a voxel over max_points_per_voxel, never those of `newest`.
  void Trim(Voxel& voxel, uint32_t newest) {
    uint32_t kept = 0;
    UnlinkBlocks(voxel, [&](const Block& block) {
      if (block.scan != newest && kept + block.count > max_points_per_voxel) return true;
      kept += block.count;
      return false;
    });
  }

  /// The points indexed at `resolution_m`; RESOURCE_EXHAUSTED as soon as the index would take
  /// more than `max_bytes` (a fine resolution makes a cell of nearly every point: some 70 bytes
  /// each, so 5 M points would take a third of a gigabyte).
  absl::StatusOr<SecondIndex> IndexedAt(double resolution_m, uint64_t max_bytes) const {
    // A cell: its slot in the table (key, vector, control byte, spare room) and the vector's heap
    // block; a point: its index in that block.
    constexpr uint64_t kCellBytes = 72, kPointBytes = sizeof(int);
    SecondIndex index{.resolution = resolution_m};
    uint64_t indexed = 0;
    bool over = false;
    for (const auto& [key, voxel] : voxels) {
      ForEachIndex(voxel, [&](int i, const Eigen::Vector3f& p) {
        if (over) return;
        index.cells[KeyOf(CellOf(p.cast<double>(), resolution_m))].push_back(i);
        over = index.cells.size() * kCellBytes + ++indexed * kPointBytes > max_bytes;
      });
      if (over) {
        return absl::ResourceExhaustedError(absl::StrCat(
            "indexing the map's ", points, " points at resolution_m ", resolution_m,
            " would take over ", max_bytes >> 20,
            " MiB (VoxelMapOptions.max_index_bytes): ", "cast at a coarser resolution"));
      }
    }
    for (auto& [key, indices] : index.cells) {
      std::sort(indices.begin(), indices.end());
      index.bytes += sizeof(Key) + sizeof(indices) + indices.capacity() * sizeof(int);
    }
    return index;
  }
};

void VoxelMap::Impl::DropScans(const absl::flat_hash_set<uint32_t>& old) {
  for (auto it = voxels.begin(); it != voxels.end();) {
    UnlinkBlocks(it->second, [&](const Block& block) { return old.contains(block.scan); });
    if (it->second.head == kNone) {
      Erase(it++);
    } else {
      ++it;
    }
  }
  std::erase_if(scans, [&](const Scan& s) { return old.contains(s.id); });
  ResetBounds();
  for (const auto& [key, voxel] : voxels) {
    ForEachIndex(voxel, [&](int, const Eigen::Vector3f& p) {
      min_point = min_point.cwiseMin(p);
      max_point = max_point.cwiseMax(p);
    });
  }
}

namespace {

// Puts a chunk's points in the order of their voxels, stably, when they come in no order (a
// merged cloud, a recorded one): then each voxel's points are added one after another, with one
// table lookup and one newest block for all of them, where in no order every point costs a miss
// in the table and one in the blocks. A least-significant-digit radix sort on the voxel's number
// within the chunk's box of cells, 11 bits a pass (two passes for a 20 m square at 7.6 cm). Points
// already in runs (an image's rows, a sweep's lines), a chunk too small to pay for it, or a box of
// cells too large to number in 32 bits are left as they are.
void SortByVoxelWhenScattered(const Cell& low, const Cell& high, std::vector<Key>* keys,
                              std::vector<Offset>* offsets) {
  const size_t n = keys->size();
  constexpr size_t kWorthSorting = 4096;
  if (n < kWorthSorting) return;
  size_t runs = 1;
  for (size_t i = 1; i < n; ++i) runs += (*keys)[i] != (*keys)[i - 1];
  if (runs * 4 < n) return;  // four points a run or more: in order enough.
  const Cell extent = high - low + Cell::Ones();
  const double cells = static_cast<double>(extent.x()) * extent.y() * extent.z();
  if (cells > 4294967295.0) return;
  struct Record {
    uint32_t cell;  // (x * extent y + y) * extent z + z, from the lowest cell.
    Offset offset;
  };
  std::vector<Record> from(n), to(n);
  for (size_t i = 0; i < n; ++i) {
    const Cell c = geometry::CellOfGridKey((*keys)[i]) - low;
    from[i] = {static_cast<uint32_t>((c.x() * extent.y() + c.y()) * extent.z() + c.z()),
               (*offsets)[i]};
  }
  constexpr int kDigitBits = 11;
  constexpr uint32_t kDigits = 1u << kDigitBits;
  for (int shift = 0; shift < 32 && (cells - 1) >= std::ldexp(1.0, shift); shift += kDigitBits) {
    std::array<uint32_t, kDigits + 1> start{};
    for (const Record& r : from) ++start[((r.cell >> shift) & (kDigits - 1)) + 1];
    for (uint32_t d = 1; d <= kDigits; ++d) start[d] += start[d - 1];
    for (const Record& r : from) to[start[(r.cell >> shift) & (kDigits - 1)]++] = r;
    std::swap(from, to);
  }
  uint32_t previous = ~from[0].cell;
  Key key = 0;
  for (size_t i = 0; i < n; ++i) {
    if (from[i].cell != previous) {
      previous = from[i].cell;
      const int64_t z = previous % extent.z(), yx = previous / extent.z();
      key = KeyOf(low + Cell(yx / extent.y(), yx % extent.y(), z));
    }
    (*keys)[i] = key;
    (*offsets)[i] = from[i].offset;
  }
}

}  // namespace

VoxelMap::VoxelMap(const VoxelMapOptions& options)
    : impl_(std::make_unique<Impl>()), options_(options) {}
VoxelMap::~VoxelMap() = default;

absl::StatusOr<std::unique_ptr<VoxelMap>> VoxelMap::Create(const VoxelMapOptions& options) {
  if (!std::isfinite(options.resolution_m) || options.resolution_m <= 0 ||
      !std::isfinite(options.half_extent_m) || options.half_extent_m <= 0 ||
      !(options.max_scan_age_s >= 0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the map needs a resolution and half extent > 0 and an age >= 0, got ",
        options.resolution_m, ", ", options.half_extent_m, " and ", options.max_scan_age_s));
  }
  const double cells = std::ceil(options.half_extent_m / options.resolution_m);
  if (2 * cells > (1 << 20)) {
    return absl::InvalidArgumentError(absl::StrCat("a ", 2 * options.half_extent_m, " m box at ",
                                                   options.resolution_m,
                                                   " m is more than 2^20 voxels a side"));
  }
  // A point's index (an int) is its block's times 18 plus its slot, and a block may hold one point.
  constexpr uint64_t kMaxPoints = std::numeric_limits<int>::max() / kBlockPoints;
  if (options.max_points > kMaxPoints) {
    return absl::InvalidArgumentError(absl::StrCat(
        "max_points ", options.max_points, " is beyond the map's index range (", kMaxPoints, ")"));
  }
  std::unique_ptr<VoxelMap> map(new VoxelMap(options));
  // The box's corners are multiples of the resolution, so voxel boundaries are too.
  map->impl_->resolution = options.resolution_m;
  map->impl_->lo = Eigen::Vector3d::Constant(-cells * options.resolution_m);
  map->impl_->hi = Eigen::Vector3d::Constant(cells * options.resolution_m);
  map->Clear();
  return map;
}

void VoxelMap::Clear() {
  impl_->blocks = {};
  impl_->max_points_per_voxel = options_.max_points_per_voxel;
  impl_->voxels = {};
  impl_->bricks = {};
  impl_->points = 0;
  impl_->other = {};
  impl_->scans.clear();
  impl_->ResetBounds();
}

uint64_t VoxelMap::Impl::ChunkOf(const Eigen::Vector3f* begin, const Eigen::Vector3f* end,
                                 Chunk* chunk) {
  const Eigen::Vector3f box_lo = lo.cast<float>(), box_hi = hi.cast<float>();
  chunk->keys.clear();
  chunk->offsets.clear();
  chunk->low = Cell::Constant(std::numeric_limits<int64_t>::max());
  chunk->high = -chunk->low;
  uint64_t outside = 0;
  for (const Eigen::Vector3f* point = begin; point != end; ++point) {
    const Eigen::Vector3f& p = *point;
    if ((p.array() <= box_lo.array()).any() || (p.array() >= box_hi.array()).any()) {
      ++outside;
      continue;
    }
    const Eigen::Vector3d p_over_resolution = p.cast<double>() / resolution;
    const Cell cell = p_over_resolution.array().floor().cast<int64_t>();
    chunk->keys.push_back(KeyOf(cell));
    chunk->offsets.push_back(OffsetIn(p_over_resolution, cell));
    chunk->low = chunk->low.cwiseMin(cell);
    chunk->high = chunk->high.cwiseMax(cell);
    min_point = min_point.cwiseMin(p);
    max_point = max_point.cwiseMax(p);
  }
  return outside;
}

// Each run of points in one voxel (one point, in a cloud in no order; many, in an image's rows, a
// sweep's line or a sorted chunk) costs one table lookup and one newest block: the table slot of
// the run 8 ahead is fetched from memory, then, half way there, its newest block, so the misses
// overlap instead of stalling one by one.
void VoxelMap::Impl::AddRuns(const Chunk& chunk, uint32_t scan, std::vector<Key>* touched) {
  const std::vector<Key>& keys = chunk.keys;
  std::vector<uint32_t> runs;  // where each run begins; the chunk's end last.
  for (size_t j = 0; j < keys.size(); ++j) {
    if (j == 0 || keys[j] != keys[j - 1]) runs.push_back(static_cast<uint32_t>(j));
  }
  runs.push_back(static_cast<uint32_t>(keys.size()));
  constexpr size_t kAhead = 8;
  const size_t run_count = runs.size() - 1;
  for (size_t r = 0; r < run_count; ++r) {
    if (r + kAhead < run_count) voxels.prefetch(keys[runs[r + kAhead]]);
    if (r + kAhead / 2 < run_count) {
      const Voxel* ahead = Find(keys[runs[r + kAhead / 2]]);
      if (ahead != nullptr && ahead->head != kNone) {
        Prefetch(blocks[ahead->head]);  // reading its count here would wait.
      }
    }
    const Key key = keys[runs[r]];
    Voxel& voxel = FindOrAdd(key);
    const bool first_of_scan = voxel.head == kNone || blocks[voxel.head].scan != scan;
    if (first_of_scan && max_points_per_voxel > 0) touched->push_back(key);
    for (uint32_t j = runs[r]; j < runs[r + 1]; ++j) Add(voxel, key, chunk.offsets[j], scan);
  }
}

void VoxelMap::Impl::AgeOut(double max_scan_age_s) {
  int64_t newest = 0;
  for (const Scan& s : scans) newest = std::max(newest, s.stamp_ns);
  const int64_t cutoff = newest - static_cast<int64_t>(max_scan_age_s * 1e9);
  absl::flat_hash_set<uint32_t> old;
  for (const Scan& s : scans) {
    if (s.stamp_ns < cutoff) old.insert(s.id);
  }
  if (!old.empty()) DropScans(old);
}

absl::StatusOr<uint64_t> VoxelMap::Insert(const std::vector<Eigen::Vector3f>& p_M,
                                          int64_t stamp_ns) {
  for (size_t i = 0; i < p_M.size(); ++i) {
    if (!p_M[i].allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat("point ", i, " is not finite"));
    }
  }
  if (impl_->points + p_M.size() > options_.max_points) {
    return absl::ResourceExhaustedError(absl::StrCat("the map holds ", impl_->points, " points; ",
                                                     p_M.size(), " more would pass its limit of ",
                                                     options_.max_points));
  }
  Impl& m = *impl_;
  const uint32_t scan = m.next_scan_id++;
  m.scans.push_back({stamp_ns, scan});
  uint64_t outside = 0;
  // Out of memory midway keeps the points added before it, recorded under this scan: ClearMap
  // empties them.
  const absl::Status added = geometry::Guarded("the map", [&] {
    std::vector<Key> touched;  // voxels this scan added to, each once.
    // The cloud goes in by chunks: each chunk's keys and offsets first, its points taken out of
    // the box counted, then (a cloud in no order) sorted by voxel, then added.
    constexpr size_t kChunk = size_t{1} << 20;
    Impl::Chunk chunk;
    for (size_t begin = 0; begin < p_M.size(); begin += kChunk) {
      const size_t end = std::min(p_M.size(), begin + kChunk);
      outside += m.ChunkOf(p_M.data() + begin, p_M.data() + end, &chunk);
      SortByVoxelWhenScattered(chunk.low, chunk.high, &chunk.keys, &chunk.offsets);
      m.AddRuns(chunk, scan, &touched);
    }
    for (Key key : touched) {
      Voxel& voxel = m.voxels[key];
      if (voxel.points > m.max_points_per_voxel) m.Trim(voxel, scan);
    }
    return absl::OkStatus();
  });
  if (!added.ok()) return added;
  m.other = {};
  if (options_.max_scan_age_s > 0) m.AgeOut(options_.max_scan_age_s);
  return outside;
}

MapStats VoxelMap::Stats() const {
  MapStats stats;
  stats.resolution_m = options_.resolution_m;
  stats.points = impl_->points;
  stats.occupied_voxels = impl_->voxels.size();
  stats.scans = static_cast<uint32_t>(impl_->scans.size());
  for (const Scan& s : impl_->scans)
    stats.newest_scan_stamp_ns = std::max(stats.newest_scan_stamp_ns, s.stamp_ns);
  stats.memory_bytes = impl_->blocks.bytes() +
                       impl_->voxels.capacity() * (sizeof(Key) + sizeof(Voxel) + 1) +
                       impl_->bricks.capacity() * (sizeof(Key) + sizeof(uint32_t) + 1);
  stats.memory_bytes += impl_->other.bytes;
  if (stats.points > 0) {
    stats.min_bound = impl_->min_point.cast<double>();
    stats.max_bound = impl_->max_point.cast<double>();
  }
  return stats;
}

absl::Status VoxelMap::IndexAt(double resolution_m) {
  if (!std::isfinite(resolution_m) || resolution_m <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("resolution_m must be > 0, got ", resolution_m));
  }
  if (impl_->hi.x() / resolution_m > (1 << 19)) {
    return absl::InvalidArgumentError(absl::StrCat("resolution_m ", resolution_m,
                                                   " makes the map's ", 2 * impl_->hi.x(),
                                                   " m box more than 2^20 voxels a side"));
  }
  if (resolution_m == options_.resolution_m) return absl::OkStatus();
  if (impl_->other.resolution == resolution_m) return absl::OkStatus();
  impl_->other = SecondIndex{};  // the old ones memory goes before the new one is built,
  malloc_trim(0);                // back to the system: a service asked for many resolutions.
  absl::StatusOr<SecondIndex> index = impl_->IndexedAt(resolution_m, options_.max_index_bytes);
  if (!index.ok()) return index.status();
  impl_->other = *std::move(index);
  return absl::OkStatus();
}

std::vector<VoxelMap::CrossedVoxel> VoxelMap::CrossedVoxels(const Eigen::Vector3d& origin_M,
                                                            const Eigen::Vector3d& direction_M,
                                                            double resolution_m) const {
  std::vector<CrossedVoxel> crossed;
  VisitCrossedVoxels(origin_M, direction_M, resolution_m, [&](CrossedVoxel& voxel) {
    crossed.push_back(std::move(voxel));
    return true;
  });
  return crossed;
}

void VoxelMap::VisitCrossedVoxels(const Eigen::Vector3d& origin_M,
                                  const Eigen::Vector3d& direction_M, double resolution_m,
                                  const std::function<bool(CrossedVoxel&)>& visit) const {
  const Impl& m = *impl_;
  if (m.points == 0) return;
  const bool other = resolution_m > 0 && resolution_m != options_.resolution_m;
  const double resolution = other ? resolution_m : options_.resolution_m;
  SecondIndex temporary;  // for a resolution IndexAt did not prepare.
  const absl::flat_hash_map<Key, std::vector<int>>* other_cells = nullptr;
  if (other) {
    if (m.other.resolution != resolution_m) {
      // A library caller's cast at a resolution IndexAt did not build: no memory limit here (the
      // service always calls IndexAt first).
      temporary = *m.IndexedAt(resolution_m, std::numeric_limits<uint64_t>::max());
    }
    other_cells = m.other.resolution == resolution_m ? &m.other.cells : &temporary.cells;
  }
  const Eigen::Vector3d d = direction_M.normalized();
  // Only the cells that can hold points: the points' bounds, widened to whole cells, in the box.
  const Eigen::Vector3d lo = (m.min_point.cast<double>() / resolution).array().floor() * resolution;
  const Eigen::Vector3d hi =
      ((m.max_point.cast<double>() / resolution).array().floor() + 1) * resolution;
  double t0 = 0, t1 = 0;
  if (!ClipToBox(origin_M, d, lo.cwiseMax(m.lo), hi.cwiseMin(m.hi), &t0, &t1)) return;
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(resolution / 2);
  CrossedVoxel voxel;
  Key last_brick = ~Key{0};  // no brick has this key: GridKey uses 63 bits.
  bool brick_occupied = false;
  WalkCells(origin_M, d, t0, t1, resolution, [&](const Cell& cell, double) {
    const Key key = KeyOf(cell);
    voxel.points.clear();
    if (other_cells != nullptr) {
      const auto found = other_cells->find(key);
      if (found == other_cells->end()) return true;
      for (int index : found->second) voxel.points.push_back({index, point(index)});
    } else {
      const Key brick = BrickOf(cell);  // a brick with no occupied voxel: passed by, cell by cell.
      if (brick != last_brick) {
        last_brick = brick;
        brick_occupied = m.bricks.contains(brick);
      }
      if (!brick_occupied) return true;
      const Voxel* found = m.Find(key);
      if (found == nullptr) return true;
      m.ForEachIndex(*found, [&](int index, const Eigen::Vector3f& p) {
        voxel.points.push_back({index, p});
      });
      std::sort(voxel.points.begin(), voxel.points.end(),
                [](const MapPoint& a, const MapPoint& b) { return a.index < b.index; });
    }
    voxel.center_M = CenterOf(cell, resolution);
    double enter = 0, exit = 0;
    ClipToBox(origin_M, d, voxel.center_M - half, voxel.center_M + half, &enter, &exit);
    voxel.t_enter = enter;
    return visit(voxel);
  });
}

std::vector<Eigen::Vector3d> VoxelMap::OccupiedVoxels(int min_points) const {
  std::vector<Key> keys;
  for (const auto& [key, voxel] : impl_->voxels) {
    if (static_cast<int>(voxel.points) >= min_points) keys.push_back(key);
  }
  std::sort(keys.begin(), keys.end());  // an order that does not depend on the hash table.
  std::vector<Eigen::Vector3d> centers;
  centers.reserve(keys.size());
  for (Key key : keys) {
    centers.push_back(CenterOf(geometry::CellOfGridKey(key), options_.resolution_m));
  }
  return centers;
}

namespace {

// Whether a cell may hold a point of a narrowing's tube and slab. A box whose centre lies off the
// tube's line by `off`, along the unit direction u across it, holds no point nearer the line than
// off - h |u|_1 (h: half the box's side; |u|_1 h is the box's reach along u); likewise along a
// slab's normal. `slack` covers a stored point's rounding outside its box.
class NarrowedCells {
 public:
  NarrowedCells(const VoxelMap::Narrowing& narrowing, double half_side, double slack)
      : half_side_(half_side), slack_(slack) {
    if (const auto& tube = narrowing.tube;
        tube && tube->origin_M.allFinite() && tube->direction_M.allFinite() &&
        tube->direction_M.norm() > 0 && std::isfinite(tube->radius)) {
      tube_ = *tube;
      tube_->direction_M.normalize();
    }
    if (const auto& slab = narrowing.slab;
        slab && slab->point_M.allFinite() && slab->normal_M.allFinite() &&
        slab->normal_M.norm() > 0 && std::isfinite(slab->half_width)) {
      slab_ = *slab;
      slab_->normal_M.normalize();
      slab_reach_ = slab_->half_width + half_side * slab_->normal_M.lpNorm<1>() + slack;
    }
  }

  bool MayHold(const Eigen::Vector3d& cell_center) const {
    if (tube_) {
      const Eigen::Vector3d w = cell_center - tube_->origin_M;
      const Eigen::Vector3d across = w - w.dot(tube_->direction_M) * tube_->direction_M;
      const double off = across.norm();  // off - h |across / off|_1 > radius, times off:
      if (off * off - half_side_ * across.lpNorm<1>() > (tube_->radius + slack_) * off)
        return false;
    }
    return !slab_ || std::abs(slab_->normal_M.dot(cell_center - slab_->point_M)) <= slab_reach_;
  }

 private:
  double half_side_, slack_;
  std::optional<VoxelMap::Narrowing::Tube> tube_;
  std::optional<VoxelMap::Narrowing::Slab> slab_;
  double slab_reach_ = 0;
};

}  // namespace

std::vector<VoxelMap::MapPoint> VoxelMap::PointsNear(const Eigen::Vector3d& center_M, double radius,
                                                     const Narrowing& narrowing) const {
  std::vector<MapPoint> found_points;
  const Impl& m = *impl_;
  if (m.points == 0 || !(radius >= 0) || !center_M.allFinite()) return found_points;
  const double resolution = options_.resolution_m;
  const Eigen::Vector3d reach = Eigen::Vector3d::Constant(radius);
  // Only cells that can hold points: within the points' bounds.
  const Cell low = CellOf((center_M - reach).cwiseMax(m.min_point.cast<double>()), resolution);
  const Cell high = CellOf((center_M + reach).cwiseMin(m.max_point.cast<double>()), resolution);
  const Eigen::Vector3f c = center_M.cast<float>();
  const float r2 = static_cast<float>(radius * radius);
  if ((high - low).minCoeff() < 0) return found_points;
  const Cell extent = high - low + Cell::Ones();
  if (static_cast<double>(extent.x()) * extent.y() * extent.z() >
      static_cast<double>(m.voxels.size())) {
    for (const auto& [key, voxel] : m.voxels) {  // a radius this large reads every voxel.
      m.ForEachIndex(voxel, [&](int index, const Eigen::Vector3f& p) {
        if ((p - c).squaredNorm() <= r2) found_points.push_back({index, p});
      });
    }
    return found_points;
  }
  // Only cells whose box comes within the radius: a ball about a voxel's centre spans five cells
  // an axis, but the sphere meets 27 or so of the 125 (the slack keeps a point on the sphere,
  // tested in float, from being culled with its cell).
  const double reach2 = radius * radius * (1 + 1e-5) + 1e-12;
  auto box_gap2 = [&](int axis, int64_t cell) {
    const double below = cell * resolution - center_M[axis];
    const double above = center_M[axis] - (cell + 1) * resolution;
    const double gap = std::max({0.0, below, above});
    return gap * gap;
  };
  // A stored point lies within a few float steps of its cell's box (BlockPoints).
  const double far = std::max(m.min_point.cwiseAbs().maxCoeff(), m.max_point.cwiseAbs().maxCoeff());
  const NarrowedCells narrowed(narrowing, 0.5 * resolution,
                               8 * std::numeric_limits<float>::epsilon() * far);
  std::vector<Key> keys;
  for (int64_t x = low.x(); x <= high.x(); ++x) {
    const double gx = box_gap2(0, x);
    if (gx > reach2) continue;
    for (int64_t y = low.y(); y <= high.y(); ++y) {
      const double gxy = gx + box_gap2(1, y);
      if (gxy > reach2) continue;
      for (int64_t z = low.z(); z <= high.z(); ++z) {
        const Cell cell(x, y, z);
        if (gxy + box_gap2(2, z) <= reach2 && narrowed.MayHold(CenterOf(cell, resolution))) {
          keys.push_back(KeyOf(cell));
        }
      }
    }
  }
  // Every point is written, and only those in the ball are kept (the next one overwrites the
  // others): a test whose outcome the processor cannot guess costs no branch.
  size_t kept = 0;
  m.ForEachBlockOf(
      keys, [&](uint64_t total) { found_points.resize(total); },
      [&](uint32_t b, const Block& block) {
        if (found_points.size() < kept + block.count) found_points.resize(kept + block.count);
        const BlockPoints decode(block, resolution);
        for (uint32_t slot = 0; slot < block.count; ++slot) {
          const Eigen::Vector3f p = decode(block.offsets[slot]);
          found_points[kept] = {static_cast<int>(b * kBlockPoints + slot), p};
          kept += (p - c).squaredNorm() <= r2;
        }
      });
  found_points.resize(kept);
  return found_points;
}

Eigen::Vector3f VoxelMap::point(int index) const {
  const Block& block = impl_->blocks[index / kBlockPoints];
  return BlockPoints(block, impl_->resolution)(block.offsets[index % kBlockPoints]);
}

Eigen::Vector3d VoxelMap::grid_origin() const { return impl_->lo; }

}  // namespace designate::perception
