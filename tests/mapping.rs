//! Map metrics and scans on real MuJoCo and real OctoMap.

use focusnbv::config::{CameraConfig, MapConfig};
use focusnbv::episode::EpisodeConfig;
use focusnbv::evaluation::ground_truth::{surface_keys, GroundTruth, GtConfig, GtMode, ReferenceScan};
use focusnbv::evaluation::metrics::{self, Covered};
use focusnbv::map::grid::KeyBox;
use focusnbv::map::Cloud;
use focusnbv::map::{coord_to_key, voxel_entropy, Map};
use focusnbv::scan::{self, ScanOptions};
use focusnbv::sim::objects::{self, Fit, Object, ObjectConfig, ObjectScale, Part};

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
    let gt = GroundTruth::surface(&object, cfg.resolution_m, cfg.gt_z_min_m);
    let m = metrics::compute(&map.tree, &cfg, &gt, &mut Covered::new()).unwrap();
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
    let gt = GroundTruth::surface(&object, cfg.resolution_m, cfg.gt_z_min_m);
    assert_eq!(gt.len(), 1, "a small cube inside one voxel");
    let m = metrics::compute(&map.tree, &cfg, &gt, &mut Covered::new()).unwrap();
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
    let gt = GroundTruth::surface(&object, 0.05, 0.01);
    let bottom = coord_to_key(0.0, 0.05);
    let inner_bottom = gt
        .surface
        .iter()
        .filter(|k| {
            let c = |v: u16| focusnbv::map::key_to_coord(v as i64, 0.05);
            k.z as i64 == bottom && c(k.x).abs() < 0.9 && c(k.y).abs() < 0.9
        })
        .count();
    assert_eq!(inner_bottom, 0, "voxels of the face resting on the floor");
    // the top face is all there: 40 x 40 voxels
    let top = coord_to_key(0.5, 0.05);
    assert!(gt.surface.iter().filter(|k| k.z as i64 == top).count() >= 40 * 40);
}

fn placed(name: &str) -> Object {
    let cfg = EpisodeConfig::default();
    objects::resolve(name, &cfg.object, &cfg.fit()).unwrap()
}

#[test]
fn built_in_objects_are_scaled_like_the_authors_and_fit_the_scene() {
    let cfg = EpisodeConfig::default();
    let fit = cfg.fit();
    assert!((fit.max_radius_m - 2.5).abs() < 1e-12 && (fit.max_height_m - 4.05).abs() < 1e-12);
    for name in objects::BUILTIN {
        let o = placed(name);
        let (lo, hi) = o.extent();
        let diag = (hi - lo).norm();
        let r = o.extreme_radius();
        // 5.8 m diagonal unless a limit shrank it, and then it touches that limit
        assert!(diag <= 5.8 + 1e-9, "{name}: diagonal {diag}");
        // (the sub-voxel grid offset moves it by less than a voxel)
        let touches = (r - fit.max_radius_m).abs() < 0.03 || (hi.z - lo.z - fit.max_height_m).abs() < 1e-9;
        assert!((diag - 5.8).abs() < 1e-9 || touches, "{name}: diagonal {diag}, radius {r}, top {}", hi.z);
        assert!(r <= fit.max_radius_m + 1e-9 && hi.z <= fit.max_height_m + 1e-9, "{name}");
        // centred on the axis, standing on the floor (sunk by less than a voxel)
        assert!(((hi.x + lo.x) / 2.0).abs() < 0.03 && ((hi.y + lo.y) / 2.0).abs() < 0.03, "{name}");
        assert!(lo.z <= 0.0 && lo.z > -0.03, "{name}: bottom at {}", lo.z);
    }
    // the other rules
    let raw = objects::builtin("table").unwrap();
    let (lo, hi) = raw.extent();
    let f = |scale| {
        let c = ObjectConfig { scale, grid_offset: false, ..ObjectConfig::default() };
        let (l, h) = objects::place(raw.clone(), &c, &fit).unwrap().extent();
        h - l
    };
    assert!((f(ObjectScale::Longest(3.0)).max() - 3.0).abs() < 1e-9);
    assert!((f(ObjectScale::Factor(0.5)) - (hi - lo) * 0.5).norm() < 1e-9);
    // a factor is not fitted, but one that reaches into the robot's ring is refused
    let c = ObjectConfig { scale: ObjectScale::Factor(1000.0), grid_offset: false, ..ObjectConfig::default() };
    let e = objects::place(raw.clone(), &c, &fit).unwrap_err();
    assert!(e.is_input() && e.to_string().contains("factor:1000") && e.to_string().contains("table"), "{e}");
    assert!(objects::builtin("sofa").is_none());
    let e = objects::resolve("sofa", &cfg.object, &fit).unwrap_err();
    assert!(e.is_input() && e.to_string().contains("sofa"), "{e}");
    for bad in ["diagonal", "diagonal:-1", "size:3", "factor:x"] {
        assert!(ObjectScale::parse(bad).unwrap_err().is_input(), "{bad}");
    }
}

