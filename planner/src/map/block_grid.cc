// The arithmetic below copies OctoMap 1.9's (OcTreeBaseImpl.hxx, OccupancyOcTreeBase.hxx,
// math/Vector3.h) type for type, float where it uses float and double where it uses double, so
// that every key and every log-odds comes out the same. This file is built with
// -ffp-contract=off: a fused multiply-add would round differently from OctoMap's build.
#include "map/block_grid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "map/tree_key.h"

namespace dwa3d::map_internal {
namespace {

constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
constexpr int kTreeMaxVal = 32768;  // OcTree's tree_max_val (depth 16)

std::size_t Hash(std::uint64_t packed) {
  return static_cast<std::size_t>((packed * 0x9E3779B97F4A7C15ull) >> 20);
}

// OcTreeBaseImpl::coordToKeyChecked(double, key_type&).
// The magnitude checked first: OctoMap's int cast is undefined past 2^31 (tree_key.h).
inline bool CoordToKeyChecked(double resolution_factor, double coordinate, octomap::key_type* key) {
  if (!ScaledCoordinateFitsInt(resolution_factor, coordinate)) return false;
  const int scaled = static_cast<int>(std::floor(resolution_factor * coordinate)) + kTreeMaxVal;
  if (scaled >= 0 && static_cast<unsigned>(scaled) < 2u * kTreeMaxVal) {
    *key = static_cast<octomap::key_type>(scaled);
    return true;
  }
  return false;
}
// OcTreeBaseImpl::coordToKeyChecked(const point3d&, OcTreeKey&).
inline bool CoordToKeyChecked(double resolution_factor, const Point3f& p, octomap::OcTreeKey* key) {
  for (unsigned i = 0; i < 3; ++i) {
    if (!CoordToKeyChecked(resolution_factor, p.x[i], &(*key)[i])) return false;
  }
  return true;
}
// OcTreeBaseImpl::coordToKey(double): unchecked, the int wraps into key_type.
inline octomap::key_type CoordToKey(double resolution_factor, double coordinate) {
  return static_cast<octomap::key_type>(
      static_cast<int>(std::floor(resolution_factor * coordinate)) + kTreeMaxVal);
}
// OcTreeBaseImpl::keyToCoord(key_type).
inline double KeyToCoord(double resolution, octomap::key_type key) {
  return (double(static_cast<int>(key) - kTreeMaxVal) + 0.5) * resolution;
}
// Vector3::norm(): the squared length summed in float, the root in double.
inline double Norm(const float d[3]) {
  const float sq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  return std::sqrt(static_cast<double>(sq));
}
inline bool SameKey(const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

// OcTreeBaseImpl::computeRayKeys(origin, end, ray), split into its initialization phase
// (RayStart) and its incremental phase (RayWalk), which visits the keys instead of storing them.
struct RayLane {
  double t_max[3];
  double t_delta[3];
  double length;
  int key[3];  // current key (key_type arithmetic, kept in [0, 65536))
  int step[3];
  int key_end[3];
  std::uint64_t block_packed;  // the block `block` holds (a lookup cache for the walk)
  VoxelBlock* block;
};

// The initialization phase. Returns false when computeRayKeys would add no key (end out of range,
// or in the origin's voxel); otherwise the ray's first key is key_origin (the caller visits it).
inline bool RayStart(const TreeConstants& c, const Point3f& origin,
                     const octomap::OcTreeKey& key_origin, const Point3f& end, RayLane* lane) {
  octomap::OcTreeKey key_end;
  if (!CoordToKeyChecked(c.resolution_factor, end, &key_end)) return false;
  if (SameKey(key_origin, key_end)) return false;

  float direction[3] = {end.x[0] - origin.x[0], end.x[1] - origin.x[1], end.x[2] - origin.x[2]};
  const float length = static_cast<float>(Norm(direction));
  for (float& d : direction) d /= length;
  lane->length = length;  // float, compared as double (as `dist_from_origin > length`)
  for (unsigned i = 0; i < 3; ++i) {
    lane->key[i] = key_origin[i];
    lane->key_end[i] = key_end[i];
    if (direction[i] > 0.0) {
      lane->step[i] = 1;
    } else if (direction[i] < 0.0) {
      lane->step[i] = -1;
    } else {
      lane->step[i] = 0;
    }
    if (lane->step[i] != 0) {
      double voxel_border = KeyToCoord(c.resolution, key_origin[i]);
      voxel_border += static_cast<float>(lane->step[i] * c.resolution * 0.5);
      lane->t_max[i] = (voxel_border - origin.x[i]) / direction[i];
      lane->t_delta[i] = c.resolution / std::fabs(direction[i]);
    } else {
      lane->t_max[i] = std::numeric_limits<double>::max();
      lane->t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  return true;
}

// The incremental phase for one ray, its state in registers (no lane memory): visit(k0, k1, k2)
// for each key added after key_origin.
template <class Visit>
inline void RayWalk(const RayLane& start, Visit&& visit) {
  double t0 = start.t_max[0], t1 = start.t_max[1], t2 = start.t_max[2];
  const double d0 = start.t_delta[0], d1 = start.t_delta[1], d2 = start.t_delta[2];
  const double length = start.length;
  int k0 = start.key[0], k1 = start.key[1], k2 = start.key[2];
  const int s0 = start.step[0], s1 = start.step[1], s2 = start.step[2];
  const int e0 = start.key_end[0], e1 = start.key_end[1], e2 = start.key_end[2];
  while (true) {
    const bool x_lt_y = t0 < t1;
    const bool along_x = x_lt_y & (t0 < t2);
    const bool along_y = !x_lt_y & (t1 < t2);
    const bool along_z = !(along_x | along_y);
    t0 = along_x ? t0 + d0 : t0;
    t1 = along_y ? t1 + d1 : t1;
    t2 = along_z ? t2 + d2 : t2;
    k0 = (k0 + (along_x ? s0 : 0)) & 0xFFFF;
    k1 = (k1 + (along_y ? s1 : 0)) & 0xFFFF;
    k2 = (k2 + (along_z ? s2 : 0)) & 0xFFFF;
    if ((k0 == e0) & (k1 == e1) & (k2 == e2)) return;
    const double m01 = t1 < t0 ? t1 : t0;  // std::min(std::min(t0, t1), t2), by value
    const double dist_from_origin = t2 < m01 ? t2 : m01;
    if (dist_from_origin > length) return;
    visit(k0, k1, k2);
  }
}

inline void SetBits(const TreeConstants& c, VoxelBlock* b, std::size_t row, std::uint64_t bit,
                    float v) {
  auto put = [bit](std::uint64_t& word, bool on) { word = on ? (word | bit) : (word & ~bit); };
  put(b->occupied[row], v >= c.occupancy_log);
  put(b->at_min[row], v <= c.clamp_min_log);
  put(b->at_max[row], v >= c.clamp_max_log);
}

// updateNode(key, log_odds_update) on one voxel: the early abort at the clamping thresholds
// (updateNode; from the at_min / at_max bits, equal to its float comparisons), else a new node
// starts at 0 (OcTreeNode()), then add and clamp (updateNodeLogOdds). Returns true when the voxel
// changed.
inline bool UpdateVoxel(const TreeConstants& c, VoxelBlock* b, int row, int lx, float update) {
  const std::uint64_t bit = std::uint64_t{1} << lx;
  const auto r = static_cast<std::size_t>(row);
  float& v = b->log_odds[VoxelIndex(row, lx)];
  float value;
  if (b->known[r] & bit) {
    if ((update >= 0 && (b->at_max[r] & bit)) || (update <= 0 && (b->at_min[r] & bit))) {
      return false;
    }
    value = v;
  } else {
    value = 0.0f;
    b->known[r] |= bit;
  }
  value += update;
  if (value < c.clamp_min_log) {
    value = c.clamp_min_log;
  } else if (value > c.clamp_max_log) {
    value = c.clamp_max_log;
  }
  v = value;
  SetBits(c, b, r, bit, value);
  b->dirty[r] |= bit;
  return true;
}

}  // namespace

// ---- BlockGrid ---------------------------------------------------------------------------------

BlockGrid::BlockGrid() { Clear(); }

void BlockGrid::Clear() {
  blocks_.clear();
  dirty_blocks_.clear();
  slot_key_.assign(1024, kEmpty);
  slot_block_.assign(1024, nullptr);
  slot_mask_ = 1023;
}

const VoxelBlock* BlockGrid::Find(std::uint64_t packed) const {
  for (std::size_t s = Hash(packed) & slot_mask_;; s = (s + 1) & slot_mask_) {
    if (slot_key_[s] == packed) return slot_block_[s];
    if (slot_key_[s] == kEmpty) return nullptr;
  }
}

VoxelBlock* BlockGrid::Find(std::uint64_t packed) {
  return const_cast<VoxelBlock*>(static_cast<const BlockGrid*>(this)->Find(packed));
}

void BlockGrid::Grow() {
  const std::size_t n = slot_key_.size() * 2;
  slot_key_.assign(n, kEmpty);
  slot_block_.assign(n, nullptr);
  slot_mask_ = n - 1;
  for (const auto& b : blocks_) {
    const std::uint64_t packed = PackBlock(b->bx, b->by, b->bz);
    std::size_t s = Hash(packed) & slot_mask_;
    while (slot_key_[s] != kEmpty) s = (s + 1) & slot_mask_;
    slot_key_[s] = packed;
    slot_block_[s] = b.get();
  }
}

VoxelBlock* BlockGrid::FindOrCreate(const octomap::OcTreeKey& key) {
  const std::uint64_t packed = BlockOf(key);
  std::size_t s = Hash(packed) & slot_mask_;
  for (;; s = (s + 1) & slot_mask_) {
    if (slot_key_[s] == packed) return slot_block_[s];
    if (slot_key_[s] == kEmpty) break;
  }
  auto block = std::make_unique<VoxelBlock>();
  block->known.fill(0);
  block->occupied.fill(0);
  block->at_min.fill(0);
  block->at_max.fill(0);
  block->dirty.fill(0);
  block->seen.fill(0);
  block->end_seen.fill(0);
  block->bx = static_cast<std::uint16_t>(key[0] >> kBlockShiftX);
  block->by = static_cast<std::uint16_t>(key[1] >> kBlockShiftYZ);
  block->bz = static_cast<std::uint16_t>(key[2] >> kBlockShiftYZ);
  VoxelBlock* raw = block.get();
  blocks_.push_back(std::move(block));
  slot_key_[s] = packed;
  slot_block_[s] = raw;
  if (2 * blocks_.size() > slot_key_.size()) Grow();  // load factor at most 1/2
  return raw;
}

bool BlockGrid::LogOdds(const octomap::OcTreeKey& key, float* log_odds) const {
  const VoxelBlock* b = Find(BlockOf(key));
  if (b == nullptr) return false;
  const int row = RowOf(key), lx = LxOf(key);
  if (!((b->known[static_cast<std::size_t>(row)] >> lx) & 1u)) return false;
  *log_odds = b->log_odds[VoxelIndex(row, lx)];
  return true;
}

int BlockGrid::State(const octomap::OcTreeKey& key) const {
  const VoxelBlock* b = Find(BlockOf(key));
  if (b == nullptr) return 0;
  const auto row = static_cast<std::size_t>(RowOf(key));
  const int lx = LxOf(key);
  if (!((b->known[row] >> lx) & 1u)) return 0;
  return ((b->occupied[row] >> lx) & 1u) ? 2 : 1;
}

void BlockGrid::Set(const octomap::OcTreeKey& key, float log_odds, const TreeConstants& c,
                    bool dirty) {
  VoxelBlock* b = FindOrCreate(key);
  const auto row = static_cast<std::size_t>(RowOf(key));
  const int lx = LxOf(key);
  const std::uint64_t bit = std::uint64_t{1} << lx;
  b->log_odds[VoxelIndex(RowOf(key), lx)] = log_odds;
  b->known[row] |= bit;
  SetBits(c, b, row, bit, log_odds);
  if (dirty) {
    b->dirty[row] |= bit;
    ListDirty(b);
  }
}

std::size_t BlockGrid::KnownCount() const {
  std::size_t n = 0;
  for (const auto& b : blocks_) {
    for (std::uint64_t w : b->known) n += static_cast<std::size_t>(__builtin_popcountll(w));
  }
  return n;
}

std::size_t BlockGrid::OccupiedCount() const {
  std::size_t n = 0;
  for (const auto& b : blocks_) {
    for (std::uint64_t w : b->occupied) n += static_cast<std::size_t>(__builtin_popcountll(w));
  }
  return n;
}

void BlockGrid::BlockedBits(const octomap::OcTreeKey& lo, const std::array<int, 3>& size,
                            bool unknown_is_obstacle, std::vector<std::uint64_t>* bits) const {
  const long sx = std::max(0, size[0]), sy = std::max(0, size[1]), sz = std::max(0, size[2]);
  const std::size_t n = static_cast<std::size_t>(sx * sy * sz);
  bits->assign((n + 63) / 64, 0);
  if (n == 0) return;
  std::uint64_t* out = bits->data();
  const std::uint64_t unknown_word = unknown_is_obstacle ? ~std::uint64_t{0} : 0;
  const long key_end = 2L * kTreeMaxVal;
  const long bx0 = lo[0] >> kBlockShiftX;
  const long nbx = ((lo[0] + sx - 1) >> kBlockShiftX) - bx0 + 1;
  const int shift = lo[0] & 63;  // the box's first voxel within block bx0's rows
  // The blocks along x for the current (y, z) block row, and one row's words (+1 spare).
  std::vector<const VoxelBlock*> row_blocks(static_cast<std::size_t>(nbx));
  std::vector<std::uint64_t> row(static_cast<std::size_t>(nbx) + 1, 0);
  long cached_by = -1, cached_bz = -1;
  std::size_t i0 = 0;  // output bit of the current row's first voxel
  for (long z = 0; z < sz; ++z) {
    const long kz = lo[2] + z;
    for (long y = 0; y < sy; ++y, i0 += static_cast<std::size_t>(sx)) {
      const long ky = lo[1] + y;
      const bool row_in_range = ky < key_end && kz < key_end;
      if (row_in_range &&
          ((ky >> kBlockShiftYZ) != cached_by || (kz >> kBlockShiftYZ) != cached_bz)) {
        cached_by = ky >> kBlockShiftYZ;
        cached_bz = kz >> kBlockShiftYZ;
        for (long j = 0; j < nbx; ++j) {
          const long bx = bx0 + j;
          row_blocks[static_cast<std::size_t>(j)] =
              bx < static_cast<long>(kBlocksX)
                  ? Find(PackBlock(static_cast<std::uint32_t>(bx),
                                   static_cast<std::uint32_t>(cached_by),
                                   static_cast<std::uint32_t>(cached_bz)))
                  : nullptr;
        }
      }
      const auto r = static_cast<std::size_t>((ky & 7) | ((kz & 7) << 3));
      bool any = false;
      for (long j = 0; j < nbx; ++j) {
        const VoxelBlock* b = row_in_range ? row_blocks[static_cast<std::size_t>(j)] : nullptr;
        const std::uint64_t w =
            b != nullptr ? (b->occupied[r] | (unknown_word & ~b->known[r])) : unknown_word;
        row[static_cast<std::size_t>(j)] = w;
        any |= w != 0;
      }
      if (!any) continue;
      // Copy bits [shift, shift + sx) of `row` to output bits [i0, i0 + sx).
      for (long k = 0; k < sx; k += 64) {
        const long src = shift + k;
        const auto sw = static_cast<std::size_t>(src >> 6);
        const int so = static_cast<int>(src & 63);
        std::uint64_t w = row[sw] >> so;
        if (so != 0) w |= row[sw + 1] << (64 - so);
        const long len = std::min<long>(64, sx - k);
        if (len < 64) w &= (std::uint64_t{1} << len) - 1;
        const std::size_t dst = i0 + static_cast<std::size_t>(k);
        const int doff = static_cast<int>(dst & 63);
        out[dst >> 6] |= w << doff;
        if (doff != 0 && doff + len > 64) out[(dst >> 6) + 1] |= w >> (64 - doff);
      }
    }
  }
}

// ---- ScanInserter ------------------------------------------------------------------------------

std::size_t ScanInserter::Insert(const TreeConstants& c, const std::vector<Point3f>& cloud,
                                 const Point3f& origin, double maxrange, BlockGrid* grid) {
  if (++epoch_ == 0) {  // wrapped: no block may think its stale marks are current
    for (const auto& b : grid->blocks()) b->mark_epoch = 0;
    epoch_ = 1;
  }
  const std::uint32_t epoch = epoch_;
  auto block_for = [&](const octomap::OcTreeKey& k) {
    VoxelBlock* b = grid->FindOrCreate(k);
    if (b->mark_epoch != epoch) {
      b->seen.fill(0);
      b->end_seen.fill(0);
      b->mark_epoch = epoch;
    }
    return b;
  };
  VoxelBlock* last_block = nullptr;
  std::uint64_t last_packed = kEmpty;
  auto cached_block_for = [&](const octomap::OcTreeKey& k) {
    const std::uint64_t packed = BlockOf(k);
    if (packed != last_packed) {
      last_block = block_for(k);
      last_packed = packed;
    }
    return last_block;
  };

  // computeDiscreteUpdate: each end point to its voxel centre (coordToKey, keyToCoord), each
  // voxel once; then computeUpdate's classification of each centre: within maxrange, a free ray
  // to it and its voxel occupied (occupied wins over free: marked before any free walk); beyond,
  // a free ray to origin + direction * maxrange. Duplicates of an end point have its centre, hence
  // its class: deduplicating within each class is deduplicating them all. In-range end points
  // are deduplicated with the grid's end_seen bits, the others in a small hash set.
  std::size_t cap = 1024;
  while (cap < 2 * cloud.size()) cap *= 2;
  if (end_table_.size() < cap) {
    end_table_.assign(cap, EndSlot{});
    end_gen_ = 0;
  }
  if (++end_gen_ == 0) {
    std::fill(end_table_.begin(), end_table_.end(), EndSlot{});
    end_gen_ = 1;
  }
  const std::size_t table_mask = end_table_.size() - 1;
  ray_ends_.clear();
  hits_.clear();
  for (const Point3f& p : cloud) {
    const octomap::OcTreeKey k(CoordToKey(c.resolution_factor, p.x[0]),
                               CoordToKey(c.resolution_factor, p.x[1]),
                               CoordToKey(c.resolution_factor, p.x[2]));
    // keyToCoord(OcTreeKey): each coordinate rounded to float.
    const Point3f centre{{static_cast<float>(KeyToCoord(c.resolution, k[0])),
                          static_cast<float>(KeyToCoord(c.resolution, k[1])),
                          static_cast<float>(KeyToCoord(c.resolution, k[2]))}};
    const float d[3] = {centre.x[0] - origin.x[0], centre.x[1] - origin.x[1],
                        centre.x[2] - origin.x[2]};
    const double norm = Norm(d);
    if (maxrange < 0.0 || norm <= maxrange) {
      VoxelBlock* b = cached_block_for(k);
      std::uint64_t& end_seen = b->end_seen[static_cast<std::size_t>(RowOf(k))];
      const std::uint64_t end_bit = std::uint64_t{1} << LxOf(k);
      if (end_seen & end_bit) continue;
      end_seen |= end_bit;
      ray_ends_.push_back(centre);
      octomap::OcTreeKey ko;
      if (CoordToKeyChecked(c.resolution_factor, centre, &ko)) {
        VoxelBlock* bo = cached_block_for(ko);
        std::uint64_t& seen = bo->seen[static_cast<std::size_t>(RowOf(ko))];
        const std::uint64_t bit = std::uint64_t{1} << LxOf(ko);
        if (!(seen & bit)) {  // before any free walk, seen means occupied
          seen |= bit;
          hits_.push_back(ko);
        }
      }
      continue;
    }
    const std::uint64_t packed =
        std::uint64_t{k[0]} | (std::uint64_t{k[1]} << 16) | (std::uint64_t{k[2]} << 32);
    bool fresh = true;
    for (std::size_t s = Hash(packed) & table_mask;; s = (s + 1) & table_mask) {
      EndSlot& slot = end_table_[s];
      if (slot.gen != end_gen_) {
        slot.gen = end_gen_;
        slot.key = packed;
        break;
      }
      if (slot.key == packed) {
        fresh = false;
        break;
      }
    }
    if (!fresh) continue;
    // (p - origin).normalized(), then origin + direction * (float) maxrange.
    float dir[3] = {d[0], d[1], d[2]};
    const double len = Norm(dir);
    if (len > 0) {
      for (float& v : dir) v /= static_cast<float>(len);
    }
    const float range = static_cast<float>(maxrange);
    ray_ends_.push_back(Point3f{{origin.x[0] + dir[0] * range, origin.x[1] + dir[1] * range,
                                 origin.x[2] + dir[2] * range}});
  }

  std::size_t updated = 0;
  // A free voxel: updated once per scan, unless it is one of the scan's occupied voxels.
  auto visit_free = [&](RayLane* lane, int kx, int ky, int kz) {
    const std::uint64_t packed = PackBlock(static_cast<std::uint32_t>(kx >> kBlockShiftX),
                                           static_cast<std::uint32_t>(ky >> kBlockShiftYZ),
                                           static_cast<std::uint32_t>(kz >> kBlockShiftYZ));
    if (packed != lane->block_packed) {
      lane->block = block_for(octomap::OcTreeKey(static_cast<octomap::key_type>(kx),
                                                 static_cast<octomap::key_type>(ky),
                                                 static_cast<octomap::key_type>(kz)));
      lane->block_packed = packed;
    }
    VoxelBlock* b = lane->block;
    const int row = (ky & 7) | ((kz & 7) << 3), lx = kx & 63;
    std::uint64_t& seen = b->seen[static_cast<std::size_t>(row)];
    const std::uint64_t bit = std::uint64_t{1} << lx;
    if (seen & bit) return;  // occupied this scan, or already updated as free
    seen |= bit;
    if (UpdateVoxel(c, b, row, lx, c.miss_log)) {
      grid->ListDirty(b);
      ++updated;
    }
  };
  octomap::OcTreeKey key_origin;
  if (CoordToKeyChecked(c.resolution_factor, origin, &key_origin)) {
    RayLane lane;
    for (const Point3f& e : ray_ends_) {
      if (!RayStart(c, origin, key_origin, e, &lane)) continue;
      lane.block_packed = kEmpty;
      visit_free(&lane, key_origin[0], key_origin[1], key_origin[2]);
      RayWalk(lane, [&](int kx, int ky, int kz) { visit_free(&lane, kx, ky, kz); });
    }
  }
  for (const octomap::OcTreeKey& k : hits_) {
    VoxelBlock* b = block_for(k);
    if (UpdateVoxel(c, b, RowOf(k), LxOf(k), c.hit_log)) {
      grid->ListDirty(b);
      ++updated;
    }
  }
  return updated;
}

}  // namespace dwa3d::map_internal
