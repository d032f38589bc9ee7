//! Planning queries on real OctoMap maps: the paper's worked example, RSV
//! gains, the focus point, RRT*, and the mirror against plain OctoMap queries.

use focusnbv::config::{CameraConfig, MapConfig, ViewSpaceConfig};
use focusnbv::geometry::{look_rotation, CameraPose, Solid};
use focusnbv::map::grid::KeyBox;
use focusnbv::map::mirror::Mirror;
use focusnbv::map::raycast::{ray_keys, VoxelQuery};
use focusnbv::map::Cloud;
use focusnbv::map::{coord_to_key, Key, Map};
use focusnbv::planning::focus::{focus_point, view_entropy, FocusConfig};
use focusnbv::planning::nbv::{rsv_gain, ViewSet};
use focusnbv::planning::rays::{cast, Fov, RayConfig, RayCounters};
use focusnbv::planning::rrt::{intermediate_nodes, plan, sample_views, FreeSpace, RrtConfig};
use focusnbv::planning::view_space::{self, View};
use focusnbv::rng::Rng;
use focusnbv::sim::camera::depth_to_cloud;
use focusnbv::sim::objects;
use focusnbv::sim::scan_rig::ScanRig;
use nalgebra::{Point3, Vector3};
use octomap_sys::{logodds, OcTree};

const R: f64 = 0.1;

fn key(x: i64, y: i64, z: i64) -> Key {
    Key { x: (32768 + x) as u16, y: (32768 + y) as u16, z: (32768 + z) as u16 }
}

/// A tree with clamping wide enough to hold p = 0.1 exactly.
fn tree() -> OcTree {
    let mut t = OcTree::new(R).unwrap();
    t.set_sensor_model(&octomap_sys::SensorModel { clamping_min: 0.01, clamping_max: 0.99, ..Default::default() })
        .unwrap();
    t
}

fn bounds(xmax: i64) -> KeyBox {
    KeyBox { min: [32768, 32768 - 5, 32768 - 5], max: [32768 + xmax, 32768 + 5, 32768 + 5] }
}

#[test]
fn the_papers_worked_example() {
    let mut t = tree();
    let free = logodds(0.1) as f32;
    // r2: three free voxels, then an occupied one
    for x in 0..3 {
        t.set_node_value(key(x, 0, 0), free).unwrap();
    }
    t.set_node_value(key(3, 0, 0), logodds(0.9) as f32).unwrap();
    // r4 (one row up): three free, then unknown within range
    for x in 0..3 {
        t.set_node_value(key(x, 1, 0), free).unwrap();
    }
    let cfg = RayConfig { max_range_m: 0.95, ..Default::default() };
    let o2 = Point3::new(0.05, 0.05, 0.05);
    let r2 = cast(&t, &bounds(5), R, &o2, &Vector3::x(), &cfg);
    assert!((r2.entropy - 0.975).abs() < 5e-4, "r2 {}", r2.entropy);
    assert_eq!(r2.hit, Some(key(3, 0, 0)));
    // six voxels in the box: three free and three unknown
    let o4 = Point3::new(0.05, 0.15, 0.05);
    let r4 = cast(&t, &bounds(5), R, &o4, &Vector3::x(), &cfg);
    // 3 x 0.325 + 3 x 0.693 (the paper rounds to 3.054)
    assert!((r4.entropy - 3.054).abs() < 1e-3, "r4 {}", r4.entropy);
    assert_eq!(r4.hit, None);
    // the authors' setting adds the occupied end voxel
    let with_end = cast(&t, &bounds(5), R, &o2, &Vector3::x(), &RayConfig { include_end_voxel: true, ..cfg });
    let h09 = focusnbv::map::voxel_entropy(0.9);
    assert!((with_end.entropy - 0.975 - h09).abs() < 5e-4);
}

