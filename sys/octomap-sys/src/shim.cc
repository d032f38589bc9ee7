#include "octomap-sys/include/shim.h"
#include "octomap-sys/src/lib.rs.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <thread>
#include <immintrin.h>
#include <chrono>
#include <limits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace focusnbv {

// Debug builds of the Rust crate and its `checked` feature (build.rs defines
// FOCUSNBV_CHECKED) check what release builds rely on: every bit the DDA marks
// lies in its frame grid.
#ifdef FOCUSNBV_CHECKED
#define FOCUSNBV_CHECK_WORD(w, nwords) \
  do {                                 \
    if ((w) >= (nwords)) throw std::logic_error("ray stepped out of its frame grid"); \
  } while (0)
// a word's address: in the grid, or one of the lanes' sinks (32 words)
#define FOCUSNBV_CHECK_ADDR(a, bits, nwords, sink)                                                   \
  do {                                                                                               \
    const uintptr_t a_ = (a), g_ = reinterpret_cast<uintptr_t>(bits), s_ = reinterpret_cast<uintptr_t>(sink); \
    if (!((a_ >= g_ && a_ < g_ + 8 * (nwords)) || (a_ >= s_ && a_ < s_ + 8 * 32)))                   \
      throw std::logic_error("ray stepped out of its frame grid");                                   \
  } while (0)
// a ray that reaches its step cap has arithmetic the cap is there for
#define FOCUSNBV_CHECK_CAP() throw std::logic_error("a ray reached its DDA step cap (Manhattan key distance + 3)")
#else
#define FOCUSNBV_CHECK_CAP() (void)0
#define FOCUSNBV_CHECK_WORD(w, nwords) (void)(nwords)
#define FOCUSNBV_CHECK_ADDR(a, bits, nwords, sink) (void)(nwords)
#endif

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

// computeRayKeys' direction in its own float arithmetic. Two ends a hair
// apart in different voxels (origin (-1e-25, -1e-25, 0.5), end (1e-25, 1e-25,
// 0.5)) give a length that underflows to 0 and a direction of infinities and
// NaN: OctoMap's DDA then never meets the end key and steps forever, writing
// past its KeyRay (and the tracer past its grid). Such a ray is refused
// before OctoMap or the tracer sees it.
// `length` and `direction` are computeRayKeys' own (end - origin, its float
// norm, the quotient); `point` names the cloud's point when there is one.
void refuse_directionless_ray(const octomap::point3d &origin, const octomap::point3d &end, float length,
                              const octomap::point3d &direction, size_t point = SIZE_MAX) {
  if (length > 0.0f && std::isfinite(direction.x()) && std::isfinite(direction.y()) && std::isfinite(direction.z()))
    return;
  std::ostringstream msg;
  msg.precision(9);
  if (point != SIZE_MAX) msg << "point " << point << ": ";
  msg << "the ray from (" << origin.x() << ", " << origin.y() << ", " << origin.z() << ") to ("
      << end.x() << ", " << end.y() << ", " << end.z()
      << ") crosses voxels but its length is 0 in float: it has no direction to step along";
  throw std::invalid_argument(msg.str());
}

// The same test where the direction is not computed anyway.
void check_ray_direction(const octomap::point3d &origin, const octomap::point3d &end, size_t point = SIZE_MAX) {
  octomap::point3d d = end - origin;
  const float length = (float)d.norm();
  d /= length;
  refuse_directionless_ray(origin, end, length, d, point);
}

