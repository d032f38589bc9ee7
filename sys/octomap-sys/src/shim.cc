#include "octomap-sys/include/shim.h"
#include "octomap-sys/src/lib.rs.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace focusnbv {

namespace {

void check_finite(double v, const char *what) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument(std::string(what) + " is not finite");
  }
}

octomap::OcTreeKey checked_key(const octomap::OcTree &t, const octomap::point3d &p) {
  octomap::OcTreeKey k;
  if (!t.coordToKeyChecked(p, k)) {
    std::ostringstream msg;
    msg << "point (" << p.x() << ", " << p.y() << ", " << p.z() << ") is outside the tree's range";
    throw std::out_of_range(msg.str());
  }
  return k;
}

// Morton order of the low 4 bits of each coordinate: iteration inside a
// 16^3 block then follows the octree's own child order, so consecutive
// updates share most of their root-to-leaf path in cache.
inline uint32_t morton4(uint32_t x, uint32_t y, uint32_t z) {
  uint32_t m = 0;
  for (int b = 0; b < 4; ++b) {
    m |= ((x >> b) & 1u) << (3 * b) | ((y >> b) & 1u) << (3 * b + 1) | ((z >> b) & 1u) << (3 * b + 2);
  }
  return m;
}

struct MortonTables {
  uint16_t inv[4096][3];
  uint16_t fwd[16][16][16];
  MortonTables() {
    for (uint32_t z = 0; z < 16; ++z)
      for (uint32_t y = 0; y < 16; ++y)
        for (uint32_t x = 0; x < 16; ++x) {
          uint32_t m = morton4(x, y, z);
          fwd[x][y][z] = uint16_t(m);
          inv[m][0] = uint16_t(x);
          inv[m][1] = uint16_t(y);
          inv[m][2] = uint16_t(z);
        }
  }
};

const MortonTables &morton_tables() {
  static const MortonTables t;
  return t;
}

// Dense bit grid over the keys that one frame can touch: the cube of half-width
// max_range around the sensor, stored as 16^3 blocks, Morton order inside a block.
struct FrameGrid {
  int32_t k0[3];
  uint32_t nb;  // blocks per axis
  const MortonTables &t = morton_tables();

  size_t words() const { return size_t(nb) * nb * nb * 4096 / 64; }

  // Bit index of a key, or SIZE_MAX when outside the grid.
  inline size_t index(const octomap::OcTreeKey &k) const {
    int32_t dx = int32_t(k[0]) - k0[0], dy = int32_t(k[1]) - k0[1], dz = int32_t(k[2]) - k0[2];
    int32_t n = int32_t(nb * 16);
    if (dx < 0 || dy < 0 || dz < 0 || dx >= n || dy >= n || dz >= n) return SIZE_MAX;
    size_t block = (size_t(dz >> 4) * nb + size_t(dy >> 4)) * nb + size_t(dx >> 4);
    return block * 4096 + t.fwd[dx & 15][dy & 15][dz & 15];
  }

  inline octomap::OcTreeKey key(size_t idx) const {
    size_t block = idx >> 12;
    uint32_t m = uint32_t(idx & 4095);
    uint32_t bx = uint32_t(block % nb), by = uint32_t((block / nb) % nb), bz = uint32_t(block / (size_t(nb) * nb));
    return octomap::OcTreeKey(uint16_t(k0[0] + int32_t(bx * 16 + t.inv[m][0])),
                              uint16_t(k0[1] + int32_t(by * 16 + t.inv[m][1])),
                              uint16_t(k0[2] + int32_t(bz * 16 + t.inv[m][2])));
  }
};

}  // namespace

Tree::Tree(double resolution) : octomap::OcTree(resolution), keyray_() {}

std::unique_ptr<Tree> new_tree(double resolution) {
  if (!std::isfinite(resolution) || resolution <= 0.0) {
    std::ostringstream msg;
    msg << "resolution must be a finite value > 0 m, got " << resolution;
    throw std::invalid_argument(msg.str());
  }
  return std::make_unique<Tree>(resolution);
}

std::unique_ptr<Tree> read_binary_file(rust::Str path) {
  std::string p(path);
  std::ifstream in(p, std::ios_base::in | std::ios_base::binary);
  if (!in.is_open()) throw std::runtime_error("cannot open " + p + " for reading");
  // The header carries the resolution; the tree made here is replaced by it.
  auto tree = std::make_unique<Tree>(0.1);
  if (!tree->readBinary(in)) throw std::runtime_error(p + " is not a valid OctoMap binary (.bt) file");
  return tree;
}

