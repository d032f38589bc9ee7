//! The depth-noise models on real MuJoCo renders of a flat wall: at several
//! distances and angles the empirical spread and bias of each model match its
//! published formula (per pixel, with the pixel's own depth and incidence)
//! within 10 %; dropouts, grazing angles and the range limit return nothing;
//! one seed gives the same image to the bit.

use focusnbv::config::CameraConfig;
use focusnbv::geometry::{look_rotation, CameraPose};
use focusnbv::sim::camera::DepthImage;
use focusnbv::sim::depth_noise::{apply, NoiseConfig, NoiseModel};
use focusnbv::sim::objects::{Object, Part};
use focusnbv::sim::scan_rig::ScanRig;
use nalgebra::{Point3, Vector3};

/// The variance of a standard normal truncated at 3 sigma.
const TRUNCATED_VAR: f64 = 0.9733;

/// A wall whose face is the plane x = 0.5, 12 m wide and 8 m tall: it fills
/// every image below.
fn wall_rig() -> ScanRig {
    let wall = Object { name: "wall".into(), parts: vec![Part::cuboid([0.0, 0.0, 2.5], [1.0, 12.0, 8.0])] };
    ScanRig::new(&wall, &CameraConfig::default()).unwrap()
}

/// The ideal image of the wall from `d` metres, the optical axis `deg` off its normal.
fn wall_image(rig: &mut ScanRig, d: f64, deg: f64) -> DepthImage {
    let a = deg.to_radians();
    let dir = Vector3::new(-a.cos(), -a.sin(), 0.0);
    let pose = CameraPose {
        position: Point3::new(0.5 + d * a.cos(), d * a.sin(), 2.5),
        rotation: look_rotation(&dir, &Vector3::z()),
    };
    rig.place(&pose);
    rig.camera.render(&mut rig.scene).unwrap()
}

/// The pixel's incidence angle on the wall (normal +x) and the ideal depth's
/// gradient along the row and the column (m per pixel).
fn incidence(img: &DepthImage, r: usize, c: usize) -> (f64, f64, f64) {
    let ray = img.pose.rotation * img.pixel_ray_camera(r, c);
    let theta = (ray.x.abs() / ray.norm()).acos();
    let gu = (img.at(r, c + 1) as f64 - img.at(r, c - 1) as f64) / 2.0;
    let gv = (img.at(r + 1, c) as f64 - img.at(r - 1, c) as f64) / 2.0;
    (theta, gu, gv)
}

/// True where the pixel sees the wall's face (not the floor, not nothing).
fn on_wall(img: &DepthImage, r: usize, c: usize) -> bool {
    (img.at(r, c) as f64) < 50.0 && (img.pixel_point(r, c).x - 0.5).abs() < 0.01
}

/// Mean and spread of (noisy - ideal) / sigma over the image's middle, and
/// the fraction of pixels without a return there.
fn z_scores(ideal: &DepthImage, noisy: &DepthImage, sigma: impl Fn(usize, usize) -> f64) -> (f64, f64, f64) {
    let (w, h) = (ideal.width, ideal.height);
    let (mut n, mut sum, mut sum2, mut holes, mut all) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for r in h / 5..h * 4 / 5 {
        for c in w / 5..w * 4 / 5 {
            // on the wall, where the published formulas are stated (and the camera integrates)
            if ideal.at(r, c) > 6.0 || !on_wall(ideal, r, c) {
                continue;
            }
            all += 1.0;
            let v = noisy.at(r, c);
            if v.is_nan() {
                holes += 1.0;
                continue;
            }
            let z = (v as f64 - ideal.at(r, c) as f64) / sigma(r, c);
            n += 1.0;
            sum += z;
            sum2 += z * z;
        }
    }
    let mean = sum / n;
    (mean, (sum2 / n - mean * mean).sqrt(), holes / all)
}

fn noisy(ideal: &DepthImage, cfg: &NoiseConfig, seed: u64) -> DepthImage {
    let mut img = ideal.clone();
    apply(cfg, &mut img, seed);
    img
}

