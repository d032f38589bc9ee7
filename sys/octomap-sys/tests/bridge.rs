//! The bridge against real OctoMap.

use octomap_sys::{Key, Leaf, OcTree, SensorModel};

/// Small deterministic generator (no dependency needed for test data).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

fn all_leaves(t: &OcTree) -> Vec<(Key, u32, f32)> {
    let mut v: Vec<Leaf> = Vec::new();
    t.leaves_in_box([-50.0; 3], [50.0; 3], &mut v).unwrap();
    let mut out: Vec<(Key, u32, f32)> = v.iter().map(|l| (l.key, l.depth, l.log_odds)).collect();
    out.sort_by_key(|a| (a.0, a.1));
    out
}

#[test]
fn a_known_cloud_gives_hit_free_and_unknown_voxels() {
    let mut t = OcTree::new(0.1).unwrap();
    // one point 1 m in front of the sensor along +x
    t.insert_point_cloud(&[1.05, 0.05, 0.05], [0.05, 0.05, 0.05], -1.0, false, false).unwrap();
    let hit = t.search([1.05, 0.05, 0.05]).unwrap();
    assert!(hit.known && hit.log_odds > 0.0, "hit voxel occupied: {hit:?}");
    for x in [0.15, 0.45, 0.85, 0.95] {
        let n = t.search([x, 0.05, 0.05]).unwrap();
        assert!(n.known && n.log_odds < 0.0, "voxel at x={x} free: {n:?}");
    }
    for p in [[1.25, 0.05, 0.05], [0.45, 0.35, 0.05], [-0.35, 0.05, 0.05]] {
        assert!(!t.search(p).unwrap().known, "{p:?} unknown");
    }
    let sm = SensorModel::default();
    let hit = t.search([1.05, 0.05, 0.05]).unwrap();
    assert!((hit.log_odds as f64 - octomap_sys::logodds(sm.prob_hit)).abs() < 1e-5);
}