// The most steps a DDA from key a to key b takes: one per key of the
// Manhattan distance, and one past the end per axis (discretization moves an
// end by at most a key). Every ray loop stops there whatever its arithmetic.
inline uint32_t max_dda_steps(const octomap::OcTreeKey &a, const octomap::OcTreeKey &b) {
  uint32_t n = 3;
  for (int i = 0; i < 3; ++i) n += uint32_t(std::abs(int32_t(a[i]) - int32_t(b[i])));
  return n;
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

// Dense bit grid over the keys that one frame touches (the key box of the
// sensor origin and all ray ends), stored as 16^3 blocks with Morton order
// inside a block. The box corner is aligned to 16 so blocks are octree nodes.
struct FrameGrid {
  int32_t k0[3];
  uint32_t nb[3];  // blocks per axis
  const MortonTables &t = morton_tables();

  void fit(const int32_t lo[3], const int32_t hi[3]) {
    for (int i = 0; i < 3; ++i) {
      k0[i] = lo[i] & ~15;
      nb[i] = uint32_t((hi[i] - k0[i]) >> 4) + 1;
    }
  }

  size_t blocks() const { return size_t(nb[0]) * nb[1] * nb[2]; }
  size_t words() const { return blocks() * 4096 / 64; }

  // Raster block indices sorted by the Morton code of their absolute block
  // coordinates: iterating blocks in this order and bits in local Morton
  // order visits keys in octree depth-first order.
  void block_order(std::vector<uint32_t> &order) const {
    std::vector<std::pair<uint64_t, uint32_t>> m;
    m.reserve(blocks());
    for (uint32_t bz = 0; bz < nb[2]; ++bz)
      for (uint32_t by = 0; by < nb[1]; ++by)
        for (uint32_t bx = 0; bx < nb[0]; ++bx) {
          uint32_t ax = uint32_t(k0[0] / 16) + bx, ay = uint32_t(k0[1] / 16) + by, az = uint32_t(k0[2] / 16) + bz;
          uint64_t code = 0;
          for (int b = 0; b < 12; ++b)
            code |= uint64_t((ax >> b) & 1u) << (3 * b) | uint64_t((ay >> b) & 1u) << (3 * b + 1) |
                    uint64_t((az >> b) & 1u) << (3 * b + 2);
          m.emplace_back(code, (bz * nb[1] + by) * nb[0] + bx);
        }
    std::sort(m.begin(), m.end());
    order.clear();
    for (auto &e : m) order.push_back(e.second);
  }

  // Bit index of a key, or SIZE_MAX when outside the grid.
  inline size_t index(const octomap::OcTreeKey &k) const {
    uint32_t dx = uint32_t(int32_t(k[0]) - k0[0]), dy = uint32_t(int32_t(k[1]) - k0[1]),
             dz = uint32_t(int32_t(k[2]) - k0[2]);
    if ((dx >> 4) >= nb[0] || (dy >> 4) >= nb[1] || (dz >> 4) >= nb[2]) return SIZE_MAX;
    size_t block = (size_t(dz >> 4) * nb[1] + size_t(dy >> 4)) * nb[0] + size_t(dx >> 4);
    return block * 4096 + t.fwd[dx & 15][dy & 15][dz & 15];
  }

  // Key of the first cell of a block.
  inline void block_base(uint32_t block, int32_t base[3]) const {
    base[0] = k0[0] + int32_t(block % nb[0]) * 16;
    base[1] = k0[1] + int32_t((block / nb[0]) % nb[1]) * 16;
    base[2] = k0[2] + int32_t(block / (nb[0] * nb[1])) * 16;
  }
};


// Initialisation of computeRayKeys' DDA (OcTreeBaseImpl.hxx), with its
// float / double arithmetic: steps, first crossings and crossing intervals.
// Returns the ray length.
double dda_init(const octomap::OcTree &t, const octomap::point3d &origin, const octomap::point3d &end,
                const octomap::OcTreeKey &key_origin, int step[3], double tMax[3], double tDelta[3]) {
  octomap::point3d direction = (end - origin);
  float length = (float)direction.norm();
  direction /= length;
  refuse_directionless_ray(origin, end, length, direction);
  const double resolution = t.getResolution();
  for (unsigned int i = 0; i < 3; ++i) {
    if (direction(i) > 0.0)
      step[i] = 1;
    else if (direction(i) < 0.0)
      step[i] = -1;
    else
      step[i] = 0;
    if (step[i] != 0) {
      double voxelBorder = t.keyToCoord(key_origin[i]);
      voxelBorder += (float)(step[i] * resolution * 0.5);
      tMax[i] = (voxelBorder - origin(i)) / direction(i);
      tDelta[i] = resolution / fabs(direction(i));
    } else {
      tMax[i] = std::numeric_limits<double>::max();
      tDelta[i] = std::numeric_limits<double>::max();
    }
  }
  return length;
}

// computeRayKeys (OcTreeBaseImpl.hxx) marking the frame grid directly: the
// same keys, in the same order, from the same arithmetic. The bit index is kept up to
// date as the DDA steps (a +-1 step changes one dilated 4-bit field of the
// in-block Morton code, or moves to the next block), instead of being
// recomputed from the key at every voxel. Consecutive voxels of a ray mostly
// share a 64-bit word (a 4^3 Morton cube): its bits are collected in a
// register and the word written once.
struct BitAcc {
  size_t word = SIZE_MAX;
  uint64_t bits = 0;
};

// One ray of computeRayKeys, set up for stepping (the state after OctoMap's
// initialisation): first crossings, crossing intervals, the end voxel's grid
// index, and what a step of each axis does to the in-block Morton code (kept
// complemented on negative axes, so every step is an increment of one field)
// and the block. The grid index stands for the key: within the grid the two
// are one to one, and every voxel a ray marks lies in it.
struct Ray {
  double t[3], d[3], len;
  uint64_t end_idx, bst[3];
  uint32_t flip;
  uint32_t max_steps;  // max_dda_steps of its keys: where the loop stops whatever happens
};

// computeRayKeys' set-up; false when it yields no keys (either point out of
// the tree's range, or both in one voxel).
bool ray_setup(const octomap::OcTree &t, const octomap::point3d &origin, const octomap::OcTreeKey &key_origin,
               const octomap::point3d &end, const FrameGrid &g, Ray &r) {
  octomap::OcTreeKey key_end;
  if (!t.coordToKeyChecked(end, key_end)) return false;
  if (key_origin == key_end) return false;
  int step[3];
  r.len = double(float(dda_init(t, origin, end, key_origin, step, r.t, r.d)));
  r.max_steps = max_dda_steps(key_origin, key_end);
  r.end_idx = g.index(key_end);
  // the grid holds every end voxel (and a voxel round it): see Tracer::trace
  if (r.end_idx == SIZE_MAX) throw std::logic_error("a ray's end voxel lies outside the frame's grid");
  const size_t bstride[3] = {1, size_t(g.nb[0]), size_t(g.nb[0]) * g.nb[1]};
  r.flip = 0;
  for (int i = 0; i < 3; ++i) {
    if (step[i] < 0) r.flip |= 0x249u << i;
    r.bst[i] = step[i] < 0 ? size_t(0) - bstride[i] : bstride[i];
  }
  return true;
}

// The loop of computeRayKeys without branches on the data: the axis to step
// is chosen by the same comparisons (ties as OctoMap breaks them), made as
// SSE2 masks, and tMax[dim] += tDelta[dim] becomes an add of tDelta or +0.0
// to each axis (exact: t + 0.0 == t). The voxel's grid index is compared
// with the end's (the key compare of computeRayKeys: a step that would leave
// the grid is a ray's last, past its length, and stops it either way).
// Marks the grid from the origin voxel's Morton code m and block on; returns
// the voxels marked (the origin's included).
size_t step_ray(const Ray &r, uint32_t m, size_t block, uint64_t *bits, size_t nwords, BitAcc &acc) {
  size_t n = 0;
  auto emit = [&]() {
    const size_t idx = (block << 12) | m;
    const size_t w = idx >> 6;
    if (w != acc.word) {
      FOCUSNBV_CHECK_WORD(w, nwords);
      if (acc.word != SIZE_MAX) bits[acc.word] |= acc.bits;
      acc.word = w;
      acc.bits = 0;
    }
    acc.bits |= uint64_t(1) << (idx & 63);
    ++n;
  };
  emit();
  const __m128d dl0 = _mm_set_sd(r.d[0]), dl1 = _mm_set_sd(r.d[1]), dl2 = _mm_set_sd(r.d[2]);
  __m128d t0 = _mm_set_sd(r.t[0]), t1 = _mm_set_sd(r.t[1]), t2 = _mm_set_sd(r.t[2]);
  const __m128d lenv = _mm_set_sd(r.len), ones = _mm_castsi128_pd(_mm_set1_epi32(-1));
  uint32_t mm = m ^ r.flip;
  for (uint32_t steps = 1;; ++steps) {
    const __m128d c01 = _mm_cmplt_sd(t0, t1);
    const __m128d s0 = _mm_and_pd(c01, _mm_cmplt_sd(t0, t2));
    const __m128d s1 = _mm_andnot_pd(c01, _mm_cmplt_sd(t1, t2));
    const __m128d s2 = _mm_xor_pd(_mm_or_pd(s0, s1), ones);
    t0 = _mm_add_sd(t0, _mm_and_pd(dl0, s0));
    t1 = _mm_add_sd(t1, _mm_and_pd(dl1, s1));
    t2 = _mm_add_sd(t2, _mm_and_pd(dl2, s2));
    const unsigned dim = unsigned(_mm_movemask_pd(s1) & 1) | (unsigned(_mm_movemask_pd(s2) & 1) << 1);
    const uint32_t mask = 0x249u << dim;  // the dilated field of this axis
    const bool wrap = (mm & mask) == mask;
    mm = (mm & ~mask) | (((mm | ~mask) + 1) & mask);
    block += wrap ? r.bst[dim] : 0;
    m = mm ^ r.flip;
    if (((block << 12) | m) == r.end_idx) break;
    if (_mm_comigt_sd(_mm_min_sd(_mm_min_sd(t0, t1), t2), lenv)) break;
    if (steps > r.max_steps) {
      FOCUSNBV_CHECK_CAP();
      break;
    }
    emit();
  }
  return n;
}

// step_ray for four rays at once (AVX2: the same double compares and adds,
// and the key, Morton and block arithmetic in 64-bit lanes), each lane until
// its ray ends; rays of similar length should come together.
__attribute__((target("avx2"))) size_t step_rays_avx2(const Ray *rays, size_t count, uint32_t m, size_t block0,
                                                      uint64_t *bits, size_t nwords) {
  size_t n = 0;
  // The dilated Morton fields of x, y, z, complemented (all bits but the field).
  const __m256i nf0 = _mm256_set1_epi64x(~int64_t(0x249)), nf1 = _mm256_set1_epi64x(~int64_t(0x492)),
                nf2 = _mm256_set1_epi64x(~int64_t(0x924));
  const __m256i nf20 = _mm256_xor_si256(nf2, nf0), nf21 = _mm256_xor_si256(nf2, nf1);
  const __m256i zero = _mm256_setzero_si256(), one = _mm256_set1_epi64x(1), c63 = _mm256_set1_epi64x(63);
  alignas(32) uint64_t ix[4], ia[4];
  alignas(64) uint64_t sink[4 * 8] = {};  // a cache line per lane
  const __m256i base_addr = _mm256_set1_epi64x(int64_t(reinterpret_cast<uintptr_t>(bits)));
  const __m256i sink_addr =
      _mm256_setr_epi64x(int64_t(reinterpret_cast<uintptr_t>(sink)), int64_t(reinterpret_cast<uintptr_t>(sink + 8)),
                         int64_t(reinterpret_cast<uintptr_t>(sink + 16)), int64_t(reinterpret_cast<uintptr_t>(sink + 24)));
  for (size_t c = 0; c < count; c += 4) {
    const Ray *r[4];
    int live = 0;
    for (int l = 0; l < 4; ++l) {
      r[l] = c + l < count ? &rays[c + l] : nullptr;
      if (r[l]) live |= 1 << l;
    }
    const Ray z{};  // a dead lane's stand-in
    auto R = [&](int l) -> const Ray & { return r[l] ? *r[l] : z; };
    // lanes are filled through memory: a lambda does not inherit the AVX2 target
    alignas(32) double fd[4];
    alignas(32) uint64_t fi[4];
    auto fill_d = [&](auto get) {
      for (int l = 0; l < 4; ++l) fd[l] = get(R(l));
    };
    auto fill_i = [&](auto get) {
      for (int l = 0; l < 4; ++l) fi[l] = uint64_t(get(R(l)));
    };
    fill_d([](const Ray &q) { return q.t[0]; });
    __m256d t0 = _mm256_load_pd(fd);
    fill_d([](const Ray &q) { return q.t[1]; });
    __m256d t1 = _mm256_load_pd(fd);
    fill_d([](const Ray &q) { return q.t[2]; });
    __m256d t2 = _mm256_load_pd(fd);
    fill_d([](const Ray &q) { return q.d[0]; });
    const __m256d d0 = _mm256_load_pd(fd);
    fill_d([](const Ray &q) { return q.d[1]; });
    const __m256d d1 = _mm256_load_pd(fd);
    fill_d([](const Ray &q) { return q.d[2]; });
    const __m256d d2 = _mm256_load_pd(fd);
    fill_d([](const Ray &q) { return q.len; });
    const __m256d len = _mm256_load_pd(fd);
    fill_i([](const Ray &q) { return q.end_idx ^ q.flip; });
    const __m256i end_f = _mm256_load_si256(reinterpret_cast<const __m256i *>(fi));
    // block steps in the grid index's block field (index = block << 12 | Morton code)
    fill_i([](const Ray &q) { return q.bst[0] << 12; });
    const __m256i bs0 = _mm256_load_si256(reinterpret_cast<const __m256i *>(fi));
    fill_i([](const Ray &q) { return q.bst[1] << 12; });
    const __m256i bs1 = _mm256_load_si256(reinterpret_cast<const __m256i *>(fi));
    fill_i([](const Ray &q) { return q.bst[2] << 12; });
    const __m256i bs2 = _mm256_load_si256(reinterpret_cast<const __m256i *>(fi));
    const __m256i bs20 = _mm256_xor_si256(bs2, bs0), bs21 = _mm256_xor_si256(bs2, bs1);
    fill_i([](const Ray &q) { return q.flip; });
    const __m256i flip = _mm256_load_si256(reinterpret_cast<const __m256i *>(fi));
    // the step cap, against `steps` below (minus the steps marked so far):
    // a lane whose next step would be past max_steps stops
    fill_i([](const Ray &q) { return -int64_t(q.max_steps) + 1; });
    const __m256i cap = _mm256_load_si256(reinterpret_cast<const __m256i *>(fi));
    // the grid index with its Morton code complemented on negative axes
    __m256i mm = _mm256_xor_si256(_mm256_set1_epi64x(int64_t((block0 << 12) | m)), flip);
    __m256i act = _mm256_setr_epi64x(live & 1 ? -1 : 0, live & 2 ? -1 : 0, live & 4 ? -1 : 0, live & 8 ? -1 : 0);
    __m256i steps = zero;  // minus the voxels each lane marked after its first
    // Each lane gathers the bits of its current 64-bit word (a 4^3 Morton
    // cube, where a ray takes several steps) in a register and writes them
    // when it moves on. Writing every step made the neighbouring lanes, which
    // mostly share a word, a chain of read-modify-writes to one address.
    // Lanes that stay write to a sink of their own, so there is no branch.
    // A lane whose ray has ended goes on stepping, unread and unwritten, until
    // the last lane's ray ends: nothing it computes reaches memory or a count.
    const size_t origin_idx = (block0 << 12) | m;
    FOCUSNBV_CHECK_WORD(origin_idx >> 6, nwords);
    __m256i cur = _mm256_set1_epi64x(int64_t(origin_idx >> 6));  // every ray marks the origin voxel first
    __m256i acc = _mm256_set1_epi64x(int64_t(uint64_t(1) << (origin_idx & 63)));
    n += size_t(__builtin_popcount(unsigned(live)));
    while (true) {
      // the axis to step, as step_ray chooses it: s0 (x), s1 (y), else z
      const __m256d c01 = _mm256_cmp_pd(t0, t1, _CMP_LT_OQ);
      const __m256d s0 = _mm256_and_pd(c01, _mm256_cmp_pd(t0, t2, _CMP_LT_OQ));
      const __m256d s1 = _mm256_andnot_pd(c01, _mm256_cmp_pd(t1, t2, _CMP_LT_OQ));
      t0 = _mm256_add_pd(t0, _mm256_and_pd(d0, s0));
      t1 = _mm256_add_pd(t1, _mm256_and_pd(d1, s1));
      t2 = _mm256_add_pd(t2, _mm256_andnot_pd(_mm256_or_pd(s0, s1), d2));
      const __m256i i0 = _mm256_castpd_si256(s0), i1 = _mm256_castpd_si256(s1);
      const __m256d tmin = _mm256_min_pd(_mm256_min_pd(t0, t1), t2);
      const __m256i past = _mm256_castpd_si256(_mm256_cmp_pd(tmin, len, _CMP_GT_OQ));
      // the stepped axis's Morton field incremented: every other bit set, add
      // one, keep the field; it wraps (the sum is zero) when the field was
      // full, and then the block steps
      const __m256i nmask =
          _mm256_xor_si256(nf2, _mm256_xor_si256(_mm256_and_si256(nf20, i0), _mm256_and_si256(nf21, i1)));
      const __m256i inc = _mm256_add_epi64(_mm256_or_si256(mm, nmask), one);
      const __m256i wrap = _mm256_cmpeq_epi64(inc, zero);
      mm = _mm256_or_si256(_mm256_and_si256(mm, nmask), _mm256_andnot_si256(nmask, inc));
      const __m256i bsel =
          _mm256_xor_si256(bs2, _mm256_xor_si256(_mm256_and_si256(bs20, i0), _mm256_and_si256(bs21, i1)));
      mm = _mm256_add_epi64(mm, _mm256_and_si256(bsel, wrap));
      const __m256i at_end = _mm256_cmpeq_epi64(mm, end_f);
      const __m256i ended = _mm256_or_si256(at_end, past);
#ifdef FOCUSNBV_CHECKED
      if (_mm256_movemask_pd(_mm256_castsi256_pd(
              _mm256_andnot_si256(ended, _mm256_and_si256(act, _mm256_cmpgt_epi64(cap, steps))))))
        FOCUSNBV_CHECK_CAP();
#endif
      act = _mm256_andnot_si256(_mm256_or_si256(ended, _mm256_cmpgt_epi64(cap, steps)), act);
      if (!_mm256_movemask_pd(_mm256_castsi256_pd(act))) break;
      steps = _mm256_add_epi64(steps, act);
      const __m256i idx = _mm256_xor_si256(mm, flip);
      const __m256i w = _mm256_srli_epi64(idx, 6);
      const __m256i bit = _mm256_sllv_epi64(one, _mm256_and_si256(idx, c63));
      // active lanes entering another word: their old word gets its bits
      const __m256i moved = _mm256_andnot_si256(_mm256_cmpeq_epi64(w, cur), act);
      const __m256i addr = _mm256_blendv_epi8(sink_addr, _mm256_add_epi64(base_addr, _mm256_slli_epi64(cur, 3)), moved);
      _mm256_store_si256(reinterpret_cast<__m256i *>(ix), addr);
      _mm256_store_si256(reinterpret_cast<__m256i *>(ia), acc);
      for (int l = 0; l < 4; ++l) {
        FOCUSNBV_CHECK_ADDR(ix[l], bits, nwords, sink);
        *reinterpret_cast<uint64_t *>(ix[l]) |= ia[l];
      }
      // moved: the new bit alone; active: the bit added; ended: kept
      acc = _mm256_or_si256(_mm256_andnot_si256(moved, acc), _mm256_and_si256(bit, act));
      cur = _mm256_blendv_epi8(cur, w, moved);
    }
    alignas(32) int64_t sl[4];
    _mm256_store_si256(reinterpret_cast<__m256i *>(sl), steps);
    n += size_t(-(sl[0] + sl[1] + sl[2] + sl[3]));
    _mm256_store_si256(reinterpret_cast<__m256i *>(ix), cur);
    _mm256_store_si256(reinterpret_cast<__m256i *>(ia), acc);
    for (int l = 0; l < 4; ++l) {
      FOCUSNBV_CHECK_WORD(ix[l], nwords);
      bits[ix[l]] |= ia[l];
    }
  }
  return n;
}

// Marks every voxel of every ray: four at a time where the CPU has AVX2,
// else one by one.
size_t step_rays(const std::vector<Ray> &rays, size_t begin, size_t end, uint32_t m, size_t block, uint64_t *bits,
                 size_t nwords, bool simd) {
  // rays come in image or end-voxel order: neighbours have similar lengths
  if (simd && cpu_has_avx2()) return step_rays_avx2(rays.data() + begin, end - begin, m, block, bits, nwords);
  BitAcc acc;
  size_t n = 0;
  for (size_t i = begin; i < end; ++i) n += step_ray(rays[i], m, block, bits, nwords, acc);
  if (acc.word != SIZE_MAX) bits[acc.word] |= acc.bits;
  return n;
}

constexpr uint64_t kNoKey = ~uint64_t(0);

// A ray's end as computeUpdate makes it: a point beyond max range is
// clipped to it along its direction (in_range false).
inline octomap::point3d clipped_end(const octomap::point3d &origin, const octomap::point3d &p, double max_range,
                                    bool &in_range) {
  in_range = (p - origin).norm() <= max_range;
  return in_range ? p : origin + (p - origin).normalized() * max_range;
}

// The key of each of n points (packed 16-bit fields; kNoKey outside the
// tree's range), widening the key box lo..hi to hold them. Discretized, the
// end voxels are those of the points themselves (far ones included); else
// the ends as computeUpdate clips them to max range. Cloned for AVX2 (the
// same float operations; there floor is one instruction, not a call).
__attribute__((target_clones("avx2", "default"))) void point_keys(const octomap::OcTree &t, const float *q, size_t n,
                                                                  bool discretize, const octomap::point3d &origin,
                                                                  double max_range, uint64_t *keys, int32_t lo[3],
                                                                  int32_t hi[3]) {
  for (size_t i = 0; i < n; ++i, q += 3) {
    const octomap::point3d p(q[0], q[1], q[2]);
    octomap::OcTreeKey k;
    bool ok;
    if (discretize) {
      ok = t.coordToKeyChecked(p, k);
    } else {
      bool in_range;
      ok = t.coordToKeyChecked(clipped_end(origin, p, max_range, in_range), k);
    }
    if (!ok) {
      keys[i] = kNoKey;
      continue;
    }
    keys[i] = uint64_t(k[0]) | (uint64_t(k[1]) << 16) | (uint64_t(k[2]) << 32);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], int32_t(k[a]));
      hi[a] = std::max(hi[a], int32_t(k[a]));
    }
  }
}