#[test]
fn no_face_of_a_placed_object_lies_on_a_voxel_boundary() {
    for res in [0.03, 0.05] {
        let cfg = EpisodeConfig::default();
        let fit = Fit { resolution_m: res, ..cfg.fit() };
        for name in objects::BUILTIN {
            let o = objects::resolve(name, &cfg.object, &fit).unwrap();
            let faces = o.axis_aligned_faces();
            for (axis, coords) in faces.iter().enumerate() {
                assert!(!coords.is_empty());
                for c in coords {
                    let f = (c / res).rem_euclid(1.0);
                    let d = f.min(1.0 - f) * res;
                    assert!(d > 2e-4, "{name} at {res} m: a face at {c} (axis {axis}) is {d} m from a boundary");
                }
            }
        }
        // without the offset the table's authored faces do sit on boundaries
        if res == 0.03 {
            let raw = objects::builtin("chair").unwrap();
            let on = raw.axis_aligned_faces()[0].iter().any(|c| ((c / 0.03).round() * 0.03 - c).abs() < 1e-9);
            assert!(on, "the authored chair has a face on the 0.03 m grid (x = -0.87)");
        }
    }
}

#[test]
fn coverage_is_cumulative_while_the_map_may_lose_voxels() {
    let cfg = MapConfig { resolution_m: 0.1, ..MapConfig::default() };
    let cam = CameraConfig::default();
    let mut map = Map::new(&cfg, &cam).unwrap();
    let object = Object { name: "cube".into(), parts: vec![Part::cuboid([1.05, 0.05, 1.05], [0.08, 0.08, 0.08])] };
    let gt = GroundTruth::surface(&object, cfg.resolution_m, cfg.gt_z_min_m);
    let mut covered = Covered::new();
    let m0 = metrics::compute(&map.tree, &cfg, &gt, &mut covered).unwrap();
    assert_eq!((m0.coverage, m0.map_coverage), (0.0, 0.0));
    let hit = Cloud { origin: [0.05, 0.05, 1.05], hits: vec![1.05, 0.05, 1.05], free_ends: vec![] };
    map.integrate(&hit).unwrap();
    let m1 = metrics::compute(&map.tree, &cfg, &gt, &mut covered).unwrap();
    assert_eq!((m1.coverage, m1.map_coverage, m1.surface_coverage), (1.0, 1.0, 1.0));
    // rays through the voxel free it (one hit at 0.7, then misses at 0.4)
    let through = Cloud { origin: [0.05, 0.05, 1.05], hits: vec![3.05, 0.05, 1.05], free_ends: vec![] };
    for _ in 0..3 {
        map.integrate(&through).unwrap();
    }
    let m2 = metrics::compute(&map.tree, &cfg, &gt, &mut covered).unwrap();
    assert_eq!(m2.map_coverage, 0.0, "the voxel is free now");
    assert_eq!(m2.coverage, 1.0, "and stays covered");
    // a fresh covered set sees only the present
    assert_eq!(metrics::compute(&map.tree, &cfg, &gt, &mut Covered::new()).unwrap().coverage, 0.0);
}

fn reference(views: u32) -> ReferenceScan {
    let gt = GtConfig { scan_width: 160, scan_height: 120, ..GtConfig::default() };
    let vs = focusnbv::config::ViewSpaceConfig { positions: views, ..Default::default() };
    ReferenceScan::new(&vs, 0.25, 0.70, &CameraConfig::default(), &gt)
}