#[test]
fn binary_files_round_trip() {
    let mut t = OcTree::new(0.05).unwrap();
    let mut rng = Lcg(7);
    let pts: Vec<f32> = (0..300).map(|_| rng.range(-1.0, 1.0) as f32).collect();
    t.insert_point_cloud(&pts, [0.0, 0.0, 2.0], 5.0, false, false).unwrap();
    let dir = std::env::temp_dir().join(format!("octomap-sys-rt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("t.bt");
    t.write_binary(&path).unwrap();
    let r = OcTree::read_binary(&path).unwrap();
    assert_eq!(r.resolution(), 0.05);
    // .bt stores maximum-likelihood values (clamped to the thresholds), pruned
    // where they agree: every finest voxel of the tree has its occupancy there
    assert!(r.num_nodes() <= t.num_nodes(), "{} nodes read, {} in the tree", r.num_nodes(), t.num_nodes());
    for (key, _, lo) in all_leaves(&t) {
        let n = r.search_key(key, 0).unwrap();
        assert!(n.known && (n.log_odds >= 0.0) == (lo >= 0.0), "{key:?}: {lo} written as {n:?}");
    }
    // the file read back and written again: the same bytes
    let again = dir.join("again.bt");
    r.write_binary(&again).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), std::fs::read(&again).unwrap());
    assert!(OcTree::read_binary(&dir.join("missing.bt")).is_err());
    std::fs::write(dir.join("junk.bt"), b"not an octree").unwrap();
    assert!(OcTree::read_binary(&dir.join("junk.bt")).is_err());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_is_an_error() {
    assert!(OcTree::new(0.0).is_err());
    assert!(OcTree::new(-0.1).is_err());
    assert!(OcTree::new(f64::NAN).is_err());
    let mut t = OcTree::new(0.1).unwrap();
    assert!(t.insert_point_cloud(&[1.0, f32::NAN, 0.0], [0.0; 3], 5.0, false, false).is_err());
    assert!(t.insert_point_cloud(&[1.0, 0.0], [0.0; 3], 5.0, false, false).is_err());
    assert!(t.integrate_frame(&[1.0, f32::INFINITY, 0.0], &[], [0.0; 3], 5.0, false, false).is_err());
    assert!(t.insert_point_cloud(&[1.0, 0.0, 0.0], [f32::NAN, 0.0, 0.0], 5.0, false, false).is_err());
    assert!(t.cast_ray([0.0; 3], [0.0; 3], false, 1.0).is_err());
    assert!(t.search([f64::NAN, 0.0, 0.0]).is_err());
    assert!(t.set_sensor_model(&SensorModel { prob_hit: 0.3, ..SensorModel::default() }).is_err());
}

#[test]
fn keys_rays_and_cast_ray() {
    let mut t = OcTree::new(0.1).unwrap();
    let k = t.coord_to_key([0.05, -0.05, 0.25]).unwrap();
    assert_eq!(k, Key { x: 32768, y: 32767, z: 32770 });
    let c = t.key_to_coord(k);
    assert!((c[0] - 0.05).abs() < 1e-9 && (c[1] + 0.05).abs() < 1e-9 && (c[2] - 0.25).abs() < 1e-9);
    let mut keys = Vec::new();
    assert!(t.compute_ray_keys([0.05, 0.05, 0.05], [0.95, 0.05, 0.05], &mut keys).unwrap());
    // end voxel excluded
    assert_eq!(keys.len(), 9);
    assert_eq!(keys[0], t.coord_to_key([0.05, 0.05, 0.05]).unwrap());
    t.insert_point_cloud(&[1.05, 0.05, 0.05], [0.05, 0.05, 0.05], -1.0, false, false).unwrap();
    let hit = t.cast_ray([0.05, 0.05, 0.05], [1.0, 0.0, 0.0], false, 3.0).unwrap();
    assert!(hit.hit);
    assert!((hit.x - 1.05).abs() < 1e-5);
    let miss = t.cast_ray([0.05, 0.05, 0.05], [-1.0, 0.0, 0.0], true, 1.0).unwrap();
    assert!(!miss.hit);
}

#[test]
fn change_detection_reports_new_and_flipped_keys() {
    let mut t = OcTree::new(0.1).unwrap();
    t.enable_change_detection(true);
    assert!(t.change_detection_enabled());
    t.insert_point_cloud(&[0.55, 0.05, 0.05], [0.05, 0.05, 0.05], -1.0, false, false).unwrap();
    let mut ch = Vec::new();
    t.changed_keys(&mut ch);
    assert_eq!(ch.len(), 6, "5 free + 1 occupied new keys: {ch:?}");
    assert!(ch.iter().all(|c| c.created));
    t.reset_change_detection();
    assert_eq!(t.num_changes(), 0);
}

#[test]
fn leaves_in_a_box_and_counts() {
    let mut t = OcTree::new(0.1).unwrap();
    t.insert_point_cloud(&[1.05, 0.05, 0.05], [0.05, 0.05, 0.05], -1.0, false, false).unwrap();
    let mut v = Vec::new();
    t.leaves_in_box([0.0, 0.0, 0.0], [0.49, 0.09, 0.09], &mut v).unwrap();
    assert_eq!(v.len(), 5);
    assert!(v.iter().all(|l| l.depth == 16 && l.log_odds < 0.0));
    assert_eq!(t.num_leaves(), 11);
    assert!(t.memory_usage() > 0);
}

/// Random frames into two trees: `integrate_frame` must leave exactly the tree
/// (structure, values, change set) that OctoMap's `insertPointCloud` leaves.
#[test]
fn integrate_frame_equals_insert_point_cloud() {
    for (seed, lazy) in [(1u64, false), (2, false), (3, true)] {
        let mut rng = Lcg(seed);
        let mut a = OcTree::new(0.05).unwrap();
        let mut b = OcTree::new(0.05).unwrap();
        // the split path: traced without a tree, then applied
        let mut c = OcTree::new(0.05).unwrap();
        let mut tracer = octomap_sys::Tracer::new(0.05).unwrap();
        a.enable_change_detection(true);
        b.enable_change_detection(true);
        for frame in 0..12 {
            let origin = [rng.range(-0.3, 0.3) as f32, rng.range(-0.3, 0.3) as f32, rng.range(0.2, 0.6) as f32];
            let mut hits = Vec::new();
            for _ in 0..1500 {
                // a lumpy "object" near the origin plus some far returns (beyond range)
                let far = rng.next() < 0.15;
                let r = if far { rng.range(2.1, 3.0) } else { rng.range(0.4, 1.4) };
                let th = rng.range(0.0, std::f64::consts::TAU);
                let z = rng.range(-0.8, 0.8);
                let s = (1.0 - z * z).sqrt();
                // quantised directions: many rays share voxels, like a depth image
                let q = |v: f64| (v * 40.0).round() / 40.0;
                hits.extend_from_slice(&[
                    origin[0] + (r * s * th.cos()) as f32,
                    origin[1] + (r * s * th.sin()) as f32,
                    origin[2] + q(r * z) as f32,
                ]);
            }
            let max_range = 2.0;
            a.insert_point_cloud(&hits, origin, max_range, lazy, false).unwrap();
            let st = b.integrate_frame(&hits, &[], origin, max_range, lazy, false).unwrap();
            assert!(st.free_updates > 0 && st.occupied_updates > 0);
            if !lazy {
                let (_, batch) = tracer.trace(&hits, &[], origin, max_range, false, c.hit_miss_log_odds()).unwrap();
                let mut batch = batch;
                c.apply_batch(&mut batch, false).unwrap();
                assert_eq!(all_leaves(&c), all_leaves(&b), "seed {seed} frame {frame}: traced and applied");
            }
            if lazy && frame % 4 == 3 {
                a.update_inner_occupancy();
                b.update_inner_occupancy();
            }
            assert_eq!(a.num_nodes(), b.num_nodes(), "seed {seed} frame {frame}: node count");
            assert_eq!(all_leaves(&a), all_leaves(&b), "seed {seed} frame {frame}: leaves");
            let (mut ca, mut cb) = (Vec::new(), Vec::new());
            a.changed_keys(&mut ca);
            b.changed_keys(&mut cb);
            ca.sort_by_key(|c| (c.key, c.created));
            cb.sort_by_key(|c| (c.key, c.created));
            assert_eq!(ca, cb, "seed {seed} frame {frame}: changed keys");
            if frame % 5 == 4 {
                a.reset_change_detection();
                b.reset_change_detection();
            }
        }
        // the inner nodes agree too: same occupancy at coarse depths
        for d in [4u32, 8, 12] {
            for k in all_leaves(&a).iter().step_by(97) {
                assert_eq!(a.search_key(k.0, d).unwrap(), b.search_key(k.0, d).unwrap());
            }
        }
    }
}

/// Rays that only clear space: the same as insertPointCloud of points beyond
/// max range (which OctoMap clips to free rays).
#[test]
fn free_only_rays_clear_without_occupying() {
    let mut a = OcTree::new(0.1).unwrap();
    let mut b = OcTree::new(0.1).unwrap();
    let ends: Vec<f32> = vec![3.0, 0.1, 0.2, 0.1, 3.0, -0.4, -2.0, -2.0, 0.5];
    // scale the same directions past max range for insertPointCloud
    let origin = [0.05f32, 0.05, 0.05];
    let far: Vec<f32> = ends
        .chunks(3)
        .flat_map(|p| {
            let d = [p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]];
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let s = 10.0 / n;
            [origin[0] + d[0] * s, origin[1] + d[1] * s, origin[2] + d[2] * s]
        })
        .collect();
    a.insert_point_cloud(&far, origin, 2.5, false, false).unwrap();
    b.integrate_frame(&[], &far, origin, 2.5, false, false).unwrap();
    assert_eq!(all_leaves(&a), all_leaves(&b));
    assert!(all_leaves(&b).iter().all(|l| l.2 < 0.0));
    // a free end within range clears up to (not including) its voxel
    let mut c = OcTree::new(0.1).unwrap();
    c.integrate_frame(&[], &[1.05, 0.05, 0.05], origin, 2.5, false, false).unwrap();
    assert!(c.search([0.95, 0.05, 0.05]).unwrap().known);
    assert!(!c.search([1.05, 0.05, 0.05]).unwrap().known);
}