#[test]
fn rear_side_voxels_are_counted_and_never_past_the_ray_end() {
    let mut t = tree();
    let free = logodds(0.1) as f32;
    let occ = logodds(0.9) as f32;
    // rays from x = 0.05 end at x = 0.95, in voxel 9
    let cfg = RayConfig { max_range_m: 0.9, ..Default::default() };
    let b = bounds(20);
    // row 0: free, free, unknown, occupied -> rear side
    t.set_node_value(key(0, 0, 0), free).unwrap();
    t.set_node_value(key(1, 0, 0), free).unwrap();
    t.set_node_value(key(3, 0, 0), occ).unwrap();
    // row 1: free, free, free, occupied -> seen from the front, not rear side
    for x in 0..3 {
        t.set_node_value(key(x, 1, 0), free).unwrap();
    }
    t.set_node_value(key(3, 1, 0), occ).unwrap();
    // row 2: unknown up to the end of the ray, occupied one voxel past it
    t.set_node_value(key(0, 2, 0), free).unwrap();
    t.set_node_value(key(10, 2, 0), occ).unwrap();
    let ray = |y: f64| cast(&t, &b, R, &Point3::new(0.05, y, 0.05), &Vector3::x(), &cfg);
    assert!(ray(0.05).rear_side);
    assert!(!ray(0.15).rear_side && ray(0.15).hit.is_some());
    // the ray ends in voxel 9: voxel 10 is beyond it
    let r = ray(0.25);
    assert_eq!(r.hit, None, "a voxel one past the ray end was read");
    assert!(!r.rear_side);
    // a view looking along +x with rays through those rows: gain counts rays
    let pose =
        CameraPose { position: Point3::new(0.05, 0.15, 0.05), rotation: look_rotation(&Vector3::x(), &Vector3::z()) };
    let view = View { id: 0, pose };
    let mut c = RayCounters::default();
    // a 0-degree FoV: only the optical axis (row 1): not rear side
    assert_eq!(rsv_gain(&t, &b, R, &view, Fov { h: 0.0, v: 0.0 }, &cfg, &mut c).unwrap(), 0);
    let view0 = View { id: 1, pose: CameraPose { position: Point3::new(0.05, 0.05, 0.05), ..pose } };
    assert_eq!(rsv_gain(&t, &b, R, &view0, Fov { h: 0.0, v: 0.0 }, &cfg, &mut c).unwrap(), 1);
    assert_eq!(c.rays_cast, 2);
    // NBV: highest gain, ties to the lowest id
    let set = ViewSet::new(vec![view, view0, View { id: 2, ..view0 }]);
    let best = set.best(&t, &b, R, Fov { h: 0.0, v: 0.0 }, &cfg, &mut c).unwrap().unwrap();
    assert_eq!((best.view, best.gain), (1, 1));
}

#[test]
fn the_focus_point_points_into_the_unknown_half() {
    // a known (free) half y < 0 and an unknown half y >= 0 of the box
    let cfg = MapConfig { resolution_m: 0.1, ..MapConfig::default() };
    let mut t = OcTree::new(0.1).unwrap();
    let kb = KeyBox::from_config(&cfg);
    for z in kb.min[2]..=kb.max[2] {
        for y in kb.min[1]..coord_to_key(0.0, 0.1) {
            for x in kb.min[0]..=kb.max[0] {
                t.set_node_value(Key { x: x as u16, y: y as u16, z: z as u16 }, -2.0).unwrap();
            }
        }
    }
    let m = Mirror::from_tree(&t, kb).unwrap();
    let mut c = RayCounters::default();
    let f =
        focus_point(&m, &kb, 0.1, &Point3::new(3.0, 0.0, 0.45), &FocusConfig::default(), &RayConfig::default(), &mut c);
    assert!(f.point.y > 0.3, "focus point {:?} in the unknown half", f.point);
    assert!(((f.point - Point3::new(3.0, 0.0, 0.45)).norm() - 2.5).abs() < 1e-9);
    assert_eq!(c.rays_cast, 19 * 19, "90 x 90 deg at 5 deg");
    // from the other side it still looks at the unknown half
    let f = focus_point(
        &m,
        &kb,
        0.1,
        &Point3::new(-3.0, 0.0, 0.45),
        &FocusConfig::default(),
        &RayConfig::default(),
        &mut c,
    );
    assert!(f.point.y > 0.3, "{:?}", f.point);
}

/// A real map: a few frames of the chair, and the view space.
fn scanned_map(views: usize, res: f64) -> (Map, Vec<View>) {
    let object = objects::builtin("chair").unwrap();
    let cam = CameraConfig::default();
    let mcfg = MapConfig { resolution_m: res, ..MapConfig::default() };
    let all = view_space::generate(&ViewSpaceConfig::default());
    let mut rig = ScanRig::new(&object, &cam).unwrap();
    let mut map = Map::new(&mcfg, &cam).unwrap();
    let mut cloud = Cloud::default();
    for i in 0..views {
        rig.place(&all[i * all.len() / views].pose);
        let img = rig.camera.render(&mut rig.scene).unwrap();
        depth_to_cloud(&img, cam.max_range_m, cam.floor_z_m, &mut cloud);
        map.integrate(&cloud).unwrap();
    }
    (map, all)
}