void Tree::write_binary_file(rust::Str path) {
  std::string p(path);
  std::ofstream out(p, std::ios_base::out | std::ios_base::binary);
  if (!out.is_open()) throw std::runtime_error("cannot open " + p + " for writing");
  if (!writeBinary(out)) throw std::runtime_error("writing " + p + " failed");
  out.close();
  if (out.fail()) throw std::runtime_error("writing " + p + " failed");
}

void Tree::insert_point_cloud(rust::Slice<const float> xyz, float ox, float oy, float oz,
                              double max_range, bool lazy_eval, bool discretize) {
  if (xyz.size() % 3 != 0) throw std::invalid_argument("point buffer length is not a multiple of 3");
  check_finite(ox, "origin x");
  check_finite(oy, "origin y");
  check_finite(oz, "origin z");
  octomap::Pointcloud cloud;
  cloud.reserve(xyz.size() / 3);
  for (size_t i = 0; i < xyz.size(); i += 3) {
    if (!std::isfinite(xyz[i]) || !std::isfinite(xyz[i + 1]) || !std::isfinite(xyz[i + 2])) {
      std::ostringstream msg;
      msg << "point " << i / 3 << " is not finite";
      throw std::invalid_argument(msg.str());
    }
    cloud.push_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  }
  insertPointCloud(cloud, octomap::point3d(ox, oy, oz), max_range, lazy_eval, discretize);
}

FrameStats Tree::integrate_frame(rust::Slice<const float> hits, rust::Slice<const float> free_ends,
                                 float ox, float oy, float oz, double max_range, bool lazy_eval) {
  if (hits.size() % 3 != 0 || free_ends.size() % 3 != 0)
    throw std::invalid_argument("point buffer length is not a multiple of 3");
  if (!(max_range > 0.0) || !std::isfinite(max_range))
    throw std::invalid_argument("max range must be finite and > 0");
  check_finite(ox, "origin x");
  check_finite(oy, "origin y");
  check_finite(oz, "origin z");
  const octomap::point3d origin(ox, oy, oz);
  const octomap::OcTreeKey ko = checked_key(*this, origin);

  const int32_t half = int32_t(std::ceil(max_range / resolution)) + 2;
  FrameGrid grid;
  grid.k0[0] = int32_t(ko[0]) - half;
  grid.k0[1] = int32_t(ko[1]) - half;
  grid.k0[2] = int32_t(ko[2]) - half;
  grid.nb = (uint32_t(2 * half + 1) + 15) / 16;

  const size_t nwords = grid.words();
  if (free_bits_.size() != nwords) {
    free_bits_.assign(nwords, 0);
    occ_bits_.assign(nwords, 0);
  }

  FrameStats st{};
  auto mark_ray = [&](const octomap::point3d &end) {
    if (!computeRayKeys(origin, end, keyray_)) return;
    for (auto it = keyray_.begin(); it != keyray_.end(); ++it) {
      size_t idx = grid.index(*it);
      if (idx == SIZE_MAX) continue;  // cannot happen within max range; be safe
      free_bits_[idx >> 6] |= uint64_t(1) << (idx & 63);
    }
    st.ray_voxels += keyray_.size();
  };
  auto process = [&](rust::Slice<const float> pts, bool occupied_end) {
    for (size_t i = 0; i < pts.size(); i += 3) {
      if (!std::isfinite(pts[i]) || !std::isfinite(pts[i + 1]) || !std::isfinite(pts[i + 2])) {
        std::ostringstream msg;
        msg << "point " << i / 3 << " is not finite";
        throw std::invalid_argument(msg.str());
      }
      const octomap::point3d p(pts[i], pts[i + 1], pts[i + 2]);
      // Same test and clipping as OccupancyOcTreeBase::computeUpdate.
      if ((p - origin).norm() <= max_range) {
        mark_ray(p);
        if (occupied_end) {
          octomap::OcTreeKey k;
          if (coordToKeyChecked(p, k)) {
            size_t idx = grid.index(k);
            if (idx != SIZE_MAX) occ_bits_[idx >> 6] |= uint64_t(1) << (idx & 63);
          }
        }
      } else {
        mark_ray(origin + (p - origin).normalized() * max_range);
      }
    }
  };
  process(hits, true);
  process(free_ends, false);

  // Free updates first, then occupied ones, as insertPointCloud does; occupied wins.
  for (size_t w = 0; w < nwords; ++w) {
    uint64_t f = free_bits_[w] & ~occ_bits_[w];
    free_bits_[w] = 0;
    while (f) {
      int b = __builtin_ctzll(f);
      f &= f - 1;
      updateNode(grid.key((w << 6) | size_t(b)), false, lazy_eval);
      st.free_updates++;
    }
  }
  for (size_t w = 0; w < nwords; ++w) {
    uint64_t o = occ_bits_[w];
    occ_bits_[w] = 0;
    while (o) {
      int b = __builtin_ctzll(o);
      o &= o - 1;
      updateNode(grid.key((w << 6) | size_t(b)), true, lazy_eval);
      st.occupied_updates++;
    }
  }
  return st;
}