// point_keys of the discretized path, four points at a time: the same
// double product, floor and truncation as coordToKeyChecked, and its range
// test. The factor and the key offset are the tree's (1 / resolution, as
// setResolution computes it, and 2^(depth - 1)).
__attribute__((target("avx2"))) void point_keys_avx2(const octomap::OcTree &t, const float *q, size_t n,
                                                     uint64_t *keys, int32_t lo[3], int32_t hi[3]) {
  const double factor = 1.0 / t.getResolution();
  const int32_t max_val = int32_t(1) << (t.getTreeDepth() - 1);
  const __m256d f = _mm256_set1_pd(factor);
  const __m128i off = _mm_set1_epi32(max_val), below = _mm_set1_epi32(-1), above = _mm_set1_epi32(2 * max_val);
  __m128i vlo[3], vhi[3];
  for (int a = 0; a < 3; ++a) {
    vlo[a] = _mm_set1_epi32(lo[a]);
    vhi[a] = _mm_set1_epi32(hi[a]);
  }
  size_t i = 0;
  for (; i + 4 <= n; i += 4, q += 12) {
    __m128i k[3];
    __m128i ok = below;  // all ones
    for (int a = 0; a < 3; ++a) {
      const __m128 c = _mm_setr_ps(q[a], q[3 + a], q[6 + a], q[9 + a]);
      const __m256d scaled = _mm256_floor_pd(_mm256_mul_pd(f, _mm256_cvtps_pd(c)));
      k[a] = _mm_add_epi32(_mm256_cvttpd_epi32(scaled), off);
      ok = _mm_and_si128(ok, _mm_and_si128(_mm_cmpgt_epi32(k[a], below), _mm_cmplt_epi32(k[a], above)));
    }
    alignas(16) int32_t kx[4], ky[4], kz[4], okl[4];
    _mm_store_si128(reinterpret_cast<__m128i *>(kx), k[0]);
    _mm_store_si128(reinterpret_cast<__m128i *>(ky), k[1]);
    _mm_store_si128(reinterpret_cast<__m128i *>(kz), k[2]);
    _mm_store_si128(reinterpret_cast<__m128i *>(okl), ok);
    for (int l = 0; l < 4; ++l)
      keys[i + l] = okl[l] ? uint64_t(uint32_t(kx[l])) | (uint64_t(uint32_t(ky[l])) << 16) |
                                 (uint64_t(uint32_t(kz[l])) << 32)
                           : kNoKey;
    for (int a = 0; a < 3; ++a) {  // the box of the keys in range
      vlo[a] = _mm_min_epi32(vlo[a], _mm_blendv_epi8(vlo[a], k[a], ok));
      vhi[a] = _mm_max_epi32(vhi[a], _mm_blendv_epi8(vhi[a], k[a], ok));
    }
  }
  for (int a = 0; a < 3; ++a) {
    alignas(16) int32_t l4[4], h4[4];
    _mm_store_si128(reinterpret_cast<__m128i *>(l4), vlo[a]);
    _mm_store_si128(reinterpret_cast<__m128i *>(h4), vhi[a]);
    lo[a] = std::min(std::min(l4[0], l4[1]), std::min(l4[2], l4[3]));
    hi[a] = std::max(std::max(h4[0], h4[1]), std::max(h4[2], h4[3]));
  }
  if (i < n) point_keys(t, q, n - i, true, octomap::point3d(), 0.0, keys + i, lo, hi);
}

}  // namespace