#[test]
fn the_mirror_answers_every_query_as_octomap_does() {
    let (map, views) = scanned_map(6, 0.05);
    let kb = KeyBox::from_config(&map.cfg);
    let mut rng = Rng::new(3);
    // random cells of the box
    for _ in 0..20000 {
        let k = Key {
            x: rng.range(kb.min[0] as f64, kb.max[0] as f64 + 1.0) as u16,
            y: rng.range(kb.min[1] as f64, kb.max[1] as f64 + 1.0) as u16,
            z: rng.range(kb.min[2] as f64, kb.max[2] as f64 + 1.0) as u16,
        };
        assert_eq!(map.mirror.log_odds(k), map.tree.log_odds(k), "{k:?}");
    }
    // the incrementally kept mirror equals one rebuilt from the tree
    let rebuilt = Mirror::from_tree(&map.tree, kb).unwrap();
    let mut ray_keys_rust = vec![];
    let mut ray_keys_octo = vec![];
    let cfg = RayConfig::default();
    let cam = CameraConfig::default();
    let (hfov, vfov) = (cam.hfov_deg().to_radians(), cam.vfov_deg.to_radians());
    let mut c = RayCounters::default();
    for _ in 0..300 {
        let o = Point3::new(rng.range(-3.5, 3.5), rng.range(-3.5, 3.5), rng.range(0.1, 2.0));
        let d = Vector3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)).normalize();
        // the Rust traversal yields OctoMap's computeRayKeys exactly
        let e = o + d * cfg.max_range_m;
        ray_keys_rust.clear();
        ray_keys([o.x as f32, o.y as f32, o.z as f32], [e.x as f32, e.y as f32, e.z as f32], 0.05, |k| {
            ray_keys_rust.push(k);
            true
        });
        map.tree.compute_ray_keys([o.x, o.y, o.z], [e.x, e.y, e.z], &mut ray_keys_octo).unwrap();
        assert_eq!(ray_keys_rust, ray_keys_octo);
        // and every ray query answers the same on the mirror and on OctoMap
        let a = cast(&map.mirror, &kb, 0.05, &o, &d, &cfg);
        let b = cast(&map.tree, &kb, 0.05, &o, &d, &cfg);
        let r = cast(&rebuilt, &kb, 0.05, &o, &d, &cfg);
        assert_eq!(a, b);
        assert_eq!(a, r);
    }
    for v in views.iter().step_by(17) {
        let (mut c1, mut c2) = (RayCounters::default(), RayCounters::default());
        assert_eq!(
            rsv_gain(&map.mirror, &kb, 0.05, v, Fov { h: hfov, v: vfov }, &cfg, &mut c1).unwrap(),
            rsv_gain(&map.tree, &kb, 0.05, v, Fov { h: hfov, v: vfov }, &cfg, &mut c2).unwrap()
        );
        assert_eq!(c1, c2);
        let fc = FocusConfig::default();
        assert_eq!(
            focus_point(&map.mirror, &kb, 0.05, &v.pose.position, &fc, &cfg, &mut c),
            focus_point(&map.tree, &kb, 0.05, &v.pose.position, &fc, &cfg, &mut c)
        );
        assert_eq!(
            view_entropy(&map.mirror, &kb, 0.05, &v.pose, Fov { h: hfov, v: vfov }, &cfg, &mut c),
            view_entropy(&map.tree, &kb, 0.05, &v.pose, Fov { h: hfov, v: vfov }, &cfg, &mut c)
        );
    }
}

