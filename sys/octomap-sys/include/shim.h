// Thin C++ shim over OctoMap 1.9 for the cxx bridge. Everything that can fail
// throws std::exception; cxx turns that into a Rust Result.
#pragma once
#include <memory>
#include <unordered_map>
#include <octomap/OcTree.h>
#include "rust/cxx.h"

namespace focusnbv {

struct Key;
struct NodeInfo;
struct RayHit;
struct Leaf;
struct ChangedKey;
struct FrameStats;
struct KeyValue;

// One voxel update of a frame: the key and the log-odds to add.
struct Update {
  octomap::OcTreeKey key;
  float log_odds;
};

// A traced frame: its voxels as bit grids (free, occupied) over the frame's
// key box; gathered into updates in octree depth-first order when applied.
struct UpdateBatch {
  std::vector<uint64_t> free_bits, occ_bits;
  int32_t k0[3] = {0, 0, 0};
  uint32_t nb[3] = {0, 0, 0};
  float hit = 0, miss = 0;
  bool gathered = false;
  std::vector<Update> updates;
};

void gather(UpdateBatch &b, std::vector<uint32_t> &block_order, FrameStats &st);

// Traces a frame's rays into its distinct voxel updates (one per key, occupied
// wins, as insertPointCloud); needs no tree, so it can run beside one that is
// being updated.
struct TraceWorkers;

class Tracer {
 public:
  explicit Tracer(double resolution);
  ~Tracer();
  FrameStats trace(rust::Slice<const float> hits, rust::Slice<const float> free_ends, float ox, float oy, float oz,
                   double max_range, bool discretize, float hit, float miss);
  std::unique_ptr<UpdateBatch> take_batch();
  // Hands an applied batch's buffer back for reuse.
  void recycle(std::unique_ptr<UpdateBatch> batch);
  // Steps four rays at once where the CPU has AVX2 (the default), or one by one.
  void set_simd(bool on);
  // Threads that set up and step a frame's rays (1: the caller's alone, the
  // default). Each takes chunks of the rays as it comes free and steps them
  // into a grid of its own, and the grids are OR-ed: the same voxels, so the
  // same updates, for any number.
  void set_threads(uint32_t n);

 private:
  friend class Tree;
  octomap::OcTree keys_;  // empty: key conversions at this resolution
  std::vector<uint64_t> free_bits_, occ_bits_, hit_end_bits_, free_end_bits_;
  std::vector<uint64_t> spare_free_, spare_occ_;
  std::vector<uint64_t> end_keys_;               // each point's key (packed), or ~0
  std::vector<uint32_t> hit_words_, free_words_;  // the non-zero words of the end grids
  std::vector<Update> spare_updates_;
  int32_t pend_k0_[3] = {0, 0, 0};
  uint32_t pend_nb_[3] = {0, 0, 0};
  float pend_hit_ = 0, pend_miss_ = 0;
  bool simd_ = true;
  std::unique_ptr<TraceWorkers> workers_;  // threads - 1 helpers, their grids, the frame's chunks
};

std::unique_ptr<Tracer> new_tracer(double resolution);

// The exact per-voxel log-odds of the tree's finest voxels in 16^3 blocks
// (Morton order inside a block, NaN: no node), and which of them changed
// since the tree last received them. See Tree::apply_batch_deferred.
struct StoreBlock {
  float v[4096];
  uint64_t dirty[64];
  bool any_dirty;
};

// Subclass so that the shim reaches OctoMap's protected state (change
// detection set, clamping) without copying the library.
class Tree : public octomap::OcTree {
 public:
  explicit Tree(double resolution);

