#include "dwa3d/map/occupancy_map.h"

#include <octomap/AbstractOcTree.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "dwa3d/map/octree_access.h"
#include "map/block_grid.h"
#include "map/tree_key.h"

namespace dwa3d {

// The grid beside the tree (kFast only; kOctomap leaves it empty and reads the tree): it holds
// every voxel's log-odds and is ahead of the tree by its dirty voxels (tree_stale).
struct OccupancyMap::Mirror {
  map_internal::BlockGrid grid;
  map_internal::ScanInserter inserter;
  map_internal::TreeConstants consts;
  std::vector<map_internal::Point3f> cloud_W;               // scratch: one scan's end points
  std::vector<std::pair<std::uint64_t, float>> sync_batch;  // scratch: (Morton code, log-odds)
  std::mutex sync_mutex;
  std::atomic<bool> tree_stale{false};
};

namespace {

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// 16 bits spread to every third bit.
std::uint64_t Spread3(std::uint64_t v) {
  v = (v | (v << 32)) & 0x0000FFFF0000FFFFull;  // (only 16 bits: the first mask is a no-op)
  v = (v | (v << 16)) & 0x00FF0000FF0000FFull;
  v = (v | (v << 8)) & 0xF00F00F00F00F00Full;
  v = (v | (v << 4)) & 0x30C30C30C30C30C3ull;
  v = (v | (v << 2)) & 0x9249249249249249ull;
  return v;
}
// Morton code whose 3-bit group at depth d (from the root) is OctoMap's child index there
// (computeChildIdx: x in bit 0, y in bit 1, z in bit 2), so sorting groups keys by subtree.
std::uint64_t Morton(const octomap::OcTreeKey& k) {
  return Spread3(k[0]) | (Spread3(k[1]) << 1) | (Spread3(k[2]) << 2);
}
octomap::OcTreeKey Unmorton(std::uint64_t m) {
  auto compact = [](std::uint64_t v) {
    v &= 0x9249249249249249ull;
    v = (v | (v >> 2)) & 0x30C30C30C30C30C3ull;
    v = (v | (v >> 4)) & 0xF00F00F00F00F00Full;
    v = (v | (v >> 8)) & 0x00FF0000FF0000FFull;
    v = (v | (v >> 16)) & 0x0000FFFF0000FFFFull;
    return static_cast<octomap::key_type>(v);
  };
  return octomap::OcTreeKey(compact(m), compact(m >> 1), compact(m >> 2));
}

using Batch = std::vector<std::pair<std::uint64_t, float>>;

// setNodeValueRecurs for many leaves in one descent: `node` at `depth` holds the leaves
// [begin, end) (sorted by Morton code). Each node is entered once, created or expanded as
// setNodeValueRecurs would (a pruned leaf is expanded, a missing child created), and pruned or
// given its children's maximum after all its leaves are set, which is what the last of a series
// of setNodeValue calls through it would leave: the same leaves, the same pruning.
void SetLeaves(octomap::OcTree& tree, octomap::OcTreeNode* node, bool node_just_created,
               unsigned depth, Batch::const_iterator begin, Batch::const_iterator end) {
  const unsigned tree_depth = tree.getTreeDepth();
  if (depth == tree_depth) {
    node->setLogOdds(begin->second);  // one leaf: the dirty keys are distinct
    return;
  }
  const unsigned shift = 3 * (tree_depth - 1 - depth);
  for (auto it = begin; it != end;) {
    const auto pos = static_cast<unsigned>((it->first >> shift) & 7u);
    auto group_end = it;
    while (group_end != end && ((group_end->first >> shift) & 7u) == pos) ++group_end;
    bool created = false;
    if (!tree.nodeChildExists(node, pos)) {
      if (!tree.nodeHasChildren(node) && !node_just_created) {
        tree.expandNode(node);
      } else {
        tree.createNodeChild(node, pos);
        created = true;
      }
    }
    SetLeaves(tree, tree.getNodeChild(node, pos), created, depth + 1, it, group_end);
    it = group_end;
  }
  if (!tree.pruneNode(node)) node->updateOccupancyChildren();
}

octomap::point3d ToOcto(const Eigen::Vector3d& v) {
  return octomap::point3d(static_cast<float>(v.x()), static_cast<float>(v.y()),
                          static_cast<float>(v.z()));
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

const char* ToString(MapInsertion m) {
  switch (m) {
    case MapInsertion::kFast:
      return "fast";
    case MapInsertion::kOctomap:
      return "octomap";
  }
  return "?";
}

bool ParseMapInsertion(const std::string& text, MapInsertion* out) {
  for (MapInsertion m : {MapInsertion::kFast, MapInsertion::kOctomap}) {
    if (text == ToString(m)) {
      *out = m;
      return true;
    }
  }
  return false;
}

ValidationReport OccupancyMapParams::Validate() const {
  ValidationReport r = RangeReport(*this);
  if (r.ok() && !(occupancy_threshold > clamp_min && occupancy_threshold < clamp_max)) {
    r.Error("occupancy_threshold", "must lie between clamp_min and clamp_max");
  }
  if (insertion != MapInsertion::kFast && insertion != MapInsertion::kOctomap) {
    r.Error("insertion", "must be fast or octomap");
  }
  return r;
}

OccupancyMap::OccupancyMap(const OccupancyMapParams& params) : params_(params) {
  const ValidationReport report = params_.Validate();
  if (!report.ok()) throw std::invalid_argument(report.Summary("invalid OccupancyMapParams"));
  tree_ = std::make_unique<octomap::OcTree>(params_.resolution_m);
  mirror_ = std::make_unique<Mirror>();
  ApplyParams();
}

OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;
OccupancyMap::~OccupancyMap() = default;

void OccupancyMap::ApplyParams() {
  tree_->setProbHit(params_.prob_hit);
  tree_->setProbMiss(params_.prob_miss);
  tree_->setClampingThresMin(params_.clamp_min);
  tree_->setClampingThresMax(params_.clamp_max);
  tree_->setOccupancyThres(params_.occupancy_threshold);
  map_internal::TreeConstants& c = mirror_->consts;
  c.resolution = tree_->getResolution();
  c.resolution_factor = 1. / c.resolution;  // as OcTreeBaseImpl::setResolution
  c.hit_log = tree_->getProbHitLog();
  c.miss_log = tree_->getProbMissLog();
  c.clamp_min_log = tree_->getClampingThresMinLog();
  c.clamp_max_log = tree_->getClampingThresMaxLog();
  c.occupancy_log = tree_->getOccupancyThresLog();
}

void OccupancyMap::SyncTree() const {
  if (!mirror_->tree_stale.load(std::memory_order_acquire)) return;
  std::lock_guard<std::mutex> lock(mirror_->sync_mutex);
  if (!mirror_->tree_stale.load(std::memory_order_relaxed)) return;
  // The dirty voxels, each once, as setNodeValue(key, value) calls would set them (updateNode
  // and setNodeValue leave the same tree for the same leaf values: see SetLeaves), in one descent.
  Batch& batch = mirror_->sync_batch;
  batch.clear();
  const map_internal::TreeConstants& c = mirror_->consts;
  mirror_->grid.DrainDirty([&](const octomap::OcTreeKey& key, float log_odds) {
    // setNodeValue's clamp (a no-op here: the grid's values are clamped).
    batch.emplace_back(Morton(key), std::min(std::max(log_odds, c.clamp_min_log), c.clamp_max_log));
  });
  if (!batch.empty()) {
    std::sort(batch.begin(), batch.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    auto first = batch.cbegin();
    if (tree_->getRoot() == nullptr) {  // the root can only be made through the tree's own calls
      tree_->setNodeValue(Unmorton(first->first), first->second, /*lazy_eval=*/false);
      ++first;
    }
    if (first != batch.cend()) SetLeaves(*tree_, tree_->getRoot(), false, 0, first, batch.cend());
  }
  mirror_->tree_stale.store(false, std::memory_order_release);
}

void OccupancyMap::SetVoxel(const octomap::OcTreeKey& key, float log_odds) {
  if (params_.insertion == MapInsertion::kOctomap) {
    tree_->setNodeValue(key, log_odds);
    return;
  }
  const map_internal::TreeConstants& c = mirror_->consts;
  log_odds = std::min(std::max(log_odds, c.clamp_min_log), c.clamp_max_log);  // as setNodeValue
  mirror_->grid.Set(key, log_odds, c, /*dirty=*/true);
  mirror_->tree_stale.store(true, std::memory_order_release);
}

void OccupancyMap::RebuildGrid() {
  map_internal::BlockGrid& grid = mirror_->grid;
  grid.Clear();
  const map_internal::TreeConstants& c = mirror_->consts;
  const unsigned depth = tree_->getTreeDepth();
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey lo = it.getIndexKey();
    const unsigned n = 1u << (depth - it.getDepth());
    const float v = it->getLogOdds();
    for (unsigned z = 0; z < n; ++z) {
      for (unsigned y = 0; y < n; ++y) {
        for (unsigned x = 0; x < n; ++x) {
          grid.Set(octomap::OcTreeKey(static_cast<octomap::key_type>(lo[0] + x),
                                      static_cast<octomap::key_type>(lo[1] + y),
                                      static_cast<octomap::key_type>(lo[2] + z)),
                   v, c, false);
        }
      }
    }
  }
}

void internal::OcTreeAccess::SetDenseWalkLimit(OccupancyMap& map, std::size_t voxels) {
  if (map.mirror_) map.mirror_->inserter.dense_limit_voxels = voxels;
}

void internal::OcTreeAccess::SetWideWalks(OccupancyMap& map, bool on) {
  if (map.mirror_) map.mirror_->inserter.wide_walks = on;
}

bool internal::OcTreeAccess::WideWalksSupported() { return map_internal::WideWalksSupported(); }

bool OccupancyMap::KeyOf(const Eigen::Vector3d& p_W, octomap::OcTreeKey* key) const {
  return map_internal::TreeKeyChecked(*tree_, p_W, key);
}

InsertStats OccupancyMap::InsertScan(const std::vector<Eigen::Vector3f>& points_S,
                                     const Eigen::Isometry3d& X_WS,
                                     std::vector<octomap::OcTreeKey>* hit_in_free) {
  InsertStats stats;
  if (hit_in_free) hit_in_free->clear();
  const Eigen::Vector3d origin_W = X_WS.translation();
  octomap::OcTreeKey origin_key;
  if (!X_WS.matrix().allFinite() || !KeyOf(origin_W, &origin_key)) {
    stats.dropped_nonfinite = points_S.size();
    return stats;
  }
  const bool fast = params_.insertion == MapInsertion::kFast;
  const double key_factor = 1.0 / tree_->getResolution();  // as TreeKeyChecked's
  std::vector<map_internal::Point3f>& cloud_W = mirror_->cloud_W;
  octomap::Pointcloud cloud;
  if (fast) {
    // The loop below, a block of points at a time (the same points, the same floats).
    cloud_W.resize(points_S.size());
    map_internal::CloudCounts counts;
    cloud_W.resize(map_internal::CloudToWorld(points_S, X_WS, origin_W, key_factor,
                                              params_.max_range_m, mirror_->inserter.wide_walks,
                                              cloud_W.data(), &counts));
    stats.inserted = counts.inserted;
    stats.dropped_nonfinite = counts.dropped_nonfinite;
    stats.dropped_out_of_key_range = counts.dropped_out_of_key_range;
    stats.beyond_max_range = counts.beyond_max_range;
  } else {
    cloud.reserve(points_S.size());
    map_internal::ForEachPointInW(points_S, X_WS, key_factor, &stats.dropped_nonfinite,
                                  &stats.dropped_out_of_key_range, [&](const Eigen::Vector3d& p_W) {
                                    if ((p_W - origin_W).norm() > params_.max_range_m)
                                      ++stats.beyond_max_range;
                                    cloud.push_back(ToOcto(p_W));
                                    ++stats.inserted;
                                  });
  }
  const octomap::point3d o = ToOcto(origin_W);
  if (fast) {
    if (mirror_->inserter.Insert(mirror_->consts, cloud_W, {{o.x(), o.y(), o.z()}},
                                 params_.max_range_m, params_.discretize, &mirror_->grid) > 0) {
      mirror_->tree_stale.store(true, std::memory_order_release);
    }
    if (hit_in_free) *hit_in_free = mirror_->inserter.hit_in_free();
  } else if (!hit_in_free) {
    tree_->insertPointCloud(cloud, o, params_.max_range_m, /*lazy_eval=*/false, params_.discretize);
  } else {
    // insertPointCloud's own steps (OctoMap 1.9), with the scan's occupied voxels read between
    // its update's computation and its application.
    octomap::KeySet free_cells, occupied_cells;
    if (params_.discretize) {
      tree_->computeDiscreteUpdate(cloud, o, free_cells, occupied_cells, params_.max_range_m);
    } else {
      tree_->computeUpdate(cloud, o, free_cells, occupied_cells, params_.max_range_m);
    }
    for (const octomap::OcTreeKey& k : occupied_cells) {
      const octomap::OcTreeNode* node = tree_->search(k);
      if (node && node->getLogOdds() <= tree_->getClampingThresMinLog()) hit_in_free->push_back(k);
    }
    for (const octomap::OcTreeKey& k : free_cells) tree_->updateNode(k, false, /*lazy_eval=*/false);
    for (const octomap::OcTreeKey& k : occupied_cells) {
      tree_->updateNode(k, true, /*lazy_eval=*/false);
    }
  }
  if (hit_in_free) {
    std::sort(hit_in_free->begin(), hit_in_free->end(),
              [](const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
                return std::tie(a[0], a[1], a[2]) < std::tie(b[0], b[1], b[2]);
              });
  }
  return stats;
}

Occupancy OccupancyMap::occupancy(const Eigen::Vector3d& p_W) const {
  octomap::OcTreeKey key;
  if (!KeyOf(p_W, &key)) return Occupancy::kUnknown;
  return OccupancyAt(key);
}

Occupancy OccupancyMap::OccupancyAt(const octomap::OcTreeKey& key) const {
  if (params_.insertion == MapInsertion::kOctomap) {  // the reference reading
    const octomap::OcTreeNode* node = tree_->search(key);
    if (!node) return Occupancy::kUnknown;
    return tree_->isNodeOccupied(node) ? Occupancy::kOccupied : Occupancy::kFree;
  }
  switch (mirror_->grid.State(key)) {
    case 1:
      return Occupancy::kFree;
    case 2:
      return Occupancy::kOccupied;
    default:
      return Occupancy::kUnknown;
  }
}

bool OccupancyMap::LogOddsAt(const octomap::OcTreeKey& key, float* log_odds) const {
  if (params_.insertion == MapInsertion::kFast) return mirror_->grid.LogOdds(key, log_odds);
  const octomap::OcTreeNode* node = tree_->search(key);
  if (node == nullptr) return false;
  *log_odds = node->getLogOdds();
  return true;
}

void OccupancyMap::BlockedBits(const octomap::OcTreeKey& lo, const std::array<int, 3>& size,
                               bool unknown_is_obstacle, std::vector<std::uint64_t>* bits) const {
  if (params_.insertion == MapInsertion::kFast) {
    mirror_->grid.BlockedBits(lo, size, unknown_is_obstacle, bits);
    return;
  }
  // The reference: one tree search per voxel.
  const std::size_t n = static_cast<std::size_t>(std::max(0, size[0])) *
                        static_cast<std::size_t>(std::max(0, size[1])) *
                        static_cast<std::size_t>(std::max(0, size[2]));
  bits->assign((n + 63) / 64, 0);
  const long key_end = 2L * (1L << (tree_->getTreeDepth() - 1));  // 2 tree_max_val
  std::size_t i = 0;
  for (int z = 0; z < size[2]; ++z) {
    for (int y = 0; y < size[1]; ++y) {
      for (int x = 0; x < size[0]; ++x, ++i) {
        const long kx = lo[0] + x, ky = lo[1] + y, kz = lo[2] + z;
        Occupancy o = Occupancy::kUnknown;
        if (kx < key_end && ky < key_end && kz < key_end) {
          o = OccupancyAt(octomap::OcTreeKey(static_cast<octomap::key_type>(kx),
                                             static_cast<octomap::key_type>(ky),
                                             static_cast<octomap::key_type>(kz)));
        }
        if (o == Occupancy::kOccupied || (o == Occupancy::kUnknown && unknown_is_obstacle)) {
          (*bits)[i / 64] |= std::uint64_t{1} << (i % 64);
        }
      }
    }
  }
}

bool OccupancyMap::SetOccupied(const Eigen::Vector3d& p_W) {
  octomap::OcTreeKey key;
  if (!KeyOf(p_W, &key)) return false;
  SetVoxel(key, tree_->getClampingThresMaxLog());
  return true;
}

bool OccupancyMap::SetFree(const Eigen::Vector3d& p_W) {
  octomap::OcTreeKey key;
  if (!KeyOf(p_W, &key)) return false;
  SetVoxel(key, tree_->getClampingThresMinLog());
  return true;
}

std::size_t OccupancyMap::MarkFreeIfUnknown(const Eigen::Vector3d& axis_W, double radius_m,
                                            double z_min_m, double z_max_m) {
  return MarkCylinderFree(axis_W, radius_m, z_min_m, z_max_m, /*occupied_too=*/false);
}

std::size_t OccupancyMap::MarkFree(const Eigen::Vector3d& axis_W, double radius_m, double z_min_m,
                                   double z_max_m) {
  return MarkCylinderFree(axis_W, radius_m, z_min_m, z_max_m, /*occupied_too=*/true);
}

std::size_t OccupancyMap::MarkCylinderFree(const Eigen::Vector3d& axis_W, double radius_m,
                                           double z_min_m, double z_max_m, bool occupied_too) {
  if (!axis_W.allFinite() || !std::isfinite(radius_m) || !std::isfinite(z_min_m) ||
      !std::isfinite(z_max_m) || radius_m < 0.0 || z_max_m < z_min_m) {
    return 0;
  }
  octomap::OcTreeKey lo, hi;
  if (!KeyOf({axis_W.x() - radius_m, axis_W.y() - radius_m, z_min_m}, &lo) ||
      !KeyOf({axis_W.x() + radius_m, axis_W.y() + radius_m, z_max_m}, &hi)) {
    return 0;
  }
  std::size_t n = 0;
  const double r2 = radius_m * radius_m + 1e-12;
  for (unsigned kx = lo[0]; kx <= hi[0]; ++kx) {
    for (unsigned ky = lo[1]; ky <= hi[1]; ++ky) {
      const double dx = tree_->keyToCoord(static_cast<octomap::key_type>(kx)) - axis_W.x();
      const double dy = tree_->keyToCoord(static_cast<octomap::key_type>(ky)) - axis_W.y();
      if (dx * dx + dy * dy > r2) continue;
      for (unsigned kz = lo[2]; kz <= hi[2]; ++kz) {
        const octomap::OcTreeKey key(static_cast<octomap::key_type>(kx),
                                     static_cast<octomap::key_type>(ky),
                                     static_cast<octomap::key_type>(kz));
        const double z = tree_->keyToCoord(key[2]);
        if (z < z_min_m - 1e-9 || z > z_max_m + 1e-9) continue;
        const Occupancy o = OccupancyAt(key);
        if (o == Occupancy::kFree || (o == Occupancy::kOccupied && !occupied_too)) continue;
        SetVoxel(key, tree_->getClampingThresMinLog());
        ++n;
      }
    }
  }
  return n;
}

RayHit OccupancyMap::CastRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                             double max_length_m, bool unknown_is_obstacle) const {
  SyncTree();  // the reference cast reads the tree
  RayHit result;
  const double dir_norm = dir_W.norm();
  if (!Finite(origin_W) || !Finite(dir_W) || !std::isfinite(max_length_m) || max_length_m < 0.0 ||
      !(dir_norm > 0.0)) {
    return result;
  }
  const Eigen::Vector3d dir = dir_W / dir_norm;
  octomap::OcTreeKey key;
  if (!KeyOf(origin_W, &key)) {
    if (unknown_is_obstacle) result = {RayHit::Kind::kUnknown, 0.0};
    return result;
  }

  // Voxel walk (Amanatides & Woo), as OctoMap's castRay, but telling unknown from "nothing".
  const double res = tree_->getResolution();
  int step[3];
  double t_max[3];
  double t_delta[3];
  for (int i = 0; i < 3; ++i) {
    const double centre = tree_->keyToCoord(key[i]);
    if (dir[i] > 0.0) {
      step[i] = 1;
      t_max[i] = (centre + 0.5 * res - origin_W[i]) / dir[i];
      t_delta[i] = res / dir[i];
    } else if (dir[i] < 0.0) {
      step[i] = -1;
      t_max[i] = (centre - 0.5 * res - origin_W[i]) / dir[i];
      t_delta[i] = -res / dir[i];
    } else {
      step[i] = 0;
      t_max[i] = std::numeric_limits<double>::infinity();
      t_delta[i] = std::numeric_limits<double>::infinity();
    }
  }
  // A voxel entered at t <= max_length + res can still have its centre within max_length.
  const double t_stop = max_length_m + res;
  const unsigned key_max = (1u << tree_->getTreeDepth()) - 1u;
  double t_entry = 0.0;
  while (t_entry <= t_stop) {
    const Eigen::Vector3d centre(tree_->keyToCoord(key[0]), tree_->keyToCoord(key[1]),
                                 tree_->keyToCoord(key[2]));
    const double centre_dist = (centre - origin_W).norm();
    if (centre_dist <= max_length_m) {
      const octomap::OcTreeNode* node = tree_->search(key);
      if (node == nullptr) {
        if (unknown_is_obstacle) return {RayHit::Kind::kUnknown, centre_dist};
      } else if (tree_->isNodeOccupied(node)) {
        return {RayHit::Kind::kOccupied, centre_dist};
      }
    }
    int dim = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if ((step[dim] < 0 && key[dim] == 0) || (step[dim] > 0 && key[dim] == key_max)) break;
    key[dim] = static_cast<octomap::key_type>(key[dim] + step[dim]);
    t_entry = t_max[dim];
    t_max[dim] += t_delta[dim];
  }
  return result;
}

void OccupancyMap::Save(const std::filesystem::path& path) const {
  SyncTree();
  const std::string ext = Lower(path.extension().string());
  bool ok = false;
  if (ext == ".bt") {
    ok = tree_->writeBinaryConst(path.string());
  } else if (ext == ".ot") {
    ok = tree_->write(path.string());
  } else {
    throw std::runtime_error(path.string() + ": map files must end in .bt or .ot");
  }
  if (!ok) throw std::runtime_error(path.string() + ": could not write the map");
}

void OccupancyMap::Load(const std::filesystem::path& path) {
  const std::string ext = Lower(path.extension().string());
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error(path.string() + ": no such map file");
  }
  std::unique_ptr<octomap::OcTree> loaded;
  if (ext == ".bt") {
    loaded = std::make_unique<octomap::OcTree>(params_.resolution_m);
    if (!loaded->readBinary(path.string())) {
      throw std::runtime_error(path.string() + ": not a readable OctoMap .bt file");
    }
  } else if (ext == ".ot") {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(path.string()));
    auto* as_octree = dynamic_cast<octomap::OcTree*>(any.get());
    if (as_octree == nullptr) {
      throw std::runtime_error(path.string() + ": not a readable OctoMap OcTree .ot file");
    }
    static_cast<void>(any.release());  // the same tree as as_octree, owned by loaded now
    loaded.reset(as_octree);
  } else {
    throw std::runtime_error(path.string() + ": map files must end in .bt or .ot");
  }
  // The grid holds every finest-level voxel: refuse a map that would not fit.
  std::size_t voxels = 0;
  const unsigned depth = loaded->getTreeDepth();
  const bool fast = params_.insertion == MapInsertion::kFast;
  for (auto it = loaded->begin_leafs(), end = loaded->end_leafs(); fast && it != end; ++it) {
    voxels += std::size_t{1} << (3 * (depth - it.getDepth()));
    if (voxels > kMaxLoadedVoxels) {
      throw std::runtime_error(path.string() + ": the map holds more than " +
                               std::to_string(kMaxLoadedVoxels) +
                               " finest-level voxels (coarse leaves expanded), the most Load() "
                               "takes");
    }
  }
  std::lock_guard<std::mutex> lock(mirror_->sync_mutex);
  tree_ = std::move(loaded);
  params_.resolution_m = tree_->getResolution();
  ApplyParams();
  if (fast) {
    RebuildGrid();
  } else {
    mirror_->grid.Clear();
  }
  mirror_->tree_stale.store(false, std::memory_order_release);
}