/// Six frames of 4000 returns round a sensor near the origin, `far` of them
/// beyond the 2 m max range: discretized integration equals
/// insertPointCloud(discretize = true) after every frame.
fn check_discretized(seed: u64, far: f64) {
    check_discretized_to(seed, far, 3.5);
}

/// check_discretized with the far returns out to `far_max` metres.
fn check_discretized_to(seed: u64, far: f64, far_max: f64) {
    let mut rng = Lcg(seed);
    let mut a = OcTree::new(0.05).unwrap();
    let mut b = OcTree::new(0.05).unwrap();
    for frame in 0..6 {
        let origin = [rng.range(-0.2, 0.2) as f32, rng.range(-0.2, 0.2) as f32, 0.5];
        let mut hits = Vec::new();
        for _ in 0..4000 {
            let r = if far > 0.0 && rng.next() < far { rng.range(2.05, far_max) } else { rng.range(0.5, 1.9) };
            let th = rng.range(0.0, std::f64::consts::TAU);
            let z = rng.range(-0.7, 0.7);
            let s = (1.0 - z * z).sqrt();
            hits.extend_from_slice(&[
                origin[0] + (r * s * th.cos()) as f32,
                origin[1] + (r * s * th.sin()) as f32,
                origin[2] + (r * z) as f32,
            ]);
        }
        a.insert_point_cloud(&hits, origin, 2.0, false, true).unwrap();
        b.integrate_frame(&hits, &[], origin, 2.0, false, true).unwrap();
        assert_eq!(all_leaves(&a), all_leaves(&b), "seed {seed} frame {frame}");
    }
}