  // insertPointCloud(), exactly as OctoMap does it.
  void insert_point_cloud(rust::Slice<const float> xyz, float ox, float oy, float oz,
                          double max_range, bool lazy_eval, bool discretize);
  // The same updates as insertPointCloud() (one per distinct key, occupied
  // wins), plus rays that only clear space; faster dedup and cache-friendly order.
  FrameStats integrate_frame(rust::Slice<const float> hits, rust::Slice<const float> free_ends, float ox, float oy,
                             float oz, double max_range, bool lazy_eval, bool discretize, bool track);
  // Applies a traced frame (the updates integrate_frame would make).
  FrameStats apply_batch(UpdateBatch &batch, bool lazy_eval, bool track);
  // The same frame as apply_batch(batch, lazy_eval = false), with the tree
  // itself left behind: the new values go to the store and reach the tree in
  // one pass (flush_pending), before anything reads or changes the tree.
  FrameStats apply_batch_deferred(UpdateBatch &batch, bool track);
  // Writes every pending value into the tree: the same tree as updating it
  // frame by frame. Logically const (the tree's content is unchanged).
  void flush_pending() const;
  // Off: apply_batch_deferred updates voxel by voxel (the reference for its
  // AVX2 path, which it takes where the CPU has AVX2).
  void set_apply_simd(bool on);
  // Forgets the store (after the tree was changed by another path).
  void drop_store();
  // Cells with values the tree has not received.
  std::size_t pending_cells() const;
  // Leaves written by the last integrate_frame with `track` (key, new log-odds).
  rust::Slice<const KeyValue> frame_changes() const;
  void set_node_value_key(uint16_t x, uint16_t y, uint16_t z, float log_odds);

  NodeInfo search_key(uint16_t x, uint16_t y, uint16_t z, uint32_t depth) const;
  NodeInfo search_coord(double x, double y, double z) const;
  Key coord_to_key_checked(double x, double y, double z) const;
  void key_to_coord_xyz(uint16_t x, uint16_t y, uint16_t z, double &cx, double &cy, double &cz) const;
  RayHit cast_ray_to(double ox, double oy, double oz, double dx, double dy, double dz,
                     bool ignore_unknown, double max_range) const;
  bool compute_ray_keys_into(double ox, double oy, double oz, double ex, double ey, double ez,
                             rust::Vec<Key> &out) const;
  void leaves_in_bbx(double minx, double miny, double minz, double maxx, double maxy,
                     double maxz, rust::Vec<Leaf> &out) const;
  void set_bbx(double minx, double miny, double minz, double maxx, double maxy, double maxz);
  void changed_keys_into(rust::Vec<ChangedKey> &out) const;
  void write_binary_file(rust::Str path) const;
  uint64_t leaf_digest() const;
  void update_inner();
  std::size_t num_leaves() const;
  // After readBinary changed the tree's resolution: the embedded tracer follows.
  void sync_tracer_resolution();

 private:
  FrameStats apply_updates(const std::vector<Update> &updates, bool lazy_eval, bool track);
  bool update_subtree(octomap::OcTreeNode *node, bool just_created, unsigned depth, const Update *b,
                      const Update *e, bool lazy_eval);

  void refuse_bbx_limit() const;
  StoreBlock &store_block(const int32_t base[3]);
  void fill_from_tree(StoreBlock &b, const int32_t base[3]) const;
  bool set_subtree(octomap::OcTreeNode *node, bool just_created, unsigned depth, const KeyValue *b,
                   const KeyValue *e);

  mutable octomap::KeyRay keyray_;  // 100k keys: allocate once, reuse
  // the deferred updates' store: mutable because flush_pending is const
  mutable std::unordered_map<uint64_t, std::unique_ptr<StoreBlock>> store_;
  mutable std::size_t pending_ = 0;
  Tracer tracer_;
  std::vector<uint32_t> block_order_;
  bool track_ = false;
  bool simd_ = true;
  std::vector<KeyValue> changes_;
};

std::unique_ptr<Tree> new_tree(double resolution);
// Whether the CPU has AVX2: where the tracer steps four rays at once and the
// deferred updates apply eight voxels at once.
bool cpu_has_avx2();
std::unique_ptr<Tree> read_binary_file(rust::Str path);

}  // namespace focusnbv