// OctoMap's KeyRay holds KeyRay::maxSize keys and, built with NDEBUG,
// computeRayKeys writes past its end for a longer ray. Its DDA makes one key
// per axis step from the origin's key towards the end's, and may step once
// past the end (discretization moves an end by at most one key per axis):
// refuse a ray whose key distance could reach the capacity.
static void check_key_ray(const octomap::OcTreeKey &ko, const octomap::OcTreeKey &ke, size_t point) {
  static const long capacity = long(octomap::KeyRay().sizeMax());  // maxSize is private
  long span = 0;
  for (int a = 0; a < 3; ++a) span += std::labs(long(ko[a]) - long(ke[a]));
  if (span + 8 >= capacity) {
    std::ostringstream msg;
    msg << "point " << point << ": its ray crosses up to " << span << " voxels, more than OctoMap's KeyRay holds ("
        << capacity << "); use a max range or a coarser resolution";
    throw std::length_error(msg.str());
  }
}

Tree::Tree(double resolution) : octomap::OcTree(resolution), keyray_(), tracer_(resolution) {}

// A frame's free-space rays, taken a chunk at a time by the map thread and
// its helpers: each thread sets its chunks' rays up and steps them into a
// grid of its own, and the grids are OR-ed (the same union for any split).
// Chunks go to whichever thread is free, so a helper that the simulation's
// thread keeps off a core leaves its work to the others instead of holding
// up the frame.
struct FrameRays {
  const octomap::OcTree *keys = nullptr;
  octomap::point3d origin;
  octomap::OcTreeKey ko;
  const FrameGrid *grid = nullptr;      // the rays' voxels
  const FrameGrid *end_grid = nullptr;  // the end voxels (discretized)
  double max_range = 0.0;
  bool discretize = true, simd = true;
  // discretized: the end grids' non-zero words, the hits' first (each word
  // is read and cleared by the thread whose chunk holds it)
  const uint32_t *hit_words = nullptr, *free_words = nullptr;
  size_t n_hit_words = 0;
  uint64_t *hit_end_bits = nullptr, *free_end_bits = nullptr;
  // not discretized: the points, the hits' first
  const float *pts[2] = {nullptr, nullptr};
  size_t n_hits = 0;
  uint32_t m0 = 0;
  size_t block0 = 0, nwords = 0;
  size_t items = 0, per_chunk = 1, chunks = 0;  // words or points
  std::atomic<size_t> next{0};                 // the next chunk to take
};

// What one thread made of its chunks of a frame.
struct RayShare {
  std::vector<Ray> rays;
  std::vector<uint64_t> bits;  // a helper's grid (the map thread marks the frame's own)
  std::vector<size_t> occ;     // discretized: grid indices of occupied end voxels
  size_t voxels = 0;
  std::exception_ptr error;
  void reset() {
    occ.clear();
    voxels = 0;
    error = nullptr;
  }
};

// Takes chunks until none is left: sets each one's rays up (computeRayKeys'
// set-up, one ray per end voxel or point) and steps them into `bits`.
void run_chunks(FrameRays &f, RayShare &s, uint64_t *bits) {
  const FrameGrid &g = *f.grid, &eg = *f.end_grid;
  auto add_ray = [&](const octomap::point3d &end) {
    Ray r;
    if (ray_setup(*f.keys, f.origin, f.ko, end, g, r)) s.rays.push_back(r);
  };
  for (size_t c; (c = f.next.fetch_add(1, std::memory_order_relaxed)) < f.chunks;) {
    s.rays.clear();
    const size_t b = c * f.per_chunk, e = std::min(f.items, b + f.per_chunk);
    if (f.discretize) {
      // computeDiscreteUpdate: a ray to each end voxel's centre (clipped to
      // max range); a hit's voxel is occupied when its centre is in range
      for (size_t j = b; j < e; ++j) {
        const bool hit = j < f.n_hit_words;
        const uint32_t w = hit ? f.hit_words[j] : f.free_words[j - f.n_hit_words];
        uint64_t *v = hit ? f.hit_end_bits : f.free_end_bits;
        uint64_t word = v[w];
        v[w] = 0;  // the end grids are all zero again for the next frame
        int32_t base[3];
        eg.block_base(w >> 6, base);
        while (word) {
          const int bit = __builtin_ctzll(word);
          word &= word - 1;
          const uint16_t *k = morton_tables().inv[((w & 63) << 6) | uint32_t(bit)];
          const octomap::point3d centre = f.keys->keyToCoord(
              octomap::OcTreeKey(uint16_t(base[0] + k[0]), uint16_t(base[1] + k[1]), uint16_t(base[2] + k[2])));
          bool in_range;
          add_ray(clipped_end(f.origin, centre, f.max_range, in_range));
          octomap::OcTreeKey kc;
          if (hit && in_range && f.keys->coordToKeyChecked(centre, kc)) {
            const size_t idx = g.index(kc);
            if (idx != SIZE_MAX) s.occ.push_back(idx);
          }
        }
      }
    } else {
      for (size_t j = b; j < e; ++j) {
        const float *q = j < f.n_hits ? f.pts[0] + 3 * j : f.pts[1] + 3 * (j - f.n_hits);
        bool in_range;
        add_ray(clipped_end(f.origin, octomap::point3d(q[0], q[1], q[2]), f.max_range, in_range));
      }
    }
    // rays come in end-voxel or image order: neighbours, of similar lengths
    s.voxels += step_rays(s.rays, 0, s.rays.size(), f.m0, f.block0, bits, f.nwords, f.simd);
  }
}

// A bit grid of at least n words, all zero: grown a quarter beyond n, since
// the frames' key boxes vary and every reallocation is fresh pages to clear.
void grow_zeroed(std::vector<uint64_t> &v, size_t n) {
  if (v.size() < n) v.assign(n + n / 4, 0);
}

// bits |= g, and g cleared, over n words, writing only where g is not zero.
void union_into(uint64_t *bits, uint64_t *g, size_t n) {
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    if (!(g[i] | g[i + 1] | g[i + 2] | g[i + 3])) continue;
    for (size_t j = i; j < i + 4; ++j) {
      bits[j] |= g[j];
      g[j] = 0;
    }
  }
  for (; i < n; ++i) {
    bits[i] |= g[i];
    g[i] = 0;
  }
}

// Helper threads for Tracer::trace (none with one trace thread): each waits
// for a frame, takes chunks of its rays (run_chunks) and reports back. An
// exception in a helper is handed to the caller.
struct TraceWorkers {
  FrameRays job;
  RayShare mine;               // the calling (map) thread's
  std::vector<RayShare> shares;  // the helpers'
  std::mutex mu;
  std::condition_variable cv;
  uint64_t generation = 0;
  size_t pending = 0;
  bool quit = false;
  std::vector<std::thread> threads;

  explicit TraceWorkers(size_t n) : shares(n) {
    for (size_t i = 0; i < n; ++i) threads.emplace_back([this, i] { run(i); });
  }
  ~TraceWorkers() {
    {
      std::lock_guard<std::mutex> l(mu);
      quit = true;
    }
    cv.notify_all();
    for (auto &t : threads) t.join();
  }
  void run(size_t i) {
    uint64_t seen = 0;
    std::unique_lock<std::mutex> l(mu);
    while (true) {
      cv.wait(l, [&] { return quit || generation != seen; });
      if (quit) return;
      seen = generation;
      RayShare &sh = shares[i];
      l.unlock();
      try {
        grow_zeroed(sh.bits, job.nwords);
        run_chunks(job, sh, sh.bits.data());
      } catch (...) {
        sh.error = std::current_exception();
      }
      l.lock();
      if (--pending == 0) cv.notify_all();
    }
  }
  // Starts the helpers on `job` (set by the caller).
  void start() {
    for (auto &sh : shares) sh.reset();
    if (shares.empty()) return;
    {
      std::lock_guard<std::mutex> l(mu);
      pending = shares.size();
      ++generation;
    }
    cv.notify_all();
  }
  void wait() {
    std::unique_lock<std::mutex> l(mu);
    cv.wait(l, [&] { return pending == 0; });
  }
};

Tracer::Tracer(double resolution) : keys_(resolution), workers_(std::make_unique<TraceWorkers>(0)) {}
Tracer::~Tracer() = default;

void Tracer::set_simd(bool on) { simd_ = on; }

void Tracer::set_threads(uint32_t n) {
  if (n == 0) throw std::invalid_argument("trace threads must be >= 1");
  if (workers_->shares.size() != n - 1) {
    workers_.reset();
    workers_ = std::make_unique<TraceWorkers>(n - 1);
  }
}

void Tree::sync_tracer_resolution() { tracer_.keys_.setResolution(getResolution()); }

std::unique_ptr<Tracer> new_tracer(double resolution) {
  if (!std::isfinite(resolution) || resolution <= 0.0) throw std::invalid_argument("resolution must be > 0");
  return std::make_unique<Tracer>(resolution);
}

std::unique_ptr<Tree> new_tree(double resolution) {
  if (!std::isfinite(resolution) || resolution <= 0.0) {
    std::ostringstream msg;
    msg << "resolution must be a finite value > 0 m, got " << resolution;
    throw std::invalid_argument(msg.str());
  }
  return std::make_unique<Tree>(resolution);
}

// The node bytes of a .bt tree from `at`: two bytes per node, two bits per
// child (01 occupied leaf, 10 free leaf, 11 inner node, read next). Returns
// the nodes below and including this one. OctoMap's readBinaryNode reads on
// past the end of a truncated stream into uninitialised bytes, so a damaged
// file is checked whole here first.
static size_t bt_nodes(const std::string &buf, size_t &at, unsigned depth, const std::string &path) {
  if (at + 2 > buf.size()) throw std::runtime_error(path + ": truncated .bt file (the tree's data ends early)");
  const unsigned char b[2] = {(unsigned char)buf[at], (unsigned char)buf[at + 1]};
  at += 2;
  size_t n = 1;
  unsigned ninner = 0;
  for (unsigned i = 0; i < 8; ++i) {
    const unsigned bits = (b[i / 4] >> (2 * (i % 4))) & 3u;
    if (bits != 0) ++n;
    if (bits == 3) ++ninner;
  }
  if (ninner > 0 && depth + 1 >= 16)
    throw std::runtime_error(path + ": damaged .bt file (a node below the tree's 16 levels)");
  for (unsigned k = 0; k < ninner; ++k) n += bt_nodes(buf, at, depth + 1, path) - 1;
  return n;
}