#[test]
fn rrt_star_finds_a_free_connected_path_and_samples_valid_views() {
    let obstacles = [
        Solid::Box { center: Point3::new(2.4, 2.4, 0.5), half: Vector3::new(0.3, 0.3, 0.5), yaw: 0.3 },
        Solid::Cylinder { center: Point3::new(0.0, 3.4, 0.0), radius: 0.3, z_min: 0.0, z_max: 1.2 },
    ];
    let cfg = RrtConfig::default();
    let space = FreeSpace { obstacles: &obstacles, cfg };
    let start = Point3::new(3.0, 0.0, 0.45);
    let goal = Point3::new(-3.0, 0.3, 0.45);
    let a = plan(&start, &goal, &space, &mut Rng::new(7));
    assert!(a.found(), "path within {} iterations", a.iterations);
    assert!(a.iterations <= 5000);
    assert_eq!(a.path.first(), Some(&start));
    assert_eq!(a.path.last(), Some(&goal));
    for w in a.path.windows(2) {
        // extensions are 0.5 m; rewiring joins nodes up to the rewire radius
        assert!((w[1] - w[0]).norm() <= cfg.rewire_radius_m + 1e-9);
        assert!(space.edge(&w[0], &w[1]), "collision-free edge");
    }
    // half way round the forbidden cylinder: no shorter than the arc's chord bound
    assert!(a.cost >= std::f64::consts::PI * 2.87 * 0.9 && a.cost < std::f64::consts::PI * 3.6);
    // the same seed, the same path; another seed, another tree
    let b = plan(&start, &goal, &space, &mut Rng::new(7));
    assert_eq!(a, b);
    assert_ne!(a.nodes, plan(&start, &goal, &space, &mut Rng::new(8)).nodes);
    // intermediate nodes and their sampled views
    let nodes = intermediate_nodes(&a.path, &cfg);
    assert!(!nodes.is_empty());
    for n in &nodes {
        assert!((n - start).norm() > 1.0 && (n - goal).norm() > 1.0);
        let mut rng = Rng::new(11);
        let views = sample_views(n, &space, &mut rng);
        assert_eq!(views.len(), 20);
        for v in &views {
            let r = (v.position - n).norm();
            assert!((0.05 - 1e-9..=0.4 + 1e-9).contains(&r), "radius {r}");
            assert!(space.contains(&v.position));
            let l = v.optical_axis();
            let facing = Vector3::new(-v.position.x, -v.position.y, 0.0).normalize();
            let pitch = l.z.asin();
            let yaw = (Vector3::new(l.x, l.y, 0.0).normalize().dot(&facing)).clamp(-1.0, 1.0).acos();
            assert!(pitch.abs() <= std::f64::consts::FRAC_PI_6 + 1e-9 && yaw <= std::f64::consts::FRAC_PI_6 + 1e-9);
        }
        assert_eq!(views, sample_views(n, &space, &mut Rng::new(11)));
    }
}

/// The chair's map at 0.05 m from 160 x 120 frames at `views` of the view
/// space, with floor returns mapped occupied (the authors' ground filter
/// filters nothing); its camera, map settings and the view space.
fn chair_with_occupied_floor(views: &[usize]) -> (Map, CameraConfig, MapConfig, Vec<View>) {
    let object = objects::builtin("chair").unwrap();
    let cam = CameraConfig { width: 160, height: 120, floor_z_m: -1000.0, ..CameraConfig::default() };
    let mcfg = MapConfig { resolution_m: 0.05, ..MapConfig::default() };
    let all = view_space::generate(&ViewSpaceConfig::default());
    let mut rig = ScanRig::new(&object, &cam).unwrap();
    let mut map = Map::new(&mcfg, &cam).unwrap();
    let mut cloud = Cloud::default();
    for &i in views {
        rig.place(&all[i].pose);
        let img = rig.camera.render(&mut rig.scene).unwrap();
        depth_to_cloud(&img, cam.max_range_m, cam.floor_z_m, &mut cloud);
        map.integrate(&cloud).unwrap();
    }
    (map, cam, mcfg, all)
}