NodeInfo Tree::search_key(uint16_t x, uint16_t y, uint16_t z, uint32_t depth) const {
  if (depth > tree_depth) throw std::invalid_argument("search depth exceeds the tree depth (16)");
  NodeInfo info{};
  octomap::OcTreeNode *n = search(octomap::OcTreeKey(x, y, z), depth);
  if (n) {
    info.known = true;
    info.log_odds = n->getLogOdds();
  }
  return info;
}

NodeInfo Tree::search_coord(double x, double y, double z) const {
  check_finite(x, "x");
  check_finite(y, "y");
  check_finite(z, "z");
  octomap::OcTreeKey k;
  NodeInfo info{};
  if (!coordToKeyChecked(x, y, z, k)) return info;
  octomap::OcTreeNode *n = search(k);
  if (n) {
    info.known = true;
    info.log_odds = n->getLogOdds();
  }
  return info;
}

Key Tree::coord_to_key_checked(double x, double y, double z) const {
  check_finite(x, "x");
  check_finite(y, "y");
  check_finite(z, "z");
  octomap::OcTreeKey k;
  if (!coordToKeyChecked(x, y, z, k)) throw std::out_of_range("coordinate outside the tree's range");
  return Key{k[0], k[1], k[2]};
}

void Tree::key_to_coord_xyz(uint16_t x, uint16_t y, uint16_t z, double &cx, double &cy, double &cz) const {
  octomap::OcTreeKey k(x, y, z);
  cx = keyToCoord(k[0]);
  cy = keyToCoord(k[1]);
  cz = keyToCoord(k[2]);
}

RayHit Tree::cast_ray_to(double ox, double oy, double oz, double dx, double dy, double dz,
                         bool ignore_unknown, double max_range) const {
  check_finite(ox, "ray origin");
  check_finite(oy, "ray origin");
  check_finite(oz, "ray origin");
  if (!std::isfinite(dx) || !std::isfinite(dy) || !std::isfinite(dz) || (dx == 0 && dy == 0 && dz == 0))
    throw std::invalid_argument("ray direction must be finite and non-zero");
  octomap::point3d end;
  octomap::OcTreeKey ko;
  if (!coordToKeyChecked(ox, oy, oz, ko)) throw std::out_of_range("ray origin outside the tree's range");
  bool hit = castRay(octomap::point3d(ox, oy, oz), octomap::point3d(dx, dy, dz), end, ignore_unknown, max_range);
  return RayHit{hit, end.x(), end.y(), end.z()};
}

bool Tree::compute_ray_keys_into(double ox, double oy, double oz, double ex, double ey, double ez,
                                 rust::Vec<Key> &out) const {
  out.clear();
  if (!computeRayKeys(octomap::point3d(ox, oy, oz), octomap::point3d(ex, ey, ez), keyray_)) return false;
  out.reserve(keyray_.size());
  for (auto it = keyray_.begin(); it != keyray_.end(); ++it) out.push_back(Key{(*it)[0], (*it)[1], (*it)[2]});
  return true;
}

void Tree::leaves_in_bbx(double minx, double miny, double minz, double maxx, double maxy, double maxz,
                         rust::Vec<Leaf> &out) const {
  out.clear();
  if (!root) return;
  octomap::point3d lo(minx, miny, minz), hi(maxx, maxy, maxz);
  for (auto it = begin_leafs_bbx(lo, hi), end = end_leafs_bbx(); it != end; ++it) {
    octomap::OcTreeKey k = it.getKey();
    out.push_back(Leaf{Key{k[0], k[1], k[2]}, it.getDepth(), it->getLogOdds()});
  }
}

void Tree::set_bbx(double minx, double miny, double minz, double maxx, double maxy, double maxz) {
  octomap::point3d lo(minx, miny, minz), hi(maxx, maxy, maxz);
  setBBXMin(lo);
  setBBXMax(hi);
}

void Tree::changed_keys_into(rust::Vec<ChangedKey> &out) const {
  out.clear();
  for (auto it = changedKeysBegin(); it != changedKeysEnd(); ++it) {
    out.push_back(ChangedKey{Key{it->first[0], it->first[1], it->first[2]}, it->second});
  }
}

void Tree::update_inner() { updateInnerOccupancy(); }

std::size_t Tree::num_leaves() const { return getNumLeafNodes(); }

}  // namespace focusnbv