#[test]
fn each_model_spreads_as_its_formula_on_a_flat_wall() {
    let mut rig = wall_rig();
    // no range or grazing cut here (each has its own test): the whole spread
    let base = NoiseConfig { max_range_m: 50.0, grazing_limit_deg: 90.0, ..Default::default() };
    let fx = |img: &DepthImage| img.width as f64 / (2.0 * img.tan_half_h);
    for (d, deg) in [(1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (1.5, 30.0), (2.5, 45.0), (2.0, 65.0)] {
        let ideal = wall_image(&mut rig, d, deg);
        // kinect_v1: axial sigma_z(z, theta) and the lateral shift's depth change on the tilted wall
        let k = NoiseConfig { model: NoiseModel::KinectV1, ..base };
        let img = noisy(&ideal, &k, 7);
        let (mean, spread, holes) = z_scores(&ideal, &img, |r, c| {
            let z = ideal.at(r, c) as f64;
            let (theta, gu, gv) = incidence(&ideal, r, c);
            let s = NoiseConfig::kinect_sigma_lateral_px(theta as f32) as f64 * fx(&ideal) / k.kinect_focal_px;
            let var =
                (NoiseConfig::kinect_sigma_z(z as f32, theta as f32) as f64).powi(2) + s * s * (gu * gu + gv * gv);
            (var * TRUNCATED_VAR).sqrt()
        });
        println!("kinect_v1 {d} m {deg} deg: z-score mean {mean:.4} spread {spread:.4} holes {holes:.4}");
        assert!((spread - 1.0).abs() < 0.1 && mean.abs() < 0.1, "kinect_v1 at {d} m, {deg} deg: {mean} {spread}");
        // d435: Intel's RMS error, and the disparity's quantisation
        let s = NoiseConfig { model: NoiseModel::D435, ..base };
        let img = noisy(&ideal, &s, 7);
        let (mean, spread, _) = z_scores(&ideal, &img, |r, c| {
            let z = ideal.at(r, c) as f64;
            let per_px = z * z / (s.d435_focal_px * s.d435_baseline_m);
            let var =
                per_px.powi(2) * (s.d435_subpixel.powi(2) * TRUNCATED_VAR + s.d435_disparity_step_px.powi(2) / 12.0);
            var.sqrt()
        });
        println!("d435      {d} m {deg} deg: z-score mean {mean:.4} spread {spread:.4}");
        assert!((spread - 1.0).abs() < 0.1 && mean.abs() < 0.1, "d435 at {d} m, {deg} deg: {mean} {spread}");
        assert!((s.d435_sigma(d) - d * d * 0.08 / (447.0 * 0.05)).abs() < 1e-12);
        // tof: 0.5 mm + 1 mm a metre beyond 0.5 m (no discontinuity on the wall: no flying pixels)
        let t = NoiseConfig { model: NoiseModel::Tof, ..base };
        let img = noisy(&ideal, &t, 7);
        let (mean, spread, holes) = z_scores(&ideal, &img, |r, c| {
            ((NoiseConfig::tof_sigma(ideal.at(r, c)) as f64).powi(2) * TRUNCATED_VAR).sqrt()
        });
        println!("tof       {d} m {deg} deg: z-score mean {mean:.4} spread {spread:.4} holes {holes:.4}");
        assert!((spread - 1.0).abs() < 0.1 && mean.abs() < 0.1, "tof at {d} m, {deg} deg: {mean} {spread}");
        // the stated dropout fraction, no more (every angle here is below the grazing limit)
        assert!((holes - base.dropout).abs() < 0.002, "tof at {d} m, {deg} deg: {holes} without a return");
    }
}

#[test]
fn grazing_rays_far_walls_and_dropouts_return_nothing() {
    let mut rig = wall_rig();
    // the wall 70 deg off the normal: the pixels whose ray meets it more than
    // 80 deg from its normal (the limit) return nothing, those under 78 deg do
    let ideal = wall_image(&mut rig, 2.0, 70.0);
    for model in [NoiseModel::KinectV1, NoiseModel::D435, NoiseModel::Tof] {
        let img = noisy(&ideal, &NoiseConfig { model, dropout: 0.0, ..Default::default() }, 3);
        let (mut beyond, mut beyond_holes, mut within, mut within_holes) = (0, 0, 0, 0);
        for r in 2..ideal.height - 2 {
            for c in 2..ideal.width - 2 {
                // the wall, not the floor or past its end (where the rays see nothing)
                if (r - 2..r + 3).any(|rr| (c - 2..c + 3).any(|cc| !on_wall(&ideal, rr, cc))) {
                    continue;
                }
                let theta = incidence(&ideal, r, c).0.to_degrees();
                let hole = img.at(r, c).is_nan();
                if theta > 82.0 {
                    beyond += 1;
                    beyond_holes += usize::from(hole);
                } else if theta < 76.0 {
                    within += 1;
                    within_holes += usize::from(hole);
                }
            }
        }
        assert!(beyond > 1000 && within > 1000, "{beyond} {within}");
        println!("{model:?}: {beyond_holes} of {beyond} beyond, {within_holes} of {within} within");
        assert_eq!(beyond_holes, beyond, "{model:?}: every ray beyond the grazing limit returns nothing");
        assert!(within_holes * 100 < within, "{model:?}: {within_holes} of {within} holes within the limit");
    }
    // beyond the range limit: nothing; a dropout fraction of 0.2: about a fifth
    let ideal = wall_image(&mut rig, 2.0, 0.0);
    let far = NoiseConfig { model: NoiseModel::Tof, max_range_m: 1.5, ..Default::default() };
    assert!(z_scores(&ideal, &noisy(&ideal, &far, 3), |_, _| 1.0).2 > 0.999);
    let holey = NoiseConfig { model: NoiseModel::D435, dropout: 0.2, ..Default::default() };
    let holes = z_scores(&ideal, &noisy(&ideal, &holey, 3), |_, _| 1.0).2;
    assert!((holes - 0.2).abs() < 0.01, "{holes}");
    // a return never lies behind its surface by more than the model's tail
    for model in [NoiseModel::D435, NoiseModel::Tof] {
        let cfg = NoiseConfig { model, ..Default::default() };
        let img = noisy(&ideal, &cfg, 5);
        let sigma =
            |z: f64| if model == NoiseModel::Tof { NoiseConfig::tof_sigma(z as f32) as f64 } else { cfg.d435_sigma(z) };
        let worst = (0..img.depth.len())
            .filter(|&i| !img.depth[i].is_nan())
            .map(|i| (img.depth[i] as f64 - ideal.depth[i] as f64) / sigma(ideal.depth[i] as f64))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(worst < cfg.tail_sigma * 1.05, "{model:?}: a return {worst} sigma behind its surface");
    }
}

#[test]
fn a_depth_discontinuity_gives_flying_pixels_between_the_surfaces() {
    // a box 1 m in front of the wall: the time-of-flight pixels on its outline
    // land between the box and the wall, never behind the wall's own depth
    let wall = Object {
        name: "wall".into(),
        parts: vec![Part::cuboid([0.0, 0.0, 2.5], [1.0, 12.0, 8.0]), Part::cuboid([1.5, 0.0, 2.5], [0.4, 0.6, 0.6])],
    };
    let mut rig = ScanRig::new(&wall, &CameraConfig::default()).unwrap();
    let ideal = wall_image(&mut rig, 3.0, 0.0);
    let cfg = NoiseConfig { model: NoiseModel::Tof, dropout: 0.0, ..Default::default() };
    let img = noisy(&ideal, &cfg, 11);
    let (w, h) = (ideal.width, ideal.height);
    let mut flying = 0;
    for r in 1..h - 1 {
        for c in 1..w - 1 {
            let (z, v) = (ideal.at(r, c) as f64, img.at(r, c) as f64);
            if (v - z).abs() < 0.05 {
                continue;
            }
            // a flying pixel: on the box's outline, between the nearest
            // surface of its neighbourhood and its own
            flying += 1;
            let around: Vec<f64> = (r - 1..r + 2)
                .flat_map(|rr| (c - 1..c + 2).map(move |cc| (rr, cc)))
                .map(|(rr, cc)| ideal.at(rr, cc) as f64)
                .collect();
            let nearest = around.iter().cloned().fold(f64::INFINITY, f64::min);
            assert!(z - nearest > 0.5, "pixel ({r}, {c}) flew ({z} -> {v}) away from any step");
            let tail = 3.0 * NoiseConfig::tof_sigma(z as f32) as f64;
            assert!(v >= nearest - tail && v <= z + tail, "pixel ({r}, {c}): {v} outside [{nearest}, {z}]");
        }
    }
    assert!(flying > 20, "{flying} flying pixels");
    let behind = (0..img.depth.len()).filter(|&i| img.depth[i] as f64 > ideal.depth[i] as f64 + 0.02).count();
    assert_eq!(behind, 0, "no return flies behind its own surface");
}

#[test]
fn one_seed_gives_the_same_image_and_another_seed_another() {
    let mut rig = wall_rig();
    let ideal = wall_image(&mut rig, 2.0, 30.0);
    for model in [NoiseModel::KinectV1, NoiseModel::D435, NoiseModel::Tof] {
        let cfg = NoiseConfig { model, ..Default::default() };
        let bits = |img: &DepthImage| img.depth.iter().map(|v| v.to_bits()).collect::<Vec<u32>>();
        assert_eq!(bits(&noisy(&ideal, &cfg, 42)), bits(&noisy(&ideal, &cfg, 42)), "{model:?}");
        assert_ne!(bits(&noisy(&ideal, &cfg, 42)), bits(&noisy(&ideal, &cfg, 43)), "{model:?}");
    }
    let none = noisy(&ideal, &NoiseConfig::default(), 42);
    assert_eq!(none.depth, ideal.depth, "none leaves the image as rendered");
}

/// The AVX2 build of the kernel and the baseline build give the same bits,
/// on an image with discontinuities, holes and sky (the chair from above).
#[test]
fn the_vector_kernel_gives_the_baseline_kernels_image() {
    use focusnbv::sim::depth_noise::DepthNoise;
    let cfg = focusnbv::episode::EpisodeConfig::default();
    let chair = focusnbv::sim::objects::resolve("chair", &cfg.object, &cfg.fit()).unwrap();
    let mut rig = ScanRig::new(&chair, &CameraConfig::default()).unwrap();
    let pose = CameraPose {
        position: Point3::new(1.4, 0.4, 0.9),
        rotation: look_rotation(&Vector3::new(-1.0, -0.3, -0.45), &Vector3::z()),
    };
    rig.place(&pose);
    let ideal = rig.camera.render(&mut rig.scene).unwrap();
    let seen = ideal.depth.iter().filter(|v| (**v as f64) < ideal.far_m * 0.99).count();
    assert!(seen > ideal.depth.len() / 4 && seen < ideal.depth.len(), "{seen} pixels see something");
    for model in [NoiseModel::KinectV1, NoiseModel::D435, NoiseModel::Tof] {
        let mut noise = DepthNoise::new(NoiseConfig { model, ..Default::default() });
        #[cfg(target_arch = "x86_64")]
        assert_eq!(noise.vectorised(), std::arch::is_x86_feature_detected!("avx2"));
        let (mut a, mut b) = (ideal.clone(), ideal.clone());
        noise.apply(&mut a, 9);
        noise.apply_baseline(&mut b, 9);
        let bits = |img: &DepthImage| img.depth.iter().map(|v| v.to_bits()).collect::<Vec<u32>>();
        let differ = bits(&a).iter().zip(&bits(&b)).filter(|(x, y)| x != y).count();
        assert_eq!(differ, 0, "{model:?}: {differ} pixels differ");
        assert_ne!(bits(&a), bits(&ideal), "{model:?} changed nothing");
    }
}

mod common;

/// An episode with a noise model: one seed gives the same map and metrics,
/// and the map is not the ideal camera's.
#[test]
fn a_noisy_episode_is_fixed_by_its_seed() {
    use focusnbv::episode::{self, Method, Quiet};
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, sets: &[&str]| {
        let out = dir.path().join(name);
        let sets: Vec<String> = ["nbvs=1"].iter().chain(sets).map(|s| s.to_string()).collect();
        let opts = common::small_options(common::wheeled(), Method::Focus, &out, &sets);
        let r = episode::run(&opts, &mut Quiet, &std::sync::atomic::AtomicBool::new(false)).unwrap();
        (r, std::fs::read(out.join("map.bt")).unwrap())
    };
    let (a, map_a) = run("a", &["camera.noise.model=\"tof\""]);
    let (b, map_b) = run("b", &["camera.noise.model=\"tof\""]);
    let (ideal, map_ideal) = run("ideal", &[]);
    assert_eq!(map_a, map_b, "one seed, one map");
    assert_eq!(a.coverage, b.coverage);
    assert_ne!(map_a, map_ideal, "the noise reached the map");
    assert!(a.coverage > 0.0 && ideal.coverage > 0.0);
    // accuracy beside coverage: with the ideal camera nearly every occupied
    // cell is at the surface; the counts add up
    for (r, name) in [(&a, "tof"), (&ideal, "ideal")] {
        for s in &r.steps {
            println!(
                "{name} step {}: coverage {:.4} accuracy {:.4} stray {} of {}",
                s.nbv, s.coverage, s.accuracy, s.stray_occupied, s.occupied
            );
            assert!(s.occupied > 0 && s.stray_occupied <= s.occupied);
            let want = (s.occupied - s.stray_occupied) as f64 / s.occupied as f64;
            assert!((s.accuracy - want).abs() < 1e-12);
        }
    }
    assert!(
        ideal.steps.iter().all(|s| s.accuracy > 0.9),
        "{:?}",
        ideal.steps.iter().map(|s| s.accuracy).collect::<Vec<_>>()
    );
    let e = focusnbv::episode::LoadedConfig::load(None, &["camera.noise.model=\"lidar\"".to_string()]).unwrap_err();
    assert!(e.to_string().contains("camera.noise.model"), "{e}");
}