// AbstractOcTree::readHeader's parse (same tokens); returns the offset of
// the tree's data and its header values.
static size_t bt_header(const std::string &buf, const std::string &path, std::string &id, unsigned &size, double &res) {
  std::istringstream s(buf);
  std::string line;
  std::getline(s, line);
  // AbstractOccupancyOcTree::binaryFileHeader (protected there)
  static const std::string kHeader = "# Octomap OcTree binary file";
  if (line.compare(0, kHeader.length(), kHeader) != 0)
    throw std::runtime_error(path + " is not an OctoMap binary (.bt) file (its first line is not \"" + kHeader +
                             "\")");
  id.clear();
  size = 0;
  res = 0.0;
  std::string token;
  auto skip_line = [&]() {
    char c;
    do c = char(s.get());
    while (s.good() && c != '\n');
  };
  while (s.good()) {
    s >> token;
    if (token == "data") {
      skip_line();
      return s.good() ? size_t(s.tellg()) : buf.size();
    } else if (token.compare(0, 1, "#") == 0) {
      skip_line();
    } else if (token == "id") {
      s >> id;
    } else if (token == "res") {
      s >> res;
    } else if (token == "size") {
      s >> size;
    } else {
      skip_line();
    }
  }
  throw std::runtime_error(path + ": damaged .bt header (no \"data\" line)");
}

std::unique_ptr<Tree> read_binary_file(rust::Str path) {
  std::string p(path);
  std::ifstream in(p, std::ios_base::in | std::ios_base::binary);
  if (!in.is_open()) throw std::runtime_error("cannot open " + p + " for reading");
  std::string buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error("reading " + p + " failed");
  std::string id;
  unsigned size;
  double res;
  size_t at = bt_header(buf, p, id, size, res);
  if (id == "1") id = "OcTree";  // the deprecated id OctoMap still reads as OcTree
  if (id != "OcTree") throw std::runtime_error(p + ": a .bt file of tree type \"" + id + "\", not OcTree");
  if (!(res > 0.0) || !std::isfinite(res)) {
    std::ostringstream msg;
    msg << p << ": damaged .bt header (resolution " << res << ", expected a finite value > 0)";
    throw std::runtime_error(msg.str());
  }
  if (size > 0) {
    const size_t nodes = bt_nodes(buf, at, 0, p);
    if (nodes != size) {
      std::ostringstream msg;
      msg << p << ": damaged .bt file (" << nodes << " nodes in its data, " << size << " in its header)";
      throw std::runtime_error(msg.str());
    }
  }
  std::istringstream checked(buf);
  // The header carries the resolution; the tree made here is replaced by it.
  auto tree = std::make_unique<Tree>(0.1);
  // OctoMap narrates a read on std::cerr ("Reading binary octree type ...",
  // header warnings): the file is checked above and a failure is our error
  // one swap at a time: the stream is the process's
  static std::mutex cerr_swap;
  struct Quiet {
    std::lock_guard<std::mutex> lock{cerr_swap};
    std::streambuf *buf = std::cerr.rdbuf(nullptr);
    ~Quiet() { std::cerr.rdbuf(buf); }
  };
  bool read;
  {
    Quiet quiet;
    read = tree->readBinary(checked);
  }
  if (!read) throw std::runtime_error(p + " is not a valid OctoMap binary (.bt) file");
  // readBinary set the tree's resolution from the file; the tracer must trace on that grid too
  tree->sync_tracer_resolution();
  return tree;
}

// writeBinary is not const: it turns the tree into maximum-likelihood
// values and prunes it in place. A copy is written instead (the same bytes),
// so that a write changes no value read after it.
void Tree::write_binary_file(rust::Str path) const {
  std::string p(path);
  std::ofstream out(p, std::ios_base::out | std::ios_base::binary);
  if (!out.is_open()) throw std::runtime_error("cannot open " + p + " for writing");
  flush_pending();
  // a copy: writeBinary turns the tree it writes into maximum likelihood
  octomap::OcTree copy(static_cast<const octomap::OcTree &>(*this));
  copy.toMaxLikelihood();
  copy.prune();
  // OctoMap's writeBinaryConst, line for line, without its debug prints on
  // stderr ("Writing N nodes to output stream... done."): Debian's library
  // is built without NDEBUG
  out << binaryFileHeader << "\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n";
  out << "id " << copy.getTreeType() << std::endl;
  out << "size " << copy.size() << std::endl;
  out << "res " << copy.getResolution() << std::endl;
  out << "data" << std::endl;
  if (copy.getRoot()) copy.writeBinaryNode(out, copy.getRoot());
  out.close();
  if (out.fail()) throw std::runtime_error("writing " + p + " failed");
}

void Tree::insert_point_cloud(rust::Slice<const float> xyz, float ox, float oy, float oz,
                              double max_range, bool lazy_eval, bool discretize) {
  if (xyz.size() % 3 != 0) throw std::invalid_argument("point buffer length is not a multiple of 3");
  check_finite(ox, "origin x");
  check_finite(oy, "origin y");
  check_finite(oz, "origin z");
  if (std::isnan(max_range)) throw std::invalid_argument("max range is NaN (< 0: no limit)");
  const octomap::point3d origin(ox, oy, oz);
  octomap::OcTreeKey ko;
  const bool origin_in = coordToKeyChecked(origin, ko);
  octomap::Pointcloud cloud;
  cloud.reserve(xyz.size() / 3);
  for (size_t i = 0; i < xyz.size(); i += 3) {
    if (!std::isfinite(xyz[i]) || !std::isfinite(xyz[i + 1]) || !std::isfinite(xyz[i + 2])) {
      std::ostringstream msg;
      msg << "point " << i / 3 << " is not finite";
      throw std::invalid_argument(msg.str());
    }
    // the ray computeUpdate will cast: to the point, or clipped at max range
    const octomap::point3d p(xyz[i], xyz[i + 1], xyz[i + 2]);
    const bool in_range = max_range < 0.0 || (p - origin).norm() <= max_range;
    const octomap::point3d end = in_range ? p : origin + (p - origin).normalized() * float(max_range);
    octomap::OcTreeKey ke;
    if (discretize && !coordToKeyChecked(p, ke)) {
      // computeDiscreteUpdate keys every point unchecked: out of range, its
      // key wraps round and its ray crosses the whole tree
      std::ostringstream msg;
      msg << "point " << i / 3 << " is outside the tree's range (discretize needs every point inside)";
      throw std::out_of_range(msg.str());
    }
    // discretized, computeUpdate casts to the point's voxel centre (clipped alike)
    octomap::point3d ray_end = end;
    if (discretize) {
      const octomap::point3d c = keyToCoord(ke);
      const bool c_in = max_range < 0.0 || (c - origin).norm() <= max_range;
      ray_end = c_in ? c : origin + (c - origin).normalized() * float(max_range);
    }
    if (origin_in && coordToKeyChecked(ray_end, ke)) {
      check_key_ray(ko, ke, i / 3);
      if (ke != ko) check_ray_direction(origin, ray_end, i / 3);
    }
    cloud.push_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  }
  insertPointCloud(cloud, octomap::point3d(ox, oy, oz), max_range, lazy_eval, discretize);
}