#[test]
fn the_observable_ground_truth_is_the_surface_the_reference_scan_sees() {
    let o = placed("table");
    let res = 0.05;
    let scan = reference(20);
    assert_eq!(scan.heights, vec![0.45, 0.25, 0.70]);
    let dir = tempfile::tempdir().unwrap();
    let gt_cfg = GtConfig::default();
    let gt = GroundTruth::build(&o, res, 0.01, &gt_cfg, &scan, Some(dir.path()), &mut |_, _| Ok(())).unwrap();
    let surface = surface_keys(&o, res, 0.01);
    assert_eq!(gt.surface, surface);
    let n = gt.observable_len.unwrap();
    assert_eq!(gt.len(), n);
    assert!(n > surface.len() / 5 && n < surface.len(), "{n} of {}", surface.len());
    // the table top's upper face (above every camera) is not observable; its
    // underside is
    let (_, hi) = o.extent();
    let top = coord_to_key(hi.z - 1e-6, res);
    let inner = |k: &focusnbv::map::Key| {
        let c = |v: u16| focusnbv::map::key_to_coord(v as i64, res);
        c(k.x).abs() < 1.0 && c(k.y).abs() < 0.5
    };
    let top_keys: Vec<usize> =
        (0..surface.len()).filter(|&i| surface[i].z as i64 == top && inner(&surface[i])).collect();
    assert!(!top_keys.is_empty());
    assert!(top_keys.iter().all(|&i| !gt.counts(i)), "the upper face is hidden from every view");
    // the cache answers the same, and is keyed by the scan's settings
    let again = GroundTruth::build(&o, res, 0.01, &gt_cfg, &scan, Some(dir.path()), &mut |_, _| {
        panic!("rendered although cached")
    })
    .unwrap();
    assert_eq!(again.observable, gt.observable);
    assert_eq!(GroundTruth::cached_observable(&o, res, 0.01, &scan, dir.path()), Some(n));
    assert_eq!(GroundTruth::cached_observable(&o, res, 0.01, &reference(10), dir.path()), None);
    // a damaged cache file is recomputed
    let f = std::fs::read_dir(dir.path().join("gt")).unwrap().next().unwrap().unwrap().path();
    std::fs::write(&f, b"{ not json").unwrap();
    let mut rendered = 0;
    let fixed = GroundTruth::build(&o, res, 0.01, &gt_cfg, &scan, Some(dir.path()), &mut |_, _| {
        rendered += 1;
        Ok(())
    })
    .unwrap();
    assert_eq!(fixed.observable, gt.observable);
    assert_eq!(rendered, 300, "20 positions x 5 orientations x 3 heights");
    // surface mode counts every surface voxel
    let s = GroundTruth::build(
        &o,
        res,
        0.01,
        &GtConfig { mode: GtMode::Surface, ..gt_cfg },
        &scan,
        Some(dir.path()),
        &mut |_, _| Ok(()),
    )
    .unwrap();
    assert_eq!(s.len(), surface.len());
    // one ring: the view height only; what it sees the three rings see too
    let one = GtConfig { scan_width: 160, scan_height: 120, rings: 1, ..GtConfig::default() };
    let scan1 = ReferenceScan::new(&scan.views, 0.25, 0.70, &CameraConfig::default(), &one);
    assert_eq!(scan1.heights, vec![0.45]);
    let mut rendered = 0;
    let g1 = GroundTruth::build(&o, res, 0.01, &one, &scan1, Some(dir.path()), &mut |_, _| {
        rendered += 1;
        Ok(())
    })
    .unwrap();
    assert_eq!(rendered, 100);
    let n1 = g1.observable_len.unwrap();
    assert!((0..surface.len()).all(|i| !g1.counts(i) || gt.counts(i)));
    assert!(n1 < n, "one ring sees less: {n1} of {n}");
}

