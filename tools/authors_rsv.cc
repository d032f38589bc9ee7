// The authors' RSV loop (fthdrsn/NBV_object_recontruction,
// focus_point_calculator/src/focus_point/focus_point.cpp, get_view_ig_rsv)
// against Debian's OctoMap, on a map of ours and the rays we give it.
//
// Usage: authors_rsv MAP.bt RAYS.txt
//   RAYS.txt: "views N" then per view "view ID RAYS MAX_RANGE" and RAYS lines
//   "ox oy oz dx dy dz" (floats, in the authors' loop order).
// Prints per view: "ID as_compiled model any_hit rear_side"
//   as_compiled: their code, `search(*ray.end())` on a KeyRay declared per ray;
//   model:       the same with the storage made explicit: one buffer that
//                keeps what every earlier ray wrote (zero keys at first);
//   any_hit:     rays that reach an occupied voxel (the read finding zeros);
//   rear_side:   the last key before the hit is unknown (the paper's test).
// Build as their catkin package builds (no optimisation flags):
//   g++ -std=c++17 -O0 tools/authors_rsv.cc -loctomap -loctomath -o authors_rsv

#include <octomap/octomap.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

struct Ray {
  octomap::point3d origin, direction;
};

struct View {
  long id;
  double max_range;
  std::vector<Ray> rays;
};

static bool read_rays(const char *path, std::vector<View> &views) {
  std::ifstream in(path);
  std::string word;
  size_t n = 0;
  if (!(in >> word >> n) || word != "views") return false;
  views.resize(n);
  for (View &v : views) {
    size_t m = 0;
    if (!(in >> word >> v.id >> m >> v.max_range) || word != "view") return false;
    v.rays.resize(m);
    for (Ray &r : v.rays) {
      float o[3], d[3];
      if (!(in >> o[0] >> o[1] >> o[2] >> d[0] >> d[1] >> d[2])) return false;
      r.origin = octomap::point3d(o[0], o[1], o[2]);
      r.direction = octomap::point3d(d[0], d[1], d[2]);
    }
  }
  return true;
}

int main(int argc, char **argv) {
  if (argc != 3) {
    std::cerr << "usage: authors_rsv MAP.bt RAYS.txt\n";
    return 2;
  }
  octomap::OcTree *ot = new octomap::OcTree(0.1);  // readBinary takes the file's resolution
  if (!ot->readBinary(argv[1])) {
    std::cerr << argv[1] << ": not an OctoMap binary file\n";
    return 1;
  }
  std::vector<View> views;
  if (!read_rays(argv[2], views)) {
    std::cerr << argv[2] << ": expected 'views N', then 'view ID RAYS MAX_RANGE' and RAYS lines of 6 floats\n";
    return 1;
  }
  // Nothing inside the loop may allocate, as nothing does in theirs: a
  // small block taken from the heap top would move the next KeyRay's storage.
  std::vector<octomap::OcTreeKey> model;  // every index's last key
  model.reserve(octomap::KeyRay().sizeMax());
  std::vector<std::array<long, 5>> rows(views.size());
  // Their node has cast many rays before any view we compare: the first
  // KeyRay's 600 kB block comes from mmap, and its free raises glibc's mmap
  // threshold, so every later KeyRay lives on the heap, in the block the
  // previous one freed. Do that once here.
  { octomap::KeyRay warm_up; }

  for (size_t i = 0; i < views.size(); ++i) {
    const View &v = views[i];
    long as_compiled = 0, modelled = 0, any_hit = 0, rear_side = 0;
    for (const Ray &r : v.rays) {
      octomap::point3d end_point;
      bool found_endpoint = ot->castRay(r.origin, r.direction, end_point, true, v.max_range);
      octomap::KeyRay ray;  // as theirs: inside the ray loop
      if (found_endpoint) {
        ot->computeRayKeys(r.origin, end_point, ray);
        // their read, one past the last key written
        octomap::OcTreeNode *prev_node = ot->search(*ray.end());
        if (!prev_node) as_compiled++;
        any_hit++;
        size_t n = ray.size();
        if (n > 0 && !ot->search(*(ray.end() - 1))) rear_side++;
        if (model.size() < n) model.resize(n, octomap::OcTreeKey(0, 0, 0));
        std::copy(ray.begin(), ray.end(), model.begin());
        octomap::OcTreeKey slot = n < model.size() ? model[n] : octomap::OcTreeKey(0, 0, 0);
        if (!ot->search(slot)) modelled++;
      }
    }
    rows[i] = {v.id, as_compiled, modelled, any_hit, rear_side};
  }
  for (const auto &r : rows) std::printf("%ld %ld %ld %ld %ld\n", r[0], r[1], r[2], r[3], r[4]);
  delete ot;
  return 0;
}