#[test]
fn the_nbv_on_several_threads_is_the_nbv_on_one() {
    use focusnbv::planning::rays::RsvGain;
    let (map, cam, mcfg, all) = chair_with_occupied_floor(&[0, 37, 81]);
    let kb = KeyBox::from_config(&mcfg).with_floor(0.05);
    let fov = Fov { h: cam.hfov_deg().to_radians(), v: cam.vfov_deg.to_radians() };
    // some views already visited: the shares are not all the same length
    let set = ViewSet::new(all.into_iter().filter(|v| v.id % 7 != 3).collect());
    for rsv_gain in [RsvGain::RearSide, RsvGain::AnyOccupied] {
        let cfg = RayConfig { rsv_gain, ..RayConfig::default() };
        let mut c1 = RayCounters::default();
        let one = set.best(&map.mirror, &kb, 0.05, fov, &cfg, &mut c1).unwrap().unwrap();
        assert!(one.gain > 0 && one.gains.iter().filter(|g| g.1 > 0).count() > 10, "{rsv_gain:?}: a map with gains");
        for threads in [2, 3, 8, 400] {
            let mut c = RayCounters::default();
            let many = set.best_on_threads(&map.mirror, &kb, 0.05, fov, &cfg, &mut c, threads).unwrap().unwrap();
            assert_eq!(many.gains, one.gains, "{rsv_gain:?} on {threads} threads: every view's gain, in id order");
            assert_eq!((many.view, many.gain), (one.view, one.gain), "{rsv_gain:?} on {threads} threads");
            assert_eq!(c, c1, "{rsv_gain:?} on {threads} threads: rays and voxels counted");
        }
    }
    // the authors' rays need the OctoMap: refused on threads as on one
    let cfg = RayConfig { rsv_gain: RsvGain::PastTheEnd, ..RayConfig::default() };
    let mut c = RayCounters::default();
    assert!(set.best_on_threads(&map.mirror, &kb, 0.05, fov, &cfg, &mut c, 2).is_err());
}

#[test]
fn the_authors_rsv_counts_every_ray_that_reaches_an_occupied_voxel_floor_included() {
    use focusnbv::planning::rays::{AngleRange, RsvGain};
    // their grid: yaw -37..33, pitch -30..25 in 5 deg steps = 15 x 12 rays
    let step = 5f64.to_radians();
    assert_eq!(AngleRange::Deg([-37.0, 33.0]).angles(0.0, step).len(), 15);
    assert_eq!(AngleRange::Deg([-30.0, 25.0]).angles(0.0, step).len(), 12);
    assert_eq!(AngleRange::Fov.angles(75f64.to_radians(), step).len(), 15, "-35..35");
    // a map of the chair with the floor mapped occupied, as their ground filter leaves it
    let (map, cam, mcfg, all) = chair_with_occupied_floor(&[0, 50, 100, 150]);
    let kb = KeyBox::from_config(&mcfg);
    let with_floor = kb.with_floor(0.05);
    let fov = Fov { h: cam.hfov_deg().to_radians(), v: cam.vfov_deg.to_radians() };
    let paper = RayConfig::default();
    let authors = RayConfig {
        rsv_gain: RsvGain::AnyOccupied,
        rsv_h_deg: AngleRange::Deg([-37.0, 33.0]),
        rsv_v_deg: AngleRange::Deg([-30.0, 25.0]),
        ..paper
    };
    let rear_side_grid = RayConfig { rsv_gain: RsvGain::RearSide, ..authors };
    // the oracle: OctoMap's own computeRayKeys over the OcTree (not our port
    // over the mirror) to max range, keys outside the box skipped; a ray
    // counts for any-occupied when it meets an occupied key, for rear side
    // when the in-box key before that one is unknown
    let step = authors.angular_step_deg.to_radians();
    let oracle = |v: &View, bounds: &KeyBox| -> (u32, u32) {
        let dirs = focusnbv::planning::rays::grid_rays(
            &v.pose.rotation,
            &authors.rsv_h_deg.angles(fov.h, step),
            &authors.rsv_v_deg.angles(fov.v, step),
            0.0,
        );
        let (mut any, mut rear) = (0, 0);
        let mut keys = Vec::new();
        for d in dirs {
            let o = v.pose.position;
            let e = o + d * authors.max_range_m;
            let (o32, e32) = ([o.x as f32, o.y as f32, o.z as f32], [e.x as f32, e.y as f32, e.z as f32]);
            let (o, e) = (o32.map(f64::from), e32.map(f64::from));
            map.tree.compute_ray_keys(o, e, &mut keys).unwrap();
            let mut prev: Option<bool> = None;
            for k in &keys {
                if !bounds.contains(k) {
                    prev = None;
                    continue;
                }
                let n = map.tree.search_key(*k, octomap_sys::TREE_DEPTH).unwrap();
                if n.known && n.log_odds >= 0.0 {
                    any += 1;
                    rear += u32::from(prev == Some(false));
                    break;
                }
                prev = Some(n.known);
            }
        }
        (any, rear)
    };
    let (mut floor_raised, mut some_front) = (false, false);
    for v in all.iter().step_by(23) {
        let mut c = RayCounters::default();
        let any = rsv_gain(&map.mirror, &with_floor, 0.05, v, fov, &authors, &mut c).unwrap();
        assert_eq!(c.rays_cast, 180);
        let rear = rsv_gain(&map.mirror, &with_floor, 0.05, v, fov, &rear_side_grid, &mut c).unwrap();
        assert_eq!((any, rear), oracle(v, &with_floor), "view {}: any-occupied, rear-side", v.id);
        let no_floor = rsv_gain(&map.mirror, &kb, 0.05, v, fov, &authors, &mut c).unwrap();
        assert_eq!(no_floor, oracle(v, &kb).0, "view {}: without the floor layer", v.id);
        floor_raised |= any > no_floor;
        some_front |= any > rear;
    }
    assert!(floor_raised, "floor voxels count for some view");
    assert!(some_front, "rays that meet a voxel seen from the front count for some view");
    let _ = paper;
}