double OccupancyMap::resolution() const { return tree_->getResolution(); }

std::size_t OccupancyMap::OccupiedVoxelCount() const {
  if (params_.insertion == MapInsertion::kFast) return mirror_->grid.OccupiedCount();
  std::size_t n = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (tree_->isNodeOccupied(*it))
      n += std::size_t{1} << (3 * (tree_->getTreeDepth() - it.getDepth()));
  }
  return n;
}

std::size_t OccupancyMap::KnownVoxelCount() const {
  if (params_.insertion == MapInsertion::kFast) return mirror_->grid.KnownCount();
  std::size_t n = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    n += std::size_t{1} << (3 * (tree_->getTreeDepth() - it.getDepth()));
  }
  return n;
}

void OccupancyMap::ForEachOccupiedLeaf(
    const std::function<void(const OccupiedLeaf&)>& visit) const {
  SyncTree();
  const unsigned depth = tree_->getTreeDepth();
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    visit({Eigen::Vector3d(c.x(), c.y(), c.z()), it.getSize(), it.getIndexKey(),
           1 << (depth - it.getDepth())});
  }
}

Eigen::Vector3d OccupancyMap::CenterOf(const octomap::OcTreeKey& key) const {
  return {tree_->keyToCoord(key[0]), tree_->keyToCoord(key[1]), tree_->keyToCoord(key[2])};
}

}  // namespace dwa3d
