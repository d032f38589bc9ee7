//! The safe API at its edges: whatever a caller passes ends in a value or an
//! error, never in undefined behaviour (rays longer than OctoMap's KeyRay,
//! ends on the tree's outermost voxels, one slice passed twice, damaged or
//! truncated `.bt` files).

use octomap_sys::{Key, Leaf, OcTree};

fn leaves(t: &OcTree) -> Vec<(Key, u32, f32)> {
    let mut v: Vec<Leaf> = Vec::new();
    t.leaves_in_box([-4000.0; 3], [4000.0; 3], &mut v).unwrap();
    let mut out: Vec<(Key, u32, f32)> = v.iter().map(|l| (l.key, l.depth, l.log_odds)).collect();
    out.sort_by_key(|a| (a.0, a.1));
    out
}

/// At 0.01 m the tree spans +-327 m: a ray corner to corner crosses about
/// 180 000 keys, beyond the 100 000 of OctoMap's KeyRay.
#[test]
fn a_ray_longer_than_octomaps_key_ray_is_an_error_not_an_overrun() {
    let mut t = OcTree::new(0.01).unwrap();
    let far = [300.0f32, 300.0, 300.0];
    let origin = [-300.0f32, -300.0, -300.0];
    for discretize in [false, true] {
        let e = t.insert_point_cloud(&far, origin, -1.0, false, discretize).unwrap_err();
        assert!(e.to_string().contains("KeyRay"), "{e}");
        // a max range makes the same point's ray short
        t.insert_point_cloud(&far, origin, 5.0, false, discretize).unwrap();
    }
    assert!(t.insert_point_cloud(&far, origin, f64::NAN, false, false).is_err());
    // a huge or infinite max range clips nothing: the same long ray, the same error
    for huge in [1e30, f64::MAX, f64::INFINITY] {
        for discretize in [false, true] {
            let e = t.insert_point_cloud(&far, origin, huge, false, discretize).unwrap_err();
            assert!(e.to_string().contains("KeyRay"), "{huge}: {e}");
        }
        // and a short ray under it is inserted
        t.insert_point_cloud(&[1.0, 0.0, 0.0], [0.0; 3], huge, false, true).unwrap();
    }
    // discretized, a point beyond the tree's range would wrap round (OctoMap keys it unchecked)
    let e = t.insert_point_cloud(&[400.0, 0.0, 0.0], [0.0; 3], -1.0, false, true).unwrap_err();
    assert!(e.to_string().contains("outside the tree's range"), "{e}");
    t.insert_point_cloud(&[400.0, 0.0, 0.0], [0.0; 3], -1.0, false, false).unwrap();
    let mut keys = vec![];
    let e = t.compute_ray_keys([-300.0; 3], [300.0; 3], &mut keys).unwrap_err();
    assert!(e.to_string().contains("KeyRay"), "{e}");
    // just under the capacity: 99 000 keys
    assert!(t.compute_ray_keys([-300.0, -300.0, 0.005], [195.0, 195.0, 0.005], &mut keys).unwrap());
    assert!(keys.len() > 98_000, "{}", keys.len());
    // outside the tree's range: no keys, as computeRayKeys says
    assert!(!t.compute_ray_keys([0.0; 3], [1000.0, 0.0, 0.0], &mut keys).unwrap());
    // the tracer (no KeyRay) takes a long ray and clears its keys...
    let mut u = OcTree::new(0.01).unwrap();
    u.integrate_frame(&[300.0, 0.0, 0.0], &[], [-300.0, 0.0, 0.0], 2000.0, false, false).unwrap();
    assert!(u.search([0.0, 0.0, 0.0]).unwrap().known);
    // ...but not a frame whose key box needs a bit grid of terabytes
    let e = u.integrate_frame(&far, &[], origin, 2000.0, false, false).unwrap_err();
    assert!(e.to_string().contains("bit grid"), "{e}");
}