/// Builds `tools/authors_rsv.cc` (the authors' RSV loop against Debian's
/// OctoMap) as their catkin package builds it: no optimisation flags.
fn authors_harness() -> std::path::PathBuf {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let bin = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("authors_rsv");
    let out = std::process::Command::new("g++")
        .args(["-std=c++17", "-O0"])
        .arg(root.join("tools/authors_rsv.cc"))
        .args(["-loctomap", "-loctomath", "-o"])
        .arg(&bin)
        .output()
        .expect("g++ (make setup installs it)");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    bin
}

#[test]
fn the_authors_past_the_end_gain_is_what_their_compiled_loop_counts() {
    use focusnbv::planning::authors_rsv::{harness_input, parse_harness_output, HarnessRow};
    use focusnbv::planning::rays::{AngleRange, RsvGain};
    // the chair with the floor mapped occupied, a few frames in (their setting)
    let (map, cam, mcfg, all) = chair_with_occupied_floor(&[0, 37, 81]);
    let dir = tempfile::tempdir().unwrap();
    map.tree.write_binary(&dir.path().join("map.bt")).unwrap();
    let fov = Fov { h: cam.hfov_deg().to_radians(), v: cam.vfov_deg.to_radians() };
    let cfg = RayConfig {
        rsv_gain: RsvGain::PastTheEnd,
        rsv_h_deg: AngleRange::Deg([-37.0, 33.0]),
        rsv_v_deg: AngleRange::Deg([-30.0, 25.0]),
        ..RayConfig::default()
    };
    // every view in one call, in id order, as their node evaluates them
    let rays = harness_input(&all, fov, &cfg);
    std::fs::write(dir.path().join("rays.txt"), rays).unwrap();
    let out = std::process::Command::new(authors_harness())
        .arg(dir.path().join("map.bt"))
        .arg(dir.path().join("rays.txt"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = parse_harness_output(&String::from_utf8(out.stdout).unwrap()).unwrap();
    assert_eq!(rows.len(), all.len());
    let kb = KeyBox::from_config(&mcfg).with_floor(0.05);
    let mut c = RayCounters::default();
    let ours = ViewSet::new(all.clone()).best(&map.tree, &kb, 0.05, fov, &cfg, &mut c).unwrap().unwrap();
    assert_eq!(c.rays_cast, 200 * 180);
    let (mut below_any, mut not_rear) = (0, 0);
    for (row, (id, gain)) in rows.iter().zip(&ours.gains) {
        let HarnessRow { view: hid, as_compiled, model, any_hit, rear_side } = *row;
        assert_eq!(hid, *id);
        assert_eq!(as_compiled, model, "view {id}: glibc hands each KeyRay the previous one's block");
        assert_eq!(*gain, as_compiled, "view {id}: ours and their loop");
        assert!(as_compiled <= any_hit);
        below_any += u32::from(as_compiled < any_hit);
        not_rear += u32::from(as_compiled != rear_side);
    }
    let total = |f: fn(&HarnessRow) -> u32| rows.iter().map(f).sum::<u32>();
    eprintln!(
        "200 views: as compiled {}, any hit {}, rear side {}",
        total(|r| r.as_compiled),
        total(|r| r.any_hit),
        total(|r| r.rear_side)
    );
    // the stale slot is neither "any occupied" nor the rear-side test
    assert!(below_any > 20 && not_rear > 20, "{below_any} views below any-hit, {not_rear} off rear-side");
    // a mirror cannot answer it
    let err = rsv_gain(&map.mirror, &kb, 0.05, &all[0], fov, &cfg, &mut c).unwrap_err();
    assert!(err.to_string().contains("past_the_end"), "{err}");
}
