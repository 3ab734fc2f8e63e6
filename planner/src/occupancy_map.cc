#include "dwa3d/map/occupancy_map.h"

#include <octomap/AbstractOcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dwa3d {
namespace {

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

octomap::point3d ToOcto(const Eigen::Vector3d& v) {
  return octomap::point3d(static_cast<float>(v.x()), static_cast<float>(v.y()),
                          static_cast<float>(v.z()));
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::vector<std::string> OccupancyMapParams::Validate() const {
  std::vector<std::string> errors;
  auto check = [&errors](bool ok, const char* field, const char* rule) {
    if (!ok) errors.push_back(std::string(field) + ": " + rule);
  };
  check(std::isfinite(resolution_m) && resolution_m >= 0.01 && resolution_m <= 2.0, "resolution_m",
        "must be finite, in [0.01, 2] m");
  check(std::isfinite(max_range_m) && max_range_m > 0.0, "max_range_m", "must be finite and > 0");
  check(std::isfinite(prob_hit) && prob_hit > 0.5 && prob_hit < 1.0, "prob_hit",
        "must be in (0.5, 1)");
  check(std::isfinite(prob_miss) && prob_miss > 0.0 && prob_miss < 0.5, "prob_miss",
        "must be in (0, 0.5)");
  check(std::isfinite(clamp_min) && clamp_min > 0.0 && clamp_min < 0.5, "clamp_min",
        "must be in (0, 0.5)");
  check(std::isfinite(clamp_max) && clamp_max > 0.5 && clamp_max < 1.0, "clamp_max",
        "must be in (0.5, 1)");
  check(std::isfinite(occupancy_threshold) && occupancy_threshold > clamp_min &&
            occupancy_threshold < clamp_max,
        "occupancy_threshold", "must lie between clamp_min and clamp_max");
  return errors;
}

OccupancyMap::OccupancyMap(const OccupancyMapParams& params) : params_(params) {
  const auto errors = params_.Validate();
  if (!errors.empty()) {
    std::ostringstream msg;
    msg << "invalid OccupancyMapParams:";
    for (const auto& e : errors) msg << " " << e << ";";
    throw std::invalid_argument(msg.str());
  }
  tree_ = std::make_unique<octomap::OcTree>(params_.resolution_m);
  applyParams();
}

OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;
OccupancyMap::~OccupancyMap() = default;

void OccupancyMap::applyParams() {
  tree_->setProbHit(params_.prob_hit);
  tree_->setProbMiss(params_.prob_miss);
  tree_->setClampingThresMin(params_.clamp_min);
  tree_->setClampingThresMax(params_.clamp_max);
  tree_->setOccupancyThres(params_.occupancy_threshold);
}

bool OccupancyMap::keyFor(const Eigen::Vector3d& p_W, octomap::OcTreeKey* key) const {
  // coordToKey is undefined behaviour on NaN/inf; the checked variant rejects out-of-range.
  if (!Finite(p_W)) return false;
  return tree_->coordToKeyChecked(p_W.x(), p_W.y(), p_W.z(), *key);
}

InsertStats OccupancyMap::insertScan(const std::vector<Eigen::Vector3f>& points_S,
                                     const Eigen::Isometry3d& X_WS) {
  InsertStats stats;
  const Eigen::Vector3d origin_W = X_WS.translation();
  octomap::OcTreeKey origin_key;
  if (!X_WS.matrix().allFinite() || !keyFor(origin_W, &origin_key)) {
    stats.dropped_nonfinite = points_S.size();
    return stats;
  }
  octomap::Pointcloud cloud;
  cloud.reserve(points_S.size());
  for (const Eigen::Vector3f& p_S : points_S) {
    if (!p_S.allFinite()) {
      ++stats.dropped_nonfinite;
      continue;
    }
    const Eigen::Vector3d p_W = X_WS * p_S.cast<double>();
    octomap::OcTreeKey key;
    if (!keyFor(p_W, &key)) {
      ++stats.dropped_out_of_key_range;
      continue;
    }
    if ((p_W - origin_W).norm() > params_.max_range_m) ++stats.beyond_max_range;
    cloud.push_back(ToOcto(p_W));
    ++stats.inserted;
  }
  tree_->insertPointCloud(cloud, ToOcto(origin_W), params_.max_range_m, /*lazy_eval=*/false,
                          /*discretize=*/true);
  return stats;
}

Occupancy OccupancyMap::occupancy(const Eigen::Vector3d& p_W) const {
  octomap::OcTreeKey key;
  if (!keyFor(p_W, &key)) return Occupancy::kUnknown;
  const octomap::OcTreeNode* node = tree_->search(key);
  if (!node) return Occupancy::kUnknown;
  return tree_->isNodeOccupied(node) ? Occupancy::kOccupied : Occupancy::kFree;
}

Occupancy OccupancyMap::occupancyAt(const octomap::OcTreeKey& key) const {
  const octomap::OcTreeNode* node = tree_->search(key);
  if (!node) return Occupancy::kUnknown;
  return tree_->isNodeOccupied(node) ? Occupancy::kOccupied : Occupancy::kFree;
}

void OccupancyMap::blockedBits(const octomap::OcTreeKey& lo, const std::array<int, 3>& size,
                               bool unknown_is_obstacle, std::vector<std::uint64_t>* bits) const {
  const std::size_t n = static_cast<std::size_t>(std::max(0, size[0])) *
                        static_cast<std::size_t>(std::max(0, size[1])) *
                        static_cast<std::size_t>(std::max(0, size[2]));
  bits->assign((n + 63) / 64, 0);
  const long key_end = 1L << tree_->getTreeDepth();  // 2 * tree_max_val
  std::size_t i = 0;
  for (int z = 0; z < size[2]; ++z) {
    for (int y = 0; y < size[1]; ++y) {
      for (int x = 0; x < size[0]; ++x, ++i) {
        const long kx = lo[0] + x, ky = lo[1] + y, kz = lo[2] + z;
        Occupancy o = Occupancy::kUnknown;
        if (kx < key_end && ky < key_end && kz < key_end) {
          o = occupancyAt(octomap::OcTreeKey(static_cast<octomap::key_type>(kx),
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

bool OccupancyMap::setOccupied(const Eigen::Vector3d& p_W) {
  octomap::OcTreeKey key;
  if (!keyFor(p_W, &key)) return false;
  tree_->setNodeValue(key, tree_->getClampingThresMaxLog());
  return true;
}

bool OccupancyMap::setFree(const Eigen::Vector3d& p_W) {
  octomap::OcTreeKey key;
  if (!keyFor(p_W, &key)) return false;
  tree_->setNodeValue(key, tree_->getClampingThresMinLog());
  return true;
}

std::size_t OccupancyMap::markFreeIfUnknown(const Eigen::Vector3d& axis_W, double radius_m,
                                            double z_min_m, double z_max_m) {
  if (!axis_W.allFinite() || !std::isfinite(radius_m) || !std::isfinite(z_min_m) ||
      !std::isfinite(z_max_m) || radius_m < 0.0 || z_max_m < z_min_m) {
    return 0;
  }
  octomap::OcTreeKey lo, hi;
  if (!keyFor({axis_W.x() - radius_m, axis_W.y() - radius_m, z_min_m}, &lo) ||
      !keyFor({axis_W.x() + radius_m, axis_W.y() + radius_m, z_max_m}, &hi)) {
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
        if (z < z_min_m - 1e-9 || z > z_max_m + 1e-9 || tree_->search(key) != nullptr) continue;
        tree_->setNodeValue(key, tree_->getClampingThresMinLog());
        ++n;
      }
    }
  }
  return n;
}

RayHit OccupancyMap::castRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                             double max_length_m, bool unknown_is_obstacle) const {
  RayHit result;
  const double dir_norm = dir_W.norm();
  if (!Finite(origin_W) || !Finite(dir_W) || !std::isfinite(max_length_m) || max_length_m < 0.0 ||
      !(dir_norm > 0.0)) {
    return result;
  }
  const Eigen::Vector3d dir = dir_W / dir_norm;
  octomap::OcTreeKey key;
  if (!keyFor(origin_W, &key)) {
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

void OccupancyMap::save(const std::filesystem::path& path) const {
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

void OccupancyMap::load(const std::filesystem::path& path) {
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
    any.release();
    loaded.reset(as_octree);
  } else {
    throw std::runtime_error(path.string() + ": map files must end in .bt or .ot");
  }
  tree_ = std::move(loaded);
  params_.resolution_m = tree_->getResolution();
  applyParams();
}

double OccupancyMap::resolution() const { return tree_->getResolution(); }

std::size_t OccupancyMap::occupiedVoxelCount() const {
  std::size_t n = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (tree_->isNodeOccupied(*it)) {
      const unsigned depth_diff = tree_->getTreeDepth() - it.getDepth();
      n += std::size_t{1} << (3 * depth_diff);
    }
  }
  return n;
}

}  // namespace dwa3d