/// Discretized integration equals insertPointCloud(discretize = true) for
/// returns within range.
#[test]
fn discretized_integration_equals_octomap_discretize() {
    check_discretized(11, 0.0);
}

/// A tree read from a `.bt` of resolution 0.05 must trace new frames on the
/// 0.05 grid (the shim builds the tree before it knows the file's resolution).
#[test]
fn a_tree_read_from_a_file_integrates_at_the_file_resolution() {
    let mut rng = Lcg(11);
    let first: Vec<f32> = (0..600).map(|_| rng.range(-1.0, 1.0) as f32).collect();
    let second: Vec<f32> = (0..600).map(|_| rng.range(-1.0, 1.0) as f32).collect();
    let origin = [0.0, 0.0, 2.0];
    let mut fresh = OcTree::new(0.05).unwrap();
    fresh.integrate_frame(&first, &[], origin, 5.0, false, false).unwrap();
    let dir = std::env::temp_dir().join(format!("octomap-sys-ri-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("t.bt");
    fresh.write_binary(&path).unwrap();
    // the file keeps maximum-likelihood values: compare against a fresh tree read the same way
    let mut loaded = OcTree::read_binary(&path).unwrap();
    let mut reference = OcTree::read_binary(&path).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    loaded.integrate_frame(&second, &[], origin, 5.0, false, false).unwrap();
    reference.insert_point_cloud(&second, origin, 5.0, false, false).unwrap();
    assert_eq!(loaded.resolution(), 0.05);
    let (a, b) = (all_leaves(&loaded), all_leaves(&reference));
    let first_difference = a.iter().zip(&b).position(|(x, y)| x != y);
    assert!(a == b, "{} vs {} leaves, first difference at {first_difference:?}", a.len(), b.len());
}

/// Discretized integration equals insertPointCloud(discretize = true) with
/// returns beyond max range among the hits (OctoMap discretizes the point,
/// then clips its ray), as a depth image's far returns are.
#[test]
fn discretized_integration_equals_octomap_discretize_with_far_returns() {
    check_discretized(23, 0.3);
}

/// The same with returns out to ten times max range, as a depth image's floor
/// towards the horizon: the end voxels' grid spans them all, the rays' grid
/// only the reach of max range.
#[test]
fn discretized_integration_equals_octomap_discretize_with_returns_ten_times_max_range() {
    check_discretized_to(29, 0.3, 20.0);
}

/// A frame of `n` returns round `origin`, quantised so that rays share voxels.
fn frame(rng: &mut Lcg, origin: [f32; 3], n: usize) -> Vec<f32> {
    let mut hits = Vec::new();
    for _ in 0..n {
        let r = if rng.next() < 0.2 { rng.range(2.05, 3.0) } else { rng.range(0.6, 1.6) };
        let th = rng.range(0.0, std::f64::consts::TAU);
        let z = rng.range(-0.6, 0.6);
        let s = (1.0 - z * z).sqrt();
        let q = |v: f64| (v * 30.0).round() / 30.0;
        hits.extend_from_slice(&[
            origin[0] + q(r * s * th.cos()) as f32,
            origin[1] + q(r * s * th.sin()) as f32,
            origin[2] + q(r * z) as f32,
        ]);
    }
    hits
}

fn bt_bytes(t: &mut OcTree, name: &str) -> Vec<u8> {
    let dir = std::env::temp_dir().join(format!("octomap-sys-deferred-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    t.write_binary(&path).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_file(&path).ok();
    bytes
}

/// Deferred updates give the tree that frame-by-frame insertPointCloud gives:
/// the same leaves (values, depths: the same pruning) and node count whenever
/// the tree is read, the same written leaves per frame (what the mirror
/// follows), and byte-identical `.bt` files; also on a tree read from a file
/// (pruned leaves to expand) and with reads at irregular frames.
#[test]
fn deferred_updates_give_the_tree_of_frame_by_frame_updates() {
    for (seed, discretize, from_file) in [(31u64, true, false), (32, false, false), (33, true, true)] {
        let mut rng = Lcg(seed);
        let res = 0.05;
        let (mut a, mut c, mut d) = if from_file {
            // a pruned start: saturated free space read back from a .bt
            let mut t = OcTree::new(res).unwrap();
            for _ in 0..8 {
                let hits = frame(&mut rng, [0.0, 0.0, 0.5], 3000);
                t.insert_point_cloud(&hits, [0.0, 0.0, 0.5], 2.0, false, true).unwrap();
            }
            let dir = std::env::temp_dir().join(format!("octomap-sys-deferred-start-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let p = dir.join("start.bt");
            t.write_binary(&p).unwrap();
            let trees =
                (OcTree::read_binary(&p).unwrap(), OcTree::read_binary(&p).unwrap(), OcTree::read_binary(&p).unwrap());
            std::fs::remove_dir_all(&dir).ok();
            assert!(trees.0.num_nodes() > trees.0.num_leaves(), "a tree to descend");
            trees
        } else {
            (OcTree::new(res).unwrap(), OcTree::new(res).unwrap(), OcTree::new(res).unwrap())
        };
        let mut tracer = octomap_sys::Tracer::new(res).unwrap();
        let mut pruned = false;
        for f in 0..14 {
            let origin = [rng.range(-0.1, 0.1) as f32, rng.range(-0.1, 0.1) as f32, rng.range(0.45, 0.55) as f32];
            let hits = frame(&mut rng, origin, 3000);
            a.insert_point_cloud(&hits, origin, 2.0, false, discretize).unwrap();
            let hm = c.hit_miss_log_odds();
            let (_, mut bc) = tracer.trace(&hits, &[], origin, 2.0, discretize, hm).unwrap();
            c.apply_batch(&mut bc, true).unwrap();
            tracer.recycle(bc);
            let (_, mut bd) = tracer.trace(&hits, &[], origin, 2.0, discretize, hm).unwrap();
            d.apply_batch_deferred(&mut bd, true).unwrap();
            tracer.recycle(bd);
            let sorted = |t: &OcTree| {
                let mut v: Vec<(Key, u32)> = t.frame_changes().iter().map(|k| (k.key, k.log_odds.to_bits())).collect();
                v.sort();
                v
            };
            assert_eq!(sorted(&c), sorted(&d), "seed {seed} frame {f}: written leaves");
            assert!(d.pending_voxels() > 0, "seed {seed} frame {f}: the tree is left behind");
            // read at irregular frames: the tree catches up exactly there
            if f % 3 == 1 || f == 13 {
                let la = all_leaves(&a);
                pruned |= la.iter().any(|l| l.1 < 16);
                assert_eq!(all_leaves(&d), la, "seed {seed} frame {f}: leaves");
                assert_eq!(d.pending_voxels(), 0);
                assert_eq!(d.num_nodes(), a.num_nodes(), "seed {seed} frame {f}: node count");
                for k in la.iter().step_by(101) {
                    for depth in [3u32, 9, 14] {
                        assert_eq!(d.search_key(k.0, depth).unwrap(), a.search_key(k.0, depth).unwrap());
                    }
                }
            }
        }
        assert!(pruned, "seed {seed}: the frames prune the tree (the case to get right)");
        // pending values also reach the tree before a write
        let hits = frame(&mut rng, [0.0, 0.0, 0.5], 3000);
        a.insert_point_cloud(&hits, [0.0, 0.0, 0.5], 2.0, false, discretize).unwrap();
        let (_, mut bd) = tracer.trace(&hits, &[], [0.0, 0.0, 0.5], 2.0, discretize, d.hit_miss_log_odds()).unwrap();
        d.apply_batch_deferred(&mut bd, false).unwrap();
        assert!(bt_bytes(&mut d, "d.bt") == bt_bytes(&mut a, "a.bt"), "seed {seed}: .bt files differ");
    }
}

/// The lanes the default (SIMD) kernels must run with here: `lanes` where
/// the CPU has AVX2, else 1, said loudly, since the lane tests then compare
/// the one-by-one kernel with itself.
fn expected_lanes(lanes: u32) -> u32 {
    if std::is_x86_feature_detected!("avx2") {
        assert_eq!(octomap_sys::simd_kernel(), "avx2");
        lanes
    } else {
        eprintln!(
            "SKIPPED: this CPU has no AVX2, so the {lanes}-lane kernel is not tested here (scalar against scalar)"
        );
        assert_eq!(octomap_sys::simd_kernel(), "scalar");
        1
    }
}

/// Deferred updates eight voxels at a time (AVX2) write what updates one by
/// one write: the same voxels and log-odds bits every frame, the same tree.
/// Frames over one spot drive voxels into both clamps, where updates abort;
/// a sensor model whose clamps are near puts most updates there.
#[test]
fn eight_lane_deferred_updates_write_what_one_by_one_updates_write() {
    let near_clamps = octomap_sys::SensorModel {
        prob_hit: 0.9,
        prob_miss: 0.2,
        clamping_min: 0.3,
        clamping_max: 0.8,
        ..Default::default()
    };
    for (seed, discretize, model) in
        [(61u64, true, octomap_sys::SensorModel::default()), (62, false, near_clamps), (63, true, near_clamps)]
    {
        let mut rng = Lcg(seed);
        let (mut lanes, mut single) = (OcTree::new(0.05).unwrap(), OcTree::new(0.05).unwrap());
        lanes.set_sensor_model(&model).unwrap();
        single.set_sensor_model(&model).unwrap();
        single.set_apply_simd(false);
        let mut tracer = octomap_sys::Tracer::new(0.05).unwrap();
        let (mut written, mut aborted) = (0usize, 0usize);
        for f in 0..12 {
            let origin = [rng.range(-0.1, 0.1) as f32, rng.range(-0.1, 0.1) as f32, rng.range(0.45, 0.55) as f32];
            let hits = frame(&mut rng, origin, 4000);
            let hm = lanes.hit_miss_log_odds();
            let mut stats = Vec::new();
            for t in [&mut lanes, &mut single] {
                let (_, mut b) = tracer.trace(&hits, &hits[..600], origin, 2.0, discretize, hm).unwrap();
                stats.push(t.apply_batch_deferred(&mut b, true).unwrap());
                tracer.recycle(b);
            }
            let changes = |t: &OcTree| -> Vec<(Key, u32)> {
                t.frame_changes().iter().map(|k| (k.key, k.log_odds.to_bits())).collect()
            };
            assert_eq!(stats[0].apply_lanes, expected_lanes(8), "seed {seed} frame {f}: the kernel that ran");
            assert_eq!(stats[1].apply_lanes, 1);
            assert_eq!(changes(&lanes), changes(&single), "seed {seed} frame {f}: written voxels");
            assert_eq!(stats[0].free_updates, stats[1].free_updates);
            assert_eq!(stats[0].occupied_updates, stats[1].occupied_updates);
            let updates = stats[0].free_updates + stats[0].occupied_updates;
            written += lanes.frame_changes().len();
            aborted += updates - lanes.frame_changes().len();
        }
        assert!(written > 10_000 && aborted > 10_000, "seed {seed}: {written} written, {aborted} aborted at a clamp");
        assert_eq!(all_leaves(&lanes), all_leaves(&single), "seed {seed}: leaves");
        assert!(
            bt_bytes(&mut lanes, "lanes.bt") == bt_bytes(&mut single, "single.bt"),
            "seed {seed}: .bt files differ"
        );
    }
}

/// Rays stepped four at a time (AVX2) mark exactly the voxels that rays
/// stepped one by one mark, discretized or not, with returns beyond range.
#[test]
fn four_lane_stepping_marks_what_one_by_one_stepping_marks() {
    for (seed, discretize) in [(41u64, true), (42, false)] {
        let mut rng = Lcg(seed);
        let (mut a, mut b) = (OcTree::new(0.05).unwrap(), OcTree::new(0.05).unwrap());
        let (mut lanes, mut single) =
            (octomap_sys::Tracer::new(0.05).unwrap(), octomap_sys::Tracer::new(0.05).unwrap());
        single.set_simd(false);
        for f in 0..6 {
            let origin = [rng.range(-0.3, 0.3) as f32, rng.range(-0.3, 0.3) as f32, rng.range(0.3, 0.7) as f32];
            let hits = frame(&mut rng, origin, 5000);
            let hm = a.hit_miss_log_odds();
            let (sa, mut ba) = lanes.trace(&hits, &hits[..300], origin, 2.0, discretize, hm).unwrap();
            let (sb, mut bb) = single.trace(&hits, &hits[..300], origin, 2.0, discretize, hm).unwrap();
            assert_eq!(sa.trace_lanes, expected_lanes(4), "seed {seed} frame {f}: the kernel that ran");
            assert_eq!(sb.trace_lanes, 1);
            assert_eq!(sa.ray_voxels, sb.ray_voxels, "seed {seed} frame {f}: voxels stepped");
            assert!(sa.ray_voxels > 10_000);
            a.apply_batch(&mut ba, false).unwrap();
            b.apply_batch(&mut bb, false).unwrap();
            assert_eq!(all_leaves(&a), all_leaves(&b), "seed {seed} frame {f}");
        }
    }
}

#[test]
fn stepping_on_several_threads_marks_what_one_thread_marks() {
    for (seed, discretize) in [(51u64, true), (52, false)] {
        let mut rng = Lcg(seed);
        let mut one = octomap_sys::Tracer::new(0.05).unwrap();
        let mut trees: Vec<OcTree> = (0..3).map(|_| OcTree::new(0.05).unwrap()).collect();
        let mut tracers: Vec<octomap_sys::Tracer> = [2, 3]
            .iter()
            .map(|&n| {
                let mut t = octomap_sys::Tracer::new(0.05).unwrap();
                t.set_threads(n).unwrap();
                t
            })
            .collect();
        // one tracer goes back to one thread half way: its helpers are stopped
        for f in 0..8 {
            if f == 4 {
                tracers[1].set_threads(1).unwrap();
            }
            let origin = [rng.range(-0.3, 0.3) as f32, rng.range(-0.3, 0.3) as f32, rng.range(0.3, 0.7) as f32];
            // frames of different sizes and ranges: the helpers' grids must be all zero after each
            let hits = frame(&mut rng, origin, 1000 + 900 * (f % 4));
            let range = if f % 2 == 0 { 2.0 } else { 1.2 };
            let hm = trees[0].hit_miss_log_odds();
            let (s1, mut b1) = one.trace(&hits, &hits[..600], origin, range, discretize, hm).unwrap();
            trees[0].apply_batch(&mut b1, false).unwrap();
            assert!(s1.ray_voxels > 1000);
            for (k, t) in tracers.iter_mut().enumerate() {
                let (s, mut b) = t.trace(&hits, &hits[..600], origin, range, discretize, hm).unwrap();
                assert_eq!(s.ray_voxels, s1.ray_voxels, "seed {seed} frame {f} tracer {k}: voxels stepped");
                trees[k + 1].apply_batch(&mut b, false).unwrap();
                assert_eq!(all_leaves(&trees[k + 1]), all_leaves(&trees[0]), "seed {seed} frame {f} tracer {k}");
            }
        }
    }
    assert!(octomap_sys::Tracer::new(0.05).unwrap().set_threads(0).is_err());
}

/// Writing a `.bt` mid-episode changes nothing read after it: the tree, its
/// deferred store and the leaves written per frame stay those of a twin that
/// was never written (OctoMap's writeBinary converts the tree it writes to
/// maximum likelihood and prunes it; the bridge writes a copy).
#[test]
fn a_write_changes_no_value_that_is_read_afterwards() {
    let dir = std::env::temp_dir().join(format!("octomap-sys-write-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for deferred in [false, true] {
        let mut rng = Lcg(71);
        let (mut written, mut twin) = (OcTree::new(0.05).unwrap(), OcTree::new(0.05).unwrap());
        let mut tracer = octomap_sys::Tracer::new(0.05).unwrap();
        let mut files = vec![];
        for f in 0..8 {
            let origin = [rng.range(-0.1, 0.1) as f32, rng.range(-0.1, 0.1) as f32, 0.5];
            let hits = frame(&mut rng, origin, 3000);
            let hm = twin.hit_miss_log_odds();
            let mut changes = vec![];
            for t in [&mut written, &mut twin] {
                let (_, mut b) = tracer.trace(&hits, &hits[..300], origin, 2.0, true, hm).unwrap();
                if deferred {
                    t.apply_batch_deferred(&mut b, true).unwrap();
                } else {
                    t.apply_batch(&mut b, true).unwrap();
                }
                tracer.recycle(b);
                let mut c: Vec<(Key, u32)> = t.frame_changes().iter().map(|k| (k.key, k.log_odds.to_bits())).collect();
                c.sort();
                changes.push(c);
            }
            assert_eq!(changes[0], changes[1], "deferred {deferred} frame {f}: leaves written");
            if f % 2 == 1 {
                let before = (all_leaves(&written), written.num_nodes(), written.log_odds_digest());
                let p = dir.join(format!("{deferred}-{f}.bt"));
                written.write_binary(&p).unwrap();
                files.push(p);
                assert_eq!((all_leaves(&written), written.num_nodes(), written.log_odds_digest()), before);
                assert_eq!(before.2, twin.log_odds_digest(), "deferred {deferred} frame {f}");
                assert!(all_leaves(&written).iter().any(|l| l.2 > -2.0 && l.2 < 0.0), "free log-odds not at a clamp");
            }
        }
        assert_eq!(all_leaves(&written), all_leaves(&twin));
        // each write is the twin's tree at that frame: the last one equals the twin's own write
        let last = dir.join(format!("{deferred}-twin.bt"));
        twin.write_binary(&last).unwrap();
        assert_eq!(std::fs::read(files.last().unwrap()).unwrap(), std::fs::read(&last).unwrap());
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The digest of the log-odds tells apart trees whose `.bt` files are the
/// same: one more free update that flips no state.
#[test]
fn the_log_odds_digest_sees_what_a_bt_file_does_not() {
    let dir = std::env::temp_dir().join(format!("octomap-sys-digest-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (mut a, mut b) = (OcTree::new(0.05).unwrap(), OcTree::new(0.05).unwrap());
    let hit = [1.025f32, 0.025, 0.525];
    a.integrate_frame(&hit, &[], [0.025, 0.025, 0.525], 4.5, false, false).unwrap();
    b.integrate_frame(&hit, &[], [0.025, 0.025, 0.525], 4.5, false, false).unwrap();
    assert_eq!(a.log_odds_digest(), b.log_odds_digest());
    // a second free ray along the same voxels, ending short of the hit
    b.integrate_frame(&[], &[0.525, 0.025, 0.525], [0.025, 0.025, 0.525], 4.5, false, false).unwrap();
    assert_ne!(a.log_odds_digest(), b.log_odds_digest());
    let (pa, pb) = (dir.join("a.bt"), dir.join("b.bt"));
    a.write_binary(&pa).unwrap();
    b.write_binary(&pb).unwrap();
    assert_eq!(std::fs::read(&pa).unwrap(), std::fs::read(&pb).unwrap(), "the .bt files cannot tell them apart");
    assert_eq!(OcTree::new(0.05).unwrap().log_odds_digest(), OcTree::new(0.1).unwrap().log_odds_digest());
    std::fs::remove_dir_all(&dir).ok();
}