/// The tracer steps one voxel past a ray's end at most; an end on the
/// tree's outermost keys would step out of its grid: refused.
#[test]
fn ray_ends_on_the_outermost_voxels_are_refused_and_their_neighbours_traced() {
    // at 0.1 m, key 0 holds x in [-3276.8, -3276.7)
    let edge = [-3276.75f32, 0.05, 0.05];
    let inside = [-3276.65f32, 0.05, 0.05];
    for discretize in [false, true] {
        let mut t = OcTree::new(0.1).unwrap();
        for (hits, free) in [(&edge[..], &[][..]), (&[][..], &edge[..])] {
            let e = t.integrate_frame(hits, free, [0.05; 3], 1e5, false, discretize).unwrap_err();
            assert!(e.to_string().contains("outermost"), "{e}");
        }
        t.integrate_frame(&inside, &[], [0.05; 3], 1e5, false, discretize).unwrap();
        assert_eq!(t.coord_to_key([-3276.65, 0.05, 0.05]).unwrap().x, 1);
        assert!(t.search([-3276.65, 0.05, 0.05]).unwrap().log_odds > 0.0);
        assert!(t.search([-1000.05, 0.05, 0.05]).unwrap().log_odds < 0.0);
        // beyond the tree's range: skipped. insertPointCloud skips it too,
        // but only without discretize: discretized, OctoMap keys every point
        // unchecked and this one's key wraps round (insert_point_cloud
        // refuses it, see a_ray_longer_than_octomaps_key_ray_is_an_error_not_an_overrun)
        t.integrate_frame(&[-5000.0, 0.0, 0.0], &[], [0.05; 3], 1e5, false, discretize).unwrap();
    }
}

/// Which slice holds hits is decided by position, not by pointer: the same
/// buffer passed as hits and as free ends is two different roles.
#[test]
fn one_buffer_passed_as_hits_and_as_free_ends_keeps_both_roles() {
    let pts: Vec<f32> = (0..60).map(|i| [1.0 + 0.037 * i as f32, 0.3 - 0.011 * i as f32, 0.2][i % 3]).collect();
    let copy = pts.clone();
    for discretize in [false, true] {
        let mut a = OcTree::new(0.05).unwrap();
        let mut b = OcTree::new(0.05).unwrap();
        a.integrate_frame(&pts, &pts, [0.0; 3], 10.0, false, discretize).unwrap();
        b.integrate_frame(&pts, &copy, [0.0; 3], 10.0, false, discretize).unwrap();
        assert_eq!(leaves(&a), leaves(&b), "discretize {discretize}");
    }
}

fn sample_bt(dir: &std::path::Path) -> Vec<u8> {
    let mut t = OcTree::new(0.05).unwrap();
    let pts: Vec<f32> = (0..900).map(|i| ((i * 7919) % 1000) as f32 / 500.0 - 1.0).collect();
    t.insert_point_cloud(&pts, [0.0, 0.0, 2.0], 5.0, false, false).unwrap();
    let path = dir.join("good.bt");
    t.write_binary(&path).unwrap();
    std::fs::read(&path).unwrap()
}

