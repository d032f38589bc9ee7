//! Map metrics and scans on real MuJoCo and real OctoMap.

use focusnbv::config::{CameraConfig, MapConfig};
use focusnbv::map::ground_truth::GroundTruth;
use focusnbv::map::metrics::{self, KeyBox};
use focusnbv::map::{coord_to_key, voxel_entropy, Map};
use focusnbv::scan::{self, ScanOptions};
use focusnbv::sim::camera::Cloud;
use focusnbv::sim::objects::{self, Object, Part};

#[test]
fn voxel_entropies_of_the_paper() {
    assert!((voxel_entropy(0.1) - 0.325).abs() < 5e-4);
    assert!((voxel_entropy(0.5) - 0.693).abs() < 5e-4);
    assert_eq!(voxel_entropy(0.0), 0.0);
    assert_eq!(voxel_entropy(1.0), 0.0);
}

#[test]
fn the_ground_truth_uses_the_octomap_key_grid() {
    let tree = octomap_sys::OcTree::new(0.03).unwrap();
    let mut x = 0.123_f64;
    for _ in 0..2000 {
        x = (x * 7919.0 + 0.377).fract();
        let p = [x * 5.0 - 2.5, (x * 13.0).fract() * 5.0 - 2.5, (x * 29.0).fract() * 3.0];
        let k = tree.coord_to_key(p).unwrap();
        assert_eq!([k.x as i64, k.y as i64, k.z as i64], p.map(|c| coord_to_key(c, 0.03)), "{p:?}");
    }
    // exact cell borders too
    for c in [0.0, 0.03, -0.03, 0.06, 2.7, -2.7] {
        assert_eq!(tree.coord_to_key([c, c, c]).unwrap().x as i64, coord_to_key(c, 0.03), "{c}");
    }
}

#[test]
fn an_empty_map_is_all_unknown() {
    let cfg = MapConfig::default();
    let map = Map::new(&cfg, &CameraConfig::default()).unwrap();
    let object = objects::builtin("table").unwrap();
    let gt = GroundTruth::compute(&object, cfg.resolution_m, cfg.gt_z_min_m);
    let m = metrics::compute(&map.tree, &cfg, &gt).unwrap();
    let cells = KeyBox::from_config(&cfg).cells();
    // cell centres in +-2.75 m: -2.745 .. 2.745, 184 per side; z in 0.05..4.05: 133
    assert_eq!(cells, 184 * 184 * 133);
    assert_eq!((m.occupied, m.free, m.unknown), (0, 0, cells));
    assert!((m.entropy - cells as f64 * std::f64::consts::LN_2).abs() < 1e-6 * m.entropy);
    assert_eq!(m.coverage, 0.0);
}

#[test]
fn metrics_count_what_a_known_frame_put_in_the_map() {
    let cfg = MapConfig { resolution_m: 0.1, ..MapConfig::default() };
    let cam = CameraConfig::default();
    let mut map = Map::new(&cfg, &cam).unwrap();
    // one ray along +x at z = 1.05 from x = 0.05 to a return at x = 1.05
    let cloud = Cloud { origin: [0.05, 0.05, 1.05], hits: vec![1.05, 0.05, 1.05], free_ends: vec![] };
    map.integrate(&cloud).unwrap();
    let object = Object { name: "cube".into(), parts: vec![Part::cuboid([1.05, 0.05, 1.05], [0.08, 0.08, 0.08])] };
    let gt = GroundTruth::compute(&object, cfg.resolution_m, cfg.gt_z_min_m);
    assert_eq!(gt.len(), 1, "a small cube inside one voxel");
    let m = metrics::compute(&map.tree, &cfg, &gt).unwrap();
    assert_eq!((m.occupied, m.free), (1, 10));
    assert_eq!(m.coverage, 1.0);
    assert!((m.covered_volume_m3 - 11.0 * 1e-3).abs() < 1e-9);
    let cells = KeyBox::from_config(&cfg).cells();
    assert_eq!(m.unknown, cells - 11);
    let p_free = octomap_sys::probability(octomap_sys::logodds(0.4));
    let p_occ = octomap_sys::probability(octomap_sys::logodds(0.7));
    let expect = (cells - 11) as f64 * std::f64::consts::LN_2 + 10.0 * voxel_entropy(p_free) + voxel_entropy(p_occ);
    assert!((m.entropy - expect).abs() < 1e-6, "{} vs {expect}", m.entropy);
}

#[test]
fn the_hidden_bottom_is_not_ground_truth() {
    let object = Object { name: "slab".into(), parts: vec![Part::cuboid([0.0, 0.0, 0.25], [2.0, 2.0, 0.5])] };
    let gt = GroundTruth::compute(&object, 0.05, 0.01);
    let bottom = coord_to_key(0.0, 0.05);
    let inner_bottom = gt
        .keys
        .iter()
        .filter(|k| {
            let c = |v: u16| focusnbv::map::key_to_coord(v as i64, 0.05);
            k.z as i64 == bottom && c(k.x).abs() < 0.9 && c(k.y).abs() < 0.9
        })
        .count();
    assert_eq!(inner_bottom, 0, "voxels of the face resting on the floor");
    // the top face is all there: 40 x 40 voxels
    let top = coord_to_key(0.5, 0.05);
    assert!(gt.keys.iter().filter(|k| k.z as i64 == top).count() >= 40 * 40);
}

#[test]
fn built_in_objects_have_the_papers_scale() {
    for name in objects::BUILTIN {
        let o = objects::builtin(name).unwrap();
        let (lo, hi) = o.bounds();
        let ext = hi - lo;
        let long = ext.x.max(ext.y);
        assert!((1.5..=4.0).contains(&long), "{name}: {long} m long");
        assert!(hi.z <= 3.0 && lo.z >= -1e-9, "{name}: z in {}..{}", lo.z, hi.z);
        assert!(o.footprint_radius() <= 2.0, "{name}: radius {}", o.footprint_radius());
    }
    assert!(objects::builtin("sofa").is_none());
    assert!(objects::resolve("sofa", 3.0).unwrap_err().is_input());
}

fn small_scan(views: usize) -> focusnbv::scan::ScanReport {
    let dir = tempfile::tempdir().unwrap();
    let opts = ScanOptions {
        object: "chair".into(),
        views: Some(views),
        map: MapConfig { resolution_m: 0.05, ..MapConfig::default() },
        ..ScanOptions::default()
    };
    let r = scan::run(&opts, dir.path(), |_, _, _| {}).unwrap();
    assert!(dir.path().join("map.bt").exists() && dir.path().join("scan.json").exists());
    r
}

#[test]
fn more_views_cover_more() {
    let few = small_scan(5);
    let all = small_scan(200);
    assert_eq!(all.steps.len(), 200);
    for w in all.steps.windows(2) {
        assert!(w[1].metrics.covered_volume_m3 >= w[0].metrics.covered_volume_m3 - 1e-12, "known volume never shrinks");
    }
    // (a single view may raise entropy a little: a miss on an occupied voxel
    // moves it towards 0.5; over the scan it falls)
    assert!(all.entropy < 0.9 * all.steps[0].metrics.entropy);
    assert!(all.covered_volume_m3 > all.steps[0].metrics.covered_volume_m3);
    assert!(all.coverage > 0.0 && all.coverage <= 1.0);
    assert!(all.coverage > few.coverage + 0.04, "200 views {} vs 5 views {}", all.coverage, few.coverage);
    assert!(all.complete && few.complete);
}