fn small_scan(views: usize) -> focusnbv::scan::ScanReport {
    let dir = tempfile::tempdir().unwrap();
    let opts = ScanOptions {
        object: "chair".into(),
        views: Some(views),
        map: MapConfig { resolution_m: 0.05, ..MapConfig::default() },
        camera: CameraConfig { width: 160, height: 120, ..CameraConfig::default() },
        gt: GtConfig { scan_width: 160, scan_height: 120, ..GtConfig::default() },
        cache_dir: Some(std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cache")),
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
    for w in all.steps.windows(2) {
        assert!(w[1].metrics.coverage >= w[0].metrics.coverage, "cumulative coverage never falls");
        assert!(w[1].metrics.surface_coverage >= w[0].metrics.surface_coverage);
    }
    // the views see most of what the reference scan saw, but not all the surface
    assert!(all.coverage > 0.8 && all.surface_coverage < all.coverage, "{} {}", all.coverage, all.surface_coverage);
    assert!(all.observable_voxels < all.surface_voxels);
    assert!(all.complete && few.complete);
}

/// The episode's map path at the paper's 640 x 480 (discretized, far returns
/// and no-return pixels among the frames): the threaded pipeline, the serial
/// one and OctoMap's own `insertPointCloud(discretize = true)` of the same
/// frames write byte-identical `.bt` files.
#[test]
fn the_threaded_and_serial_pipelines_equal_octomap_on_full_size_frames() {
    use focusnbv::config::ViewSpaceConfig;
    use focusnbv::map::pipeline::PipelinedMap;
    use focusnbv::planning::view_space;
    use focusnbv::sim::camera::depth_to_cloud;
    use focusnbv::sim::scan_rig::ScanRig;
    // the floor mapped as occupied (OctoMap has no free-only ends of its own;
    // no-return pixels are points beyond max range, as OctoMap takes them)
    let cam = CameraConfig { floor_z_m: -1000.0, ..CameraConfig::default() };
    let mcfg = MapConfig::default();
    let views = view_space::generate(&ViewSpaceConfig::default());
    let mut rig = ScanRig::new(&placed("chair"), &cam).unwrap();
    // the threaded map also feeds a planning map at 0.12 m, as Table III's
    let planning = MapConfig { planning_resolution_m: 0.12, ..mcfg };
    let mut threaded = PipelinedMap::new(Map::new(&planning, &cam).unwrap(), true).unwrap();
    let mut coarse = octomap_sys::OcTree::new(0.12).unwrap();
    coarse.set_sensor_model(&mcfg.sensor_model()).unwrap();
    let mut serial = PipelinedMap::new(Map::new(&mcfg, &cam).unwrap(), false).unwrap();
    assert!(serial.map().unwrap().discretize, "640 x 480 frames are discretized");
    let mut octomap = octomap_sys::OcTree::new(mcfg.resolution_m).unwrap();
    octomap.set_sensor_model(&mcfg.sensor_model()).unwrap();
    let mut cloud = Cloud::default();
    let (mut far, mut none) = (0, 0);
    for v in views.iter().step_by(29) {
        rig.place(&v.pose);
        let img = rig.camera.render(&mut rig.scene).unwrap();
        depth_to_cloud(&img, cam.max_range_m, cam.floor_z_m, &mut cloud);
        threaded.integrate(&cloud).unwrap();
        serial.integrate(&cloud).unwrap();
        let o = cloud.origin;
        let range = |p: &[f32]| ((p[0] - o[0]).powi(2) + (p[1] - o[1]).powi(2) + (p[2] - o[2]).powi(2)).sqrt();
        far += cloud.hits.chunks(3).filter(|p| range(p) as f64 > cam.max_range_m).count();
        none += cloud.free_ends.len() / 3;
        let mut all = cloud.hits.clone();
        all.extend_from_slice(&cloud.free_ends);
        octomap.insert_point_cloud(&all, o, cam.max_range_m, false, true).unwrap();
        coarse.insert_point_cloud(&all, o, cam.max_range_m, false, true).unwrap();
    }
    assert!(far > 0 && none > 0, "far returns {far}, no-return pixels {none}");
    let dir = tempfile::tempdir().unwrap();
    let bytes = |name: &str, t: &mut octomap_sys::OcTree| {
        let p = dir.path().join(name);
        t.write_binary(&p).unwrap();
        std::fs::read(p).unwrap()
    };
    // every leaf's log-odds, not only the .bt's maximum-likelihood states
    let leaves = |t: &octomap_sys::OcTree| {
        let mut v = vec![];
        t.leaves_in_box([-10.0, -10.0, -1.0], [10.0, 10.0, 6.0], &mut v).unwrap();
        let mut v: Vec<_> = v.iter().map(|l| (l.key, l.depth, l.log_odds.to_bits())).collect();
        v.sort();
        v
    };
    let want = leaves(&octomap);
    assert!(want.len() > 100_000, "{} leaves", want.len());
    assert!(leaves(&threaded.map().unwrap().tree) == want, "threaded leaves differ from insertPointCloud's");
    assert!(leaves(&serial.map().unwrap().tree) == want, "serial leaves differ from insertPointCloud's");
    let a = bytes("threaded.bt", &mut threaded.map().unwrap().tree);
    let b = bytes("serial.bt", &mut serial.map().unwrap().tree);
    let c = bytes("octomap.bt", &mut octomap);
    assert!(a == b, "threaded and serial maps differ");
    assert!(a == c, "the pipeline's map differs from insertPointCloud's");
    // the planning map is OctoMap's at 0.12 m, and planning reads its mirror
    let mut m = threaded.map().unwrap();
    let bounds = KeyBox::from_config(&mcfg);
    let view = m.planning_view(&bounds);
    assert_eq!(view.resolution, 0.12);
    let want = focusnbv::map::mirror::Mirror::from_tree(&coarse, view.bounds.with_floor(0.12)).unwrap();
    let kb = view.bounds.with_floor(0.12);
    let mut known = 0;
    for x in kb.min[0]..=kb.max[0] {
        for y in kb.min[1]..=kb.max[1] {
            for z in kb.min[2]..=kb.max[2] {
                let k = octomap_sys::Key { x: x as u16, y: y as u16, z: z as u16 };
                use focusnbv::map::raycast::VoxelQuery;
                assert_eq!(view.mirror.log_odds(k), want.log_odds(k), "planning mirror at {k:?}");
                known += usize::from(want.log_odds(k).is_some());
            }
        }
    }
    assert!(known > 1000, "{known} known coarse voxels");
    let p = bytes("planning.bt", &mut m.planning.as_mut().unwrap().tree);
    assert!(p == bytes("coarse.bt", &mut coarse), "the planning map differs from OctoMap's at 0.12 m");
}