#[test]
fn a_truncated_or_damaged_bt_file_is_an_error_never_a_crash() {
    let dir = std::env::temp_dir().join(format!("octomap-sys-edges-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = sample_bt(&dir);
    let path = dir.join("bad.bt");
    let read = |bytes: &[u8]| {
        std::fs::write(&path, bytes).unwrap();
        OcTree::read_binary(&path)
    };
    assert!(read(&good).is_ok());
    // every truncation: an error that names the file
    let mut cut = 0;
    for len in (0..good.len()).step_by(7).chain(good.len().saturating_sub(40)..good.len()) {
        let e = match read(&good[..len]) {
            Err(e) => e,
            Ok(_) => panic!("a file cut at {len} of {} bytes was read", good.len()),
        };
        assert!(e.to_string().contains("bad.bt"), "{e}");
        cut += 1;
    }
    assert!(cut > 100);
    // damaged bytes (seeded): a tree or an error, nothing else
    let mut x = 0x9e3779b97f4a7c15u64;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let (mut ok, mut err) = (0, 0);
    for _ in 0..3000 {
        let mut b = good.clone();
        for _ in 0..1 + next() % 3 {
            let i = (next() % b.len() as u64) as usize;
            b[i] ^= 1 << (next() % 8);
        }
        match read(&b) {
            Ok(t) => {
                ok += 1;
                assert!(t.resolution() > 0.0 && t.resolution().is_finite());
            }
            Err(_) => err += 1,
        }
    }
    assert!(ok > 0 && err > 0, "{ok} read, {err} refused");
    // header fields out of their domain
    let text = String::from_utf8_lossy(&good).into_owned();
    let header_end = text.find("data\n").unwrap();
    for (from, to) in
        [("res 0.05", "res nan"), ("res 0.05", "res -1"), ("res 0.05", "res 0"), ("id OcTree", "id ColorOcTree")]
    {
        let mut b = text[..header_end].replacen(from, to, 1).into_bytes();
        assert_ne!(&b[..], &good[..header_end], "{from} is in the header");
        b.extend_from_slice(&good[header_end..]);
        let e = match read(&b) {
            Err(e) => e,
            Ok(_) => panic!("{to} was read"),
        };
        assert!(e.to_string().contains("bad.bt"), "{e}");
    }
    let size = text[..header_end].lines().find(|l| l.starts_with("size ")).unwrap().to_string();
    let mut b = text[..header_end].replacen(&size, "size 3", 1).into_bytes();
    b.extend_from_slice(&good[header_end..]);
    assert!(read(&b).unwrap_err().to_string().contains("nodes"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Ends a hair apart in different voxels: the ray's length underflows to 0
/// in float and its direction is (inf, inf, NaN), with which OctoMap's DDA
/// (and the tracer's) would step forever and write past its buffers. Every
/// path refuses it before stepping; the discretized paths cast to the end
/// voxel's centre, a real ray, and integrate it.
#[test]
fn a_ray_whose_length_underflows_to_zero_is_refused_on_every_path() {
    let origin = [-1e-25f32, -1e-25, 0.5];
    let end = [1e-25f32, 1e-25, 0.5];
    let t = OcTree::new(0.05).unwrap();
    let (ko, ke) = (t.coord_to_key(origin.map(f64::from)).unwrap(), t.coord_to_key(end.map(f64::from)).unwrap());
    assert!(ko.x != ke.x && ko.y != ke.y, "the ends lie in different voxels");
    let refused = |e: octomap_sys::Error| assert!(e.to_string().contains("length is 0"), "{e}");
    let mut t = OcTree::new(0.05).unwrap();
    refused(t.integrate_frame(&end, &[], origin, 4.5, false, false).unwrap_err());
    refused(t.integrate_frame(&[], &end, origin, 4.5, false, false).unwrap_err());
    refused(t.insert_point_cloud(&end, origin, 4.5, false, false).unwrap_err());
    refused(t.insert_point_cloud(&end, origin, -1.0, false, false).unwrap_err());
    let mut keys = vec![];
    refused(t.compute_ray_keys(origin.map(f64::from), end.map(f64::from), &mut keys).unwrap_err());
    let mut tracer = octomap_sys::Tracer::new(0.05).unwrap();
    for simd in [true, false] {
        tracer.set_simd(simd);
        refused(tracer.trace(&end, &[], origin, 4.5, false, t.hit_miss_log_odds()).err().unwrap());
    }
    // a refused frame leaves nothing behind: the next one integrates as on a fresh tree
    let good = [1.0f32, 0.2, 0.5];
    t.integrate_frame(&good, &[], origin, 4.5, false, false).unwrap();
    let mut fresh = OcTree::new(0.05).unwrap();
    fresh.integrate_frame(&good, &[], origin, 4.5, false, false).unwrap();
    assert_eq!(leaves(&t), leaves(&fresh));
    assert_eq!(t.log_odds_digest(), fresh.log_odds_digest());
    // discretized: the ray goes to the end voxel's centre
    for discretize_in_octomap in [false, true] {
        let mut d = OcTree::new(0.05).unwrap();
        if discretize_in_octomap {
            d.insert_point_cloud(&end, origin, 4.5, false, true).unwrap();
        } else {
            d.integrate_frame(&end, &[], origin, 4.5, false, true).unwrap();
        }
        assert!(d.search(end.map(f64::from)).unwrap().log_odds > 0.0);
    }
}

/// NaN and infinite coordinates, and a NaN max range, are errors on every
/// path, never a key computed from them.
#[test]
fn non_finite_points_and_origins_are_errors_on_every_path() {
    let mut t = OcTree::new(0.05).unwrap();
    let mut tracer = octomap_sys::Tracer::new(0.05).unwrap();
    let hm = t.hit_miss_log_odds();
    let ok = [1.0f32, 0.0, 0.5];
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let point = [1.0f32, bad, 0.5];
        let origin = [0.0f32, 0.0, bad];
        for discretize in [false, true] {
            assert!(t.integrate_frame(&point, &[], [0.0; 3], 4.5, false, discretize).is_err());
            assert!(t.integrate_frame(&[], &point, [0.0; 3], 4.5, false, discretize).is_err());
            assert!(t.integrate_frame(&ok, &[], origin, 4.5, false, discretize).is_err());
            assert!(t.insert_point_cloud(&point, [0.0; 3], 4.5, false, discretize).is_err());
            assert!(t.insert_point_cloud(&ok, origin, 4.5, false, discretize).is_err());
            assert!(tracer.trace(&point, &[], [0.0; 3], 4.5, discretize, hm).is_err());
            assert!(tracer.trace(&ok, &[], origin, 4.5, discretize, hm).is_err());
        }
        let mut keys = vec![];
        assert!(t.compute_ray_keys([0.0, 0.0, bad as f64], [1.0; 3], &mut keys).is_err());
        assert!(t.compute_ray_keys([0.0; 3], [1.0, bad as f64, 1.0], &mut keys).is_err());
        assert!(t.cast_ray([0.0; 3], [1.0, bad as f64, 0.0], false, 4.5).is_err());
    }
    assert!(t.integrate_frame(&ok, &[], [0.0; 3], f64::NAN, false, false).is_err());
    assert!(t.insert_point_cloud(&ok, [0.0; 3], f64::NAN, false, false).is_err());
    // nothing of it reached the tree
    assert_eq!(t.num_nodes(), 0);
}

/// The frame paths do not implement OctoMap's bounding-box limit: with a
/// box set they refuse to run instead of ignoring it; insertPointCloud
/// honours it.
#[test]
fn a_bounding_box_limit_is_refused_by_the_frame_paths() {
    let mut t = OcTree::new(0.05).unwrap();
    t.set_bbx_limit(Some(([-0.5; 3], [0.5; 3]))).unwrap();
    let pts = [1.0f32, 0.0, 0.2, 0.3, 0.1, 0.2];
    for discretize in [false, true] {
        let e = t.integrate_frame(&pts, &[], [0.0; 3], 4.5, false, discretize).unwrap_err();
        assert!(e.to_string().contains("bounding-box"), "{e}");
    }
    let mut tracer = octomap_sys::Tracer::new(0.05).unwrap();
    for deferred in [false, true] {
        let (_, mut b) = tracer.trace(&pts, &[], [0.0; 3], 4.5, true, t.hit_miss_log_odds()).unwrap();
        let e = if deferred { t.apply_batch_deferred(&mut b, false) } else { t.apply_batch(&mut b, false) };
        assert!(e.unwrap_err().to_string().contains("bounding-box"));
    }
    assert_eq!(t.num_nodes(), 0);
    t.insert_point_cloud(&pts, [0.0; 3], 4.5, false, false).unwrap();
    assert!(t.search([0.3, 0.1, 0.2]).unwrap().log_odds > 0.0, "inside the box: occupied");
    assert!(!t.search([1.0, 0.0, 0.2]).unwrap().known, "outside the box: not updated");
    t.set_bbx_limit(None).unwrap();
    t.integrate_frame(&pts, &[], [0.0; 3], 4.5, false, false).unwrap();
    assert!(t.search([1.0, 0.0, 0.2]).unwrap().log_odds > 0.0);
}