FrameStats Tracer::trace(rust::Slice<const float> hits, rust::Slice<const float> free_ends, float ox, float oy,
                         float oz, double max_range, bool discretize, float hit, float miss) {
  if (hits.size() % 3 != 0 || free_ends.size() % 3 != 0)
    throw std::invalid_argument("point buffer length is not a multiple of 3");
  if (!(max_range > 0.0) || !std::isfinite(max_range))
    throw std::invalid_argument("max range must be finite and > 0");
  check_finite(ox, "origin x");
  check_finite(oy, "origin y");
  check_finite(oz, "origin z");
  const octomap::point3d origin(ox, oy, oz);
  const octomap::OcTreeKey ko = checked_key(keys_, origin);

  auto check_points = [](rust::Slice<const float> pts) {
    const float *q = pts.data();  // rust::Slice's operator[] is an out-of-line call
    for (size_t i = 0; i < pts.size(); i += 3) {
      if (!std::isfinite(q[i]) || !std::isfinite(q[i + 1]) || !std::isfinite(q[i + 2])) {
        std::ostringstream msg;
        msg << "point " << i / 3 << " is not finite";
        throw std::invalid_argument(msg.str());
      }
    }
  };
  check_points(hits);
  check_points(free_ends);
  // Each point's key, computed once (from here on only these are read in the
  // discretized path): the key box of the frame, and the end voxels below.
  const float *pts_of[2] = {hits.data(), free_ends.data()};
  const size_t n_of[2] = {hits.size() / 3, free_ends.size() / 3};
  end_keys_.resize(n_of[0] + n_of[1]);
  int32_t lo[3] = {ko[0], ko[1], ko[2]}, hi[3] = {ko[0], ko[1], ko[2]};
  if (discretize && simd_ && cpu_has_avx2()) {
    point_keys_avx2(keys_, pts_of[0], n_of[0], end_keys_.data(), lo, hi);
    point_keys_avx2(keys_, pts_of[1], n_of[1], end_keys_.data() + n_of[0], lo, hi);
  } else {
    point_keys(keys_, pts_of[0], n_of[0], discretize, origin, max_range, end_keys_.data(), lo, hi);
    point_keys(keys_, pts_of[1], n_of[1], discretize, origin, max_range, end_keys_.data() + n_of[0], lo, hi);
  }
  for (int a = 0; a < 3; ++a) {  // voxel centres of clipped ends may step one key out
    // the DDA may end one voxel past a ray's end: that voxel must exist in
    // the grid, so no end may lie on the outermost keys of the tree
    if (lo[a] < 1 || hi[a] > 65534)
      throw std::out_of_range("a ray end lies on the outermost voxels of the tree's range: it cannot be traced");
    lo[a] -= 1;
    hi[a] += 1;
  }
  // The end voxels' grid spans the frame's key box, far returns included
  // (discretized, every point's voxel is an end); the rays' grid only the
  // part within reach of max range: every voxel a ray marks lies within max
  // range of the origin, give or take a voxel (the clipped end's key, and the
  // DDA's step past it). Far returns made the box tens of metres wide, its
  // grids tens of MiB, for rays that stay within a few metres.
  FrameGrid end_grid, grid;
  end_grid.fit(lo, hi);
  {
    const double reach = std::ceil(max_range / keys_.getResolution()) + 3.0;
    int32_t rlo[3], rhi[3];
    for (int a = 0; a < 3; ++a) {
      rlo[a] = reach < 65536.0 ? std::max(lo[a], int32_t(ko[a]) - int32_t(reach)) : lo[a];
      rhi[a] = reach < 65536.0 ? std::min(hi[a], int32_t(ko[a]) + int32_t(reach)) : hi[a];
    }
    grid.fit(rlo, rhi);
  }
  // a bit per voxel of the frame's key box: refuse boxes no machine holds
  // (a depth image's far returns at 0.03 m make tens of MiB)
  if (end_grid.blocks() > (size_t(1) << 21)) {
    std::ostringstream msg;
    msg << "the frame's ray ends span " << (hi[0] - lo[0] + 1) << " x " << (hi[1] - lo[1] + 1) << " x "
        << (hi[2] - lo[2] + 1)
        << " voxels: their bit grids would need more than 1 GiB each; drop returns far beyond max range";
    throw std::length_error(msg.str());
  }

  const size_t nwords = grid.words(), end_nwords = end_grid.words();
  // cleared as they are read below, so only grown here
  grow_zeroed(free_bits_, nwords);
  grow_zeroed(occ_bits_, nwords);

  FrameStats st{};
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  // Free space: the rays' voxels, on set_threads' threads (worth it only
  // where a core would idle: with two episodes on two cores it is not).
  uint64_t *bits = free_bits_.data();
  TraceWorkers &w = *workers_;
  FrameRays &f = w.job;
  f.keys = &keys_;
  f.origin = origin;
  f.ko = ko;
  f.grid = &grid;
  f.end_grid = &end_grid;
  f.max_range = max_range;
  f.discretize = discretize;
  f.simd = simd_;
  f.nwords = nwords;
  if (!discretize) {
    f.pts[0] = pts_of[0];
    f.pts[1] = pts_of[1];
    f.n_hits = n_of[0];
    f.items = n_of[0] + n_of[1];
    f.per_chunk = 1024;
    // Occupied endpoints: returns within max range (computeUpdate's test).
    const float *q = pts_of[0];
    for (size_t i = 0; i < n_of[0]; ++i, q += 3) {
      const octomap::point3d p(q[0], q[1], q[2]);
      octomap::OcTreeKey k;
      if ((p - origin).norm() <= max_range && keys_.coordToKeyChecked(p, k)) {
        const size_t idx = grid.index(k);
        if (idx != SIZE_MAX) occ_bits_[idx >> 6] |= uint64_t(1) << (idx & 63);
      }
    }
  } else {
    // computeDiscreteUpdate: one ray per distinct end voxel, to its centre.
    // As OctoMap, every point is discretized first, far returns included, and
    // a centre beyond max range is then clipped (its ray clears space along
    // the centre's direction and stops at max range). Free-only ends are
    // discretized alike; their voxels are never occupied.
    grow_zeroed(hit_end_bits_, end_nwords);
    grow_zeroed(free_end_bits_, end_nwords);
    // The end voxels, each once: a bit per voxel, and the words in the
    // order they were first touched (image order, so neighbouring rays come
    // together), which are all the grid's non-zero words.
    hit_words_.clear();
    free_words_.clear();
    for (int which = 0, at = 0; which < 2; ++which) {
      std::vector<uint64_t> &v = which == 0 ? hit_end_bits_ : free_end_bits_;
      std::vector<uint32_t> &words = which == 0 ? hit_words_ : free_words_;
      for (size_t i = 0; i < n_of[which]; ++i, ++at) {
        const uint64_t pk = end_keys_[at];
        if (pk == kNoKey) continue;
        const size_t idx = end_grid.index(octomap::OcTreeKey(uint16_t(pk), uint16_t(pk >> 16), uint16_t(pk >> 32)));
        if (idx == SIZE_MAX) continue;
        uint64_t &word = v[idx >> 6];
        if (!word) words.push_back(uint32_t(idx >> 6));
        word |= uint64_t(1) << (idx & 63);
      }
    }
    f.hit_words = hit_words_.data();
    f.free_words = free_words_.data();
    f.n_hit_words = hit_words_.size();
    f.hit_end_bits = hit_end_bits_.data();
    f.free_end_bits = free_end_bits_.data();
    f.items = hit_words_.size() + free_words_.size();
    f.per_chunk = 64;  // some hundreds of rays
  }
  f.chunks = (f.items + f.per_chunk - 1) / f.per_chunk;
  f.next.store(0, std::memory_order_relaxed);
  int32_t rel[3];
  for (int i = 0; i < 3; ++i) rel[i] = int32_t(ko[i]) - grid.k0[i];
  f.m0 = grid.t.fwd[rel[0] & 15][rel[1] & 15][rel[2] & 15];
  f.block0 = (size_t(rel[2] >> 4) * grid.nb[1] + size_t(rel[1] >> 4)) * grid.nb[0] + size_t(rel[0] >> 4);
  w.start();
  w.mine.reset();
  try {
    run_chunks(f, w.mine, bits);
  } catch (...) {
    w.mine.error = std::current_exception();
  }
  w.wait();  // the helpers read the frame's buffers: never unwind before they are done
  std::exception_ptr error = w.mine.error;
  auto take = [&](RayShare &sh) {
    if (sh.error && !error) error = sh.error;
    st.ray_voxels += sh.voxels;
    for (const size_t idx : sh.occ) occ_bits_[idx >> 6] |= uint64_t(1) << (idx & 63);
  };
  take(w.mine);
  for (auto &sh : w.shares) {
    take(sh);
    // the union, leaving the helper's grid all zero for the next frame;
    // few of its words are set (a ray's voxels lie in a thin tube), so only
    // those are written
    union_into(bits, sh.bits.data(), std::min(nwords, sh.bits.size()));
  }
  if (error) {
    // a failed chunk may have left bits set: the next frame starts from zero
    for (auto *v : {&free_bits_, &occ_bits_, &hit_end_bits_, &free_end_bits_}) std::fill(v->begin(), v->end(), 0);
    std::rethrow_exception(error);
  }

  // The gather (one update per key, in octree order) is left to whoever
  // applies the batch: on the map thread when the two run in parallel.
  for (int i = 0; i < 3; ++i) {
    pend_k0_[i] = grid.k0[i];
    pend_nb_[i] = grid.nb[i];
  }
  pend_hit_ = hit;
  pend_miss_ = miss;
  st.trace_us = std::chrono::duration<double, std::micro>(clock::now() - t0).count();
  st.trace_lanes = simd_ && cpu_has_avx2() ? 4 : 1;
  return st;
}

std::unique_ptr<UpdateBatch> Tracer::take_batch() {
  auto b = std::make_unique<UpdateBatch>();
  b->free_bits.swap(free_bits_);
  b->occ_bits.swap(occ_bits_);
  b->updates.swap(spare_updates_);
  for (int i = 0; i < 3; ++i) {
    b->k0[i] = pend_k0_[i];
    b->nb[i] = pend_nb_[i];
  }
  b->hit = pend_hit_;
  b->miss = pend_miss_;
  // the next frame starts with used (all-zero) bit grids: no fresh pages
  free_bits_.swap(spare_free_);
  occ_bits_.swap(spare_occ_);
  return b;
}

void Tracer::recycle(std::unique_ptr<UpdateBatch> batch) {
  if (!batch || !batch->gathered) return;  // only gathered batches have all-zero bit grids
  if (batch->free_bits.size() > spare_free_.size()) {
    spare_free_.swap(batch->free_bits);
    spare_occ_.swap(batch->occ_bits);
  }
  if (batch->updates.capacity() > spare_updates_.capacity()) spare_updates_.swap(batch->updates);
}

// One update per distinct key, occupied wins over free (as insertPointCloud),
// in octree depth-first order; clears the bit grids as it reads them.
void gather(UpdateBatch &b, std::vector<uint32_t> &block_order, FrameStats &st) {
  if (b.gathered) return;
  FrameGrid grid;
  for (int i = 0; i < 3; ++i) {
    grid.k0[i] = b.k0[i];
    grid.nb[i] = b.nb[i];
  }
  grid.block_order(block_order);
  b.updates.clear();
  const MortonTables &mt = morton_tables();
  for (uint32_t blk : block_order) {
    const size_t w0 = size_t(blk) * 64;
    int32_t base[3];
    grid.block_base(blk, base);
    for (size_t w = w0; w < w0 + 64; ++w) {
      uint64_t any = b.free_bits[w] | b.occ_bits[w];
      if (!any) continue;
      const uint64_t occ = b.occ_bits[w];
      b.free_bits[w] = 0;
      b.occ_bits[w] = 0;
      const uint32_t m0 = uint32_t(w - w0) << 6;
      while (any) {
        int bit = __builtin_ctzll(any);
        any &= any - 1;
        const uint16_t *c = mt.inv[m0 | uint32_t(bit)];
        const octomap::OcTreeKey key(uint16_t(base[0] + c[0]), uint16_t(base[1] + c[1]), uint16_t(base[2] + c[2]));
        const bool o = (occ >> bit) & 1u;
        b.updates.push_back(Update{key, o ? b.hit : b.miss});
        if (o)
          st.occupied_updates++;
        else
          st.free_updates++;
      }
    }
  }
  b.gathered = true;
}

FrameStats Tree::integrate_frame(rust::Slice<const float> hits, rust::Slice<const float> free_ends, float ox,
                                 float oy, float oz, double max_range, bool lazy_eval, bool discretize,
                                 bool track) {
  refuse_bbx_limit();
  FrameStats st = tracer_.trace(hits, free_ends, ox, oy, oz, max_range, discretize, prob_hit_log, prob_miss_log);
  auto batch = tracer_.take_batch();
  FrameStats ap = apply_batch(*batch, lazy_eval, track);
  tracer_.recycle(std::move(batch));
  st.update_us = ap.update_us;
  st.apply_lanes = ap.apply_lanes;
  st.free_updates = ap.free_updates;
  st.occupied_updates = ap.occupied_updates;
  return st;
}

FrameStats Tree::apply_batch(UpdateBatch &batch, bool lazy_eval, bool track) {
  refuse_bbx_limit();
  const auto t0 = std::chrono::steady_clock::now();
  FrameStats counts{};
  gather(batch, block_order_, counts);
  FrameStats st = apply_updates(batch.updates, lazy_eval, track);
  st.free_updates = counts.free_updates;
  st.occupied_updates = counts.occupied_updates;
  st.apply_lanes = 1;
  st.update_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

FrameStats Tree::apply_updates(const std::vector<Update> &updates, bool lazy_eval, bool track) {
  const auto t0 = std::chrono::steady_clock::now();
  changes_.clear();
  track_ = track;
  FrameStats st{};
  if (updates.empty()) return st;
  bool created_root = false;
  if (root == NULL) {
    root = new octomap::OcTreeNode();
    tree_size++;
    created_root = true;
  }
  update_subtree(root, created_root, 0, updates.data(), updates.data() + updates.size(), lazy_eval);
  st.update_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

// The updates of updateNode(key, log_odds, lazy_eval) for every key of a
// sorted range below `node`, in one descent: the same early abort on clamped
// leaves, the same expansion of pruned leaves, child creation, change
// detection, and (lazy_eval false) pruning / inner occupancy of every touched
// node once its children are done. Returns true when anything changed.
bool Tree::update_subtree(octomap::OcTreeNode *node, bool just_created, unsigned depth, const Update *b,
                          const Update *e, bool lazy_eval) {
  auto clamped = [this](const octomap::OcTreeNode *n, float lo) {
    return (lo >= 0 && n->getLogOdds() >= clamping_thres_max) || (lo <= 0 && n->getLogOdds() <= clamping_thres_min);
  };
  if (depth == tree_depth) {
    // keys are distinct: exactly one update reaches a leaf
    const Update &u = *b;
    if (!just_created && clamped(node, u.log_odds)) return false;
    if (use_change_detection) {
      bool occ_before = isNodeOccupied(node);
      updateNodeLogOdds(node, u.log_odds);
      if (just_created) {
        changed_keys.insert(std::pair<octomap::OcTreeKey, bool>(u.key, true));
      } else if (occ_before != isNodeOccupied(node)) {
        auto it = changed_keys.find(u.key);
        if (it == changed_keys.end())
          changed_keys.insert(std::pair<octomap::OcTreeKey, bool>(u.key, false));
        else if (it->second == false)
          changed_keys.erase(it);
      }
    } else {
      updateNodeLogOdds(node, u.log_odds);
    }
    if (track_) changes_.push_back(KeyValue{Key{u.key[0], u.key[1], u.key[2]}, node->getLogOdds()});
    return true;
  }
  if (!just_created && !nodeHasChildren(node)) {
    // an existing coarse leaf: updateNode's search() stops here
    bool any = false;
    for (const Update *p = b; p < e && !any; ++p) any = !clamped(node, p->log_odds);
    if (!any) return false;
  }
  const unsigned level = tree_depth - 1 - depth;
  bool touched = false;
  for (const Update *p = b; p < e;) {
    const unsigned pos = octomap::computeChildIdx(p->key, level);
    const Update *q = p + 1;
    while (q < e && octomap::computeChildIdx(q->key, level) == pos) ++q;
    bool created = false;
    if (!nodeChildExists(node, pos)) {
      if (!nodeHasChildren(node) && !just_created) {
        expandNode(node);
      } else {
        createNodeChild(node, pos);
        created = true;
      }
    }
    touched |= update_subtree(getNodeChild(node, pos), created, depth + 1, p, q, lazy_eval);
    p = q;
  }
  if (touched && !lazy_eval) {
    if (!pruneNode(node)) node->updateOccupancyChildren();
  }
  return touched;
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
  // the ends are finite (the Rust wrapper checks); computeRayKeys' points are
  // float: keys and direction are those of the rounded ends
  const octomap::point3d o(ox, oy, oz), e(ex, ey, ez);
  octomap::OcTreeKey ko, ke;
  if (!coordToKeyChecked(o, ko) || !coordToKeyChecked(e, ke)) return false;
  check_key_ray(ko, ke, 0);
  if (ko != ke) check_ray_direction(o, e);
  if (!computeRayKeys(o, e, keyray_)) return false;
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

rust::Slice<const KeyValue> Tree::frame_changes() const {
  return rust::Slice<const KeyValue>(changes_.data(), changes_.size());
}

void Tree::set_node_value_key(uint16_t x, uint16_t y, uint16_t z, float log_odds) {
  if (!std::isfinite(log_odds)) throw std::invalid_argument("log-odds value is not finite");
  setNodeValue(octomap::OcTreeKey(x, y, z), log_odds, false);
}

std::size_t Tree::num_leaves() const { return getNumLeafNodes(); }

// FNV-1a over every leaf in the tree's own order: its key, depth and
// log-odds bits. A .bt keeps maximum-likelihood states only; this tells two
// trees apart whose free-space log-odds differ where no state flips.
uint64_t Tree::leaf_digest() const {
  uint64_t h = 0xcbf29ce484222325ull;
  auto eat = [&h](uint32_t v, int bytes) {
    for (int i = 0; i < bytes; ++i, v >>= 8) {
      h ^= v & 0xffu;
      h *= 0x100000001b3ull;
    }
  };
  if (!root) return h;
  for (auto it = begin_leafs(), end = end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey k = it.getKey();
    eat(k[0], 2);
    eat(k[1], 2);
    eat(k[2], 2);
    eat(it.getDepth(), 1);
    uint32_t bits;
    const float lo = it->getLogOdds();
    std::memcpy(&bits, &lo, 4);
    eat(bits, 4);
  }
  return h;
}

// The frame tracer and its updates do not implement OctoMap's bounding-box
// limit (computeUpdate's inBBX test of every key): with a box set, only
// insert_point_cloud gives OctoMap's tree.
void Tree::refuse_bbx_limit() const {
  if (use_bbx_limit)
    throw std::logic_error(
        "a bounding-box limit is set: integrate_frame and apply_batch do not implement OctoMap's box (use "
        "insert_point_cloud, or set_bbx_limit(None))");
}

bool cpu_has_avx2() { return __builtin_cpu_supports("avx2"); }

// ---- Deferred updates ------------------------------------------------------
//
// A frame's updates change each voxel by OctoMap's clamped addition, whose
// result depends only on the voxel's own sequence of updates; inner nodes are
// the maximum of their children and a node is pruned exactly when its eight
// children are equal leaves. So the tree after N frames is a function of its
// finest voxels' values alone: keeping those values exactly (same f32
// arithmetic, same early abort) and writing them into the tree once gives
// the tree that N frame-by-frame updates give. The store holds them.

namespace {

inline uint64_t store_key(const int32_t base[3]) {
  return uint64_t(base[0] >> 4) | (uint64_t(base[1] >> 4) << 12) | (uint64_t(base[2] >> 4) << 24);
}

inline uint64_t block_morton(uint64_t k) {
  uint64_t code = 0;
  for (int a = 0; a < 3; ++a) {
    const uint64_t c = (k >> (12 * a)) & 0xfff;
    for (int b = 0; b < 12; ++b) code |= ((c >> b) & 1u) << (3 * b + a);
  }
  return code;
}

// The cells of `n`'s subtree (levels: its height above the finest voxels),
// starting at Morton index m; a leaf covers 8^levels consecutive cells.
void fill_cells(const octomap::OcTree &t, const octomap::OcTreeNode *n, unsigned levels, uint32_t m, float *v) {
  if (!t.nodeHasChildren(n)) {
    std::fill(v + m, v + m + (uint32_t(1) << (3 * levels)), n->getLogOdds());
    return;
  }
  for (unsigned pos = 0; pos < 8; ++pos) {
    if (t.nodeChildExists(n, pos)) fill_cells(t, t.getNodeChild(n, pos), levels - 1, m + (pos << (3 * (levels - 1))), v);
  }
}

}  // namespace

void Tree::fill_from_tree(StoreBlock &b, const int32_t base[3]) const {
  std::fill(std::begin(b.v), std::end(b.v), std::numeric_limits<float>::quiet_NaN());
  const octomap::OcTreeNode *n = root;
  if (n == NULL) return;
  const octomap::OcTreeKey key{uint16_t(base[0]), uint16_t(base[1]), uint16_t(base[2])};
  // search(key, depth 12): a coarse leaf on the way covers the whole block
  for (unsigned d = 0; d < tree_depth - 4; ++d) {
    if (!nodeHasChildren(n)) break;
    const unsigned pos = octomap::computeChildIdx(key, tree_depth - 1 - d);
    if (!nodeChildExists(n, pos)) return;
    n = getNodeChild(n, pos);
  }
  if (nodeHasChildren(n))
    fill_cells(*this, n, 4, 0, b.v);  // the node of depth 12 is the block
  else
    std::fill(std::begin(b.v), std::end(b.v), n->getLogOdds());
}

StoreBlock &Tree::store_block(const int32_t base[3]) {
  auto &slot = store_[store_key(base)];
  if (!slot) {
    // default-initialised (no zeroing of 16 KiB): every field is written below
    slot = std::unique_ptr<StoreBlock>(new StoreBlock);
    std::fill(std::begin(slot->dirty), std::end(slot->dirty), 0);
    slot->any_dirty = false;
    fill_from_tree(*slot, base);
  }
  return *slot;
}

namespace {

// The 64 voxels of one word of a store block (log-odds v, NaN: no node) that
// `any` marks, updated as updateNode does: a new node starts at 0, a clamped
// leaf aborts (occupied update on a value at the top clamp, free at the
// bottom), else the clamped f32 sum. Returns the voxels written.
uint64_t update_word(float *v, uint64_t any, uint64_t occ, float hit, float miss, float cmin, float cmax) {
  uint64_t written = 0;
  while (any) {
    const int bit = __builtin_ctzll(any);
    any &= any - 1;
    const float u = (occ >> bit) & 1u ? hit : miss;
    float x;
    if (std::isnan(v[bit])) {
      x = 0.0f;  // a new node's value, then updateNodeLogOdds
    } else {
      // updateNode's early abort on a clamped leaf
      if ((u >= 0 && v[bit] >= cmax) || (u <= 0 && v[bit] <= cmin)) continue;
      x = v[bit];
    }
    x += u;
    if (x < cmin)
      x = cmin;
    else if (x > cmax)
      x = cmax;
    v[bit] = x;
    written |= uint64_t(1) << bit;
  }
  return written;
}

// Eight lanes, all ones where `byte` has its bit.
__attribute__((target("avx2"))) inline __m256 byte_lanes(uint32_t byte, __m256i sel) {
  const __m256i b = _mm256_set1_epi32(int(byte));
  return _mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(b, sel), sel));
}

// update_word eight voxels at a time: the same compares, the same f32 add
// and the clamps as the same selections, so the same bits. A lane that is
// not written keeps its value (NaN included) bit for bit.
__attribute__((target("avx2"))) uint64_t update_word_avx2(float *v, uint64_t any, uint64_t occ, float hit,
                                                          float miss, float cmin, float cmax) {
  const __m256i sel = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
  const __m256 vhit = _mm256_set1_ps(hit), vmiss = _mm256_set1_ps(miss);
  const __m256 vmin = _mm256_set1_ps(cmin), vmax = _mm256_set1_ps(cmax), zero = _mm256_setzero_ps();
  uint64_t written = 0;
  for (int g = 0; g < 8; ++g) {
    const uint32_t a = uint32_t(any >> (8 * g)) & 0xffu;
    if (!a) continue;
    const __m256 am = byte_lanes(a, sel), om = byte_lanes(uint32_t(occ >> (8 * g)) & 0xffu, sel);
    const __m256 u = _mm256_blendv_ps(vmiss, vhit, om);
    const __m256 old = _mm256_loadu_ps(v + 8 * g);
    // ordered compares: false on NaN, so a new node never aborts
    const __m256 abort =
        _mm256_or_ps(_mm256_and_ps(_mm256_cmp_ps(u, zero, _CMP_GE_OQ), _mm256_cmp_ps(old, vmax, _CMP_GE_OQ)),
                     _mm256_and_ps(_mm256_cmp_ps(u, zero, _CMP_LE_OQ), _mm256_cmp_ps(old, vmin, _CMP_LE_OQ)));
    __m256 x = _mm256_blendv_ps(old, zero, _mm256_cmp_ps(old, old, _CMP_UNORD_Q));
    x = _mm256_add_ps(x, u);
    const __m256 below = _mm256_cmp_ps(x, vmin, _CMP_LT_OQ), above = _mm256_cmp_ps(x, vmax, _CMP_GT_OQ);
    x = _mm256_blendv_ps(x, vmax, above);
    x = _mm256_blendv_ps(x, vmin, below);  // the scalar code tests below first
    const __m256 write = _mm256_andnot_ps(abort, am);
    _mm256_storeu_ps(v + 8 * g, _mm256_blendv_ps(old, x, write));
    written |= uint64_t(uint32_t(_mm256_movemask_ps(write))) << (8 * g);
  }
  return written;
}

}  // namespace

void Tree::set_apply_simd(bool on) { simd_ = on; }

FrameStats Tree::apply_batch_deferred(UpdateBatch &batch, bool track) {
  refuse_bbx_limit();
  // the path the store does not model
  if (use_change_detection) {
    flush_pending();
    drop_store();
    return apply_batch(batch, false, track);
  }
  const auto t0 = std::chrono::steady_clock::now();
  changes_.clear();
  track_ = track;
  FrameStats st{};
  FrameGrid grid;
  for (int i = 0; i < 3; ++i) {
    grid.k0[i] = batch.k0[i];
    grid.nb[i] = batch.nb[i];
  }
  const MortonTables &mt = morton_tables();
  const float cmin = clamping_thres_min, cmax = clamping_thres_max;
  const bool simd = simd_ && cpu_has_avx2();
  st.apply_lanes = simd ? 8 : 1;
  for (uint32_t blk = 0; blk < grid.blocks() && !batch.gathered; ++blk) {
    const size_t w0 = size_t(blk) * 64;
    uint64_t any_word = 0;
    for (size_t w = w0; w < w0 + 64; ++w) any_word |= batch.free_bits[w] | batch.occ_bits[w];
    if (!any_word) continue;
    int32_t base[3];
    grid.block_base(blk, base);
    StoreBlock &sb = store_block(base);
    for (size_t w = w0; w < w0 + 64; ++w) {
      uint64_t any = batch.free_bits[w] | batch.occ_bits[w];
      if (!any) continue;
      const uint64_t occ = batch.occ_bits[w];
      batch.free_bits[w] = 0;
      batch.occ_bits[w] = 0;
      const uint32_t m0 = uint32_t(w - w0) << 6;
      const int n_occ = __builtin_popcountll(any & occ);
      st.occupied_updates += size_t(n_occ);
      st.free_updates += size_t(__builtin_popcountll(any) - n_occ);
      float *v = sb.v + m0;
      const uint64_t written = simd ? update_word_avx2(v, any, occ, batch.hit, batch.miss, cmin, cmax)
                                    : update_word(v, any, occ, batch.hit, batch.miss, cmin, cmax);
      if (track) {
        for (uint64_t wb = written; wb;) {
          const int bit = __builtin_ctzll(wb);
          wb &= wb - 1;
          const uint16_t *c = mt.inv[m0 | uint32_t(bit)];
          changes_.push_back(
              KeyValue{Key{uint16_t(base[0] + c[0]), uint16_t(base[1] + c[1]), uint16_t(base[2] + c[2])}, v[bit]});
        }
      }
      if (written) {
        pending_ += size_t(__builtin_popcountll(written & ~sb.dirty[w - w0]));
        sb.dirty[w - w0] |= written;
        sb.any_dirty = true;
      }
    }
  }
  batch.gathered = true;  // its bit grids are all zero again: recyclable
  st.update_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

void Tree::flush_pending() const {
  if (pending_ == 0) return;
  struct Dirty {
    uint64_t morton, key;
    StoreBlock *block;
  };
  std::vector<Dirty> blocks;
  for (auto &e : store_) {
    if (e.second->any_dirty) blocks.push_back(Dirty{block_morton(e.first), e.first, e.second.get()});
  }
  std::sort(blocks.begin(), blocks.end(), [](const Dirty &a, const Dirty &b) { return a.morton < b.morton; });
  // the pending values in octree depth-first order
  std::vector<KeyValue> values;
  values.reserve(pending_);
  const MortonTables &mt = morton_tables();
  for (auto &e : blocks) {
    const int32_t base[3] = {int32_t((e.key & 0xfff) << 4), int32_t(((e.key >> 12) & 0xfff) << 4),
                             int32_t(((e.key >> 24) & 0xfff) << 4)};
    StoreBlock &b = *e.block;
    for (unsigned w = 0; w < 64; ++w) {
      uint64_t d = b.dirty[w];
      b.dirty[w] = 0;
      while (d) {
        const int bit = __builtin_ctzll(d);
        d &= d - 1;
        const uint32_t m = (w << 6) | uint32_t(bit);
        const uint16_t *c = mt.inv[m];
        values.push_back(KeyValue{Key{uint16_t(base[0] + c[0]), uint16_t(base[1] + c[1]), uint16_t(base[2] + c[2])}, b.v[m]});
      }
    }
    b.any_dirty = false;
  }
  pending_ = 0;
  // the content is what it was: only its representation catches up
  Tree *self = const_cast<Tree *>(this);
  bool created_root = false;
  if (self->root == NULL) {
    self->root = new octomap::OcTreeNode();
    self->tree_size++;
    created_root = true;
  }
  if (!values.empty()) self->set_subtree(self->root, created_root, 0, values.data(), values.data() + values.size());
}

// setNodeValue(key, value, lazy_eval = false) for every key of a sorted range
// below `node`, in one descent: child creation, the expansion of pruned
// leaves, and pruning / inner occupancy of every touched node once its
// children are done.
bool Tree::set_subtree(octomap::OcTreeNode *node, bool just_created, unsigned depth, const KeyValue *b,
                       const KeyValue *e) {
  if (depth == tree_depth) {
    node->setLogOdds(b->log_odds);
    return true;
  }
  const unsigned level = tree_depth - 1 - depth;
  auto child_of = [level](const KeyValue *p) {
    return octomap::computeChildIdx(octomap::OcTreeKey(p->key.x, p->key.y, p->key.z), level);
  };
  for (const KeyValue *p = b; p < e;) {
    const unsigned pos = child_of(p);
    const KeyValue *q = p + 1;
    while (q < e && child_of(q) == pos) ++q;
    bool created = false;
    if (!nodeChildExists(node, pos)) {
      if (!nodeHasChildren(node) && !just_created) {
        expandNode(node);
      } else {
        createNodeChild(node, pos);
        created = true;
      }
    }
    set_subtree(getNodeChild(node, pos), created, depth + 1, p, q);
    p = q;
  }
  if (!pruneNode(node)) node->updateOccupancyChildren();
  return true;
}

void Tree::drop_store() {
  flush_pending();
  store_.clear();
}

std::size_t Tree::pending_cells() const { return pending_; }

}  // namespace focusnbv
