//! `focusnbv bench`: medians of the hot paths, in milliseconds.

use std::collections::BTreeMap;
use std::time::Instant;

use crate::config::{CameraConfig, MapConfig, ViewSpaceConfig};
use crate::error::Result;
use crate::evaluation::ground_truth::GroundTruth;
use crate::evaluation::metrics;
use crate::map::Cloud;
use crate::map::Map;
use crate::planning::view_space;
use crate::sim::camera::depth_to_cloud;
use crate::sim::objects;
use crate::sim::scan_rig::ScanRig;
use crate::util::median;

/// The chair, placed as an episode places it.
fn default_object() -> Result<objects::Object> {
    let cfg = crate::episode::EpisodeConfig::default();
    objects::resolve("chair", &cfg.object, &cfg.fit())
}

/// Bench results: name -> median milliseconds (and a few counts).
pub type BenchResults = BTreeMap<String, f64>;

fn time_ms(f: impl FnOnce() -> Result<()>) -> Result<f64> {
    let t = Instant::now();
    f()?;
    Ok(t.elapsed().as_secs_f64() * 1e3)
}

/// CPU time of the whole process (every thread: llvmpipe's rasterisers
/// included) in milliseconds; what two episodes sharing two cores pay.
fn process_cpu_ms() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `ts` is a valid, writable timespec; the clock id is a constant.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 * 1e3 + ts.tv_nsec as f64 * 1e-6
}

/// Wall and process-CPU milliseconds of `f`.
fn time_wall_cpu_ms(f: impl FnOnce() -> Result<()>) -> Result<(f64, f64)> {
    let c = process_cpu_ms();
    let w = time_ms(f)?;
    Ok((w, process_cpu_ms() - c))
}

/// Perception at one image size: the camera visits `frames` forward views
/// around the default object, each frame integrated into one growing map (as
/// in an episode). Keys get the given suffix.
fn perception_at(camera: &CameraConfig, frames: usize, suffix: &str, out: &mut BenchResults) -> Result<()> {
    let object = default_object()?;
    let map_cfg = MapConfig::default();
    let views = view_space::generate(&ViewSpaceConfig::default());
    let mut rig = ScanRig::new(&object, camera)?;
    // as an episode integrates (deferred tree updates), on this thread alone
    let mut map = crate::map::pipeline::PipelinedMap::new(Map::new(&map_cfg, camera)?, false)?;
    let mut img = rig.camera.render(&mut rig.scene)?;
    let mut cloud = Cloud::default();
    let (mut render, mut convert, mut integrate, mut voxels) = (vec![], vec![], vec![], vec![]);
    let (mut trace, mut apply, mut steps) = (vec![], vec![], vec![]);
    let (mut render_cpu, mut integrate_cpu, mut frame_cpu) = (vec![], vec![], vec![]);
    use crate::sim::depth_noise::{NoiseConfig, NoiseModel};
    let models = [NoiseModel::KinectV1, NoiseModel::D435, NoiseModel::Tof];
    let mut noise: Vec<Vec<f64>> = vec![vec![]; models.len()];
    let mut appliers: Vec<_> = models
        .iter()
        .map(|&model| crate::sim::depth_noise::DepthNoise::new(NoiseConfig { model, ..Default::default() }))
        .collect();
    for i in 0..frames {
        // forward views, stepping round the circle
        let v = &views[(i * 5 * 3) % views.len() / 5 * 5];
        rig.place(&v.pose);
        let frame_c = process_cpu_ms();
        let (w, c) = time_wall_cpu_ms(|| rig.camera.render_into(&mut rig.scene, &mut img))?;
        render.push(w);
        render_cpu.push(c);
        // each noise model on a copy of the frame (the cloud below is the ideal one's)
        for (k, applier) in appliers.iter_mut().enumerate() {
            let mut noisy = img.clone();
            noise[k].push(time_ms(|| {
                applier.apply(&mut noisy, i as u64);
                Ok(())
            })?);
        }
        convert.push(time_ms(|| {
            depth_to_cloud(&img, camera.max_range_m, camera.floor_z_m, &mut cloud);
            Ok(())
        })?);
        let c = process_cpu_ms();
        let t = Instant::now();
        let st = map.integrate(&cloud)?;
        integrate.push(t.elapsed().as_secs_f64() * 1e3);
        integrate_cpu.push(process_cpu_ms() - c);
        frame_cpu.push(process_cpu_ms() - frame_c);
        voxels.push((st.free_updates + st.occupied_updates) as f64);
        trace.push(st.trace_us * 1e-3);
        apply.push(st.update_us * 1e-3);
        steps.push(st.ray_voxels as f64);
    }
    for (k, name) in ["kinect_v1", "d435", "tof"].iter().enumerate() {
        out.insert(format!("noise_{name}{suffix}_ms"), median(&noise[k]));
    }
    out.insert(format!("render{suffix}_ms"), median(&render));
    out.insert(format!("render{suffix}_cpu_ms"), median(&render_cpu));
    out.insert(format!("integrate{suffix}_cpu_ms"), median(&integrate_cpu));
    // render + cloud + trace + apply, CPU time of every thread
    out.insert(format!("frame{suffix}_cpu_ms"), median(&frame_cpu));
    out.insert(format!("cloud{suffix}_ms"), median(&convert));
    out.insert(format!("integrate{suffix}_ms"), median(&integrate));
    out.insert(format!("integrate{suffix}_voxels"), median(&voxels));
    out.insert(format!("integrate{suffix}_trace_ms"), median(&trace));
    out.insert(format!("integrate{suffix}_apply_ms"), median(&apply));
    out.insert(format!("integrate{suffix}_ray_steps"), median(&steps));
    if suffix.is_empty() {
        moving_and_metrics(&object, camera, frames, &mut rig, &mut map, out)?;
    }
    Ok(())
}

/// Episode-like: the camera moving along the view circle, 5 cm per frame
/// (0.1 m/s at one frame per 0.5 s), on the map `map` built so far; then
/// the tree's catch-up and the metrics on it.
fn moving_and_metrics(
    object: &crate::sim::objects::Object,
    camera: &CameraConfig,
    frames: usize,
    rig: &mut ScanRig,
    map: &mut crate::map::pipeline::PipelinedMap,
    out: &mut BenchResults,
) -> Result<()> {
    let map_cfg = MapConfig::default();
    let mut img = rig.camera.render(&mut rig.scene)?;
    let mut cloud = Cloud::default();
    let mut moving = vec![];
    let start = view_space::generate(&ViewSpaceConfig::default())[0].pose;
    for i in 0..frames {
        let a = 0.05 * i as f64 / 3.0;
        let (s, c) = a.sin_cos();
        let position = nalgebra::Point3::new(3.0 * c, 3.0 * s, start.position.z);
        let rotation = crate::geometry::look_rotation(&nalgebra::Vector3::new(-c, -s, 0.0), &nalgebra::Vector3::z());
        rig.place(&crate::geometry::CameraPose { position, rotation });
        rig.camera.render_into(&mut rig.scene, &mut img)?;
        depth_to_cloud(&img, camera.max_range_m, camera.floor_z_m, &mut cloud);
        moving.push(time_ms(|| map.integrate(&cloud).map(|_| ()))?);
    }
    out.insert("integrate_moving_ms".into(), median(&moving));
    let gt = GroundTruth::surface(object, map_cfg.resolution_m, map_cfg.gt_z_min_m);
    let mut ent = vec![];
    let mut cov = vec![];
    let mut covered = metrics::Covered::new();
    let map = map.map()?;
    // the tree receiving the deferred updates, as at an episode's step
    out.insert(
        "tree_catch_up_ms".into(),
        time_ms(|| {
            map.tree.catch_up();
            Ok(())
        })?,
    );
    for _ in 0..5 {
        ent.push(time_ms(|| metrics::compute(&map.tree, &map_cfg, &gt, &mut covered).map(|_| ()))?);
        cov.push(time_ms(|| covered.update(&map.tree, &gt).map(|_| ()))?);
    }
    out.insert("metrics_ms".into(), median(&ent));
    out.insert("coverage_ms".into(), median(&cov));
    Ok(())
}

/// Perception benchmark: render, cloud conversion, integration and metrics at
/// the default camera (640 x 480) and at 160 x 120.
pub fn perception(frames: usize) -> Result<BenchResults> {
    let mut out = BenchResults::new();
    perception_at(&CameraConfig::default(), frames, "", &mut out)?;
    let small = CameraConfig { width: 160, height: 120, ..CameraConfig::default() };
    perception_at(&small, frames, "_160", &mut out)?;
    Ok(out)
}

/// Control benchmark: median QP build + solve per control step, all constraint
/// groups on (cluttered scene, a focus point), along a motion of each robot.
pub fn control() -> Result<BenchResults> {
    use crate::control::Task;
    use crate::motion::{controller_for, drive, robot_scene, MotionLimits, Watch};
    use crate::sim::scene::cluttered;
    use nalgebra::{Point3, Vector3};
    let mut out = BenchResults::new();
    for name in crate::robot::description::builtin_names() {
        let kind = crate::robot::RobotSpec::load(&name)?;
        let a = 60f64.to_radians();
        let z = kind.view_height_m;
        let target = Point3::new(3.0 * a.cos(), 3.0 * a.sin(), z);
        let direction = Vector3::new(-a.cos(), -a.sin(), 0.0);
        let cfg = crate::episode::LoadedConfig::load(None, &[])?.for_robot(&kind)?.config;
        let obstacles = cluttered();
        let mut ccfg = cfg.controller;
        ccfg.constraints = Default::default(); // every group on
        let (mut scene, robot) = robot_scene(&kind, &obstacles, cfg.camera, None)?;
        let solids = obstacles.iter().map(|o| o.solid()).collect();
        let c = controller_for(&robot, ccfg, solids, &cfg.camera)?;
        let mut task = Task { position: target, direction, focus: Some(Point3::new(0.0, 0.0, 1.0)) };
        let limits = MotionLimits { time_limit_s: 20.0, ..Default::default() };
        let watch = Watch::new(&scene, 0);
        let mut times = vec![];
        let mut rows = vec![];
        drive(&mut scene, &robot, &c, &mut task, &limits, &watch, |s, t, _| {
            let st = robot.state(s);
            let t0 = Instant::now();
            let o = c.compute(&st, t);
            times.push(t0.elapsed().as_secs_f64() * 1e3);
            rows.push(o.qp.b.len() as f64);
            Ok(())
        })?;
        out.insert(format!("qp_{}_ms", kind.name), median(&times));
        out.insert(format!("qp_{}_rows", kind.name), median(&rows));
    }
    Ok(out)
}

/// Planning benchmark on a 0.03 m map of the default object after 10 views:
/// focus point, one 200-view RSV pass, one ENT view, one RRT* plan.
pub fn planning() -> Result<BenchResults> {
    use crate::geometry::Solid;
    use crate::map::grid::KeyBox;
    use crate::planning::focus::{focus_point, view_entropy, FocusConfig};
    use crate::planning::nbv::ViewSet;
    use crate::planning::rays::{Fov, RayConfig, RayCounters};
    use crate::planning::rrt::{plan, FreeSpace, RrtConfig};
    use crate::rng::Rng;
    let object = default_object()?;
    let camera = CameraConfig::default();
    let map_cfg = MapConfig::default();
    let views = view_space::generate(&ViewSpaceConfig::default());
    let mut rig = ScanRig::new(&object, &camera)?;
    let mut map = Map::new(&map_cfg, &camera)?;
    let mut img = rig.camera.render(&mut rig.scene)?;
    let mut cloud = Cloud::default();
    for i in 0..10 {
        rig.place(&views[i * 20 + (i % 5)].pose);
        rig.camera.render_into(&mut rig.scene, &mut img)?;
        depth_to_cloud(&img, camera.max_range_m, camera.floor_z_m, &mut cloud);
        map.integrate(&cloud)?;
    }
    let kb = KeyBox::from_config(&map_cfg);
    let r = map_cfg.resolution_m;
    let rays = RayConfig::default();
    let fc = FocusConfig::default();
    let (hfov, vfov) = (camera.hfov_deg().to_radians(), camera.vfov_deg.to_radians());
    let mut c = RayCounters::default();
    let mut out = BenchResults::new();
    let mut t = vec![];
    for v in views.iter().step_by(7) {
        t.push(time_ms(|| {
            focus_point(&map.mirror, &kb, r, &v.pose.position, &fc, &rays, &mut c);
            Ok(())
        })?);
    }
    out.insert("focus_point_ms".into(), median(&t));
    let set = ViewSet::new(views.clone());
    let mut t = vec![];
    for _ in 0..3 {
        t.push(time_ms(|| {
            set.best(&map.mirror, &kb, r, Fov { h: hfov, v: vfov }, &rays, &mut c)?;
            Ok(())
        })?);
    }
    out.insert("rsv_pass_ms".into(), median(&t));
    let mut t = vec![];
    for v in views.iter().step_by(3) {
        t.push(time_ms(|| {
            view_entropy(&map.mirror, &kb, r, &v.pose, Fov { h: hfov, v: vfov }, &rays, &mut c);
            Ok(())
        })?);
    }
    out.insert("ent_view_ms".into(), median(&t));
    // the same queries on plain OctoMap, for the ratio
    let mut t = vec![];
    for v in views.iter().step_by(29) {
        t.push(time_ms(|| {
            focus_point(&map.tree, &kb, r, &v.pose.position, &fc, &rays, &mut c);
            Ok(())
        })?);
    }
    out.insert("focus_point_octomap_ms".into(), median(&t));
    let obstacles: Vec<Solid> = crate::sim::scene::cluttered().iter().map(|o| o.solid()).collect();
    let space = FreeSpace { obstacles: &obstacles, cfg: RrtConfig::default() };
    let mut t = vec![];
    for seed in 0..3 {
        t.push(time_ms(|| {
            plan(&views[0].pose.position, &views[100].pose.position, &space, &mut Rng::new(seed));
            Ok(())
        })?);
    }
    out.insert("rrt_plan_ms".into(), median(&t));
    Ok(out)
}

/// One view of a reaching sweep.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SweepRow {
    /// Candidate view id.
    pub view: usize,
    /// The view's camera position (m).
    pub target: [f64; 3],
    /// The view's optical axis.
    pub direction: [f64; 3],
    /// How the motion ended.
    pub termination: crate::motion::Termination,
    /// Simulated duration of the motion (s).
    pub sim_time_s: f64,
    /// Final camera position error (m).
    pub position_error_m: f64,
    /// Final optical-axis error ||l - d||.
    pub direction_error: f64,
    /// Robot-obstacle contacts, summed over physics steps.
    pub contacts: usize,
    /// Why the view is unreachable, when it is.
    pub unreachable: Option<String>,
    /// Where the motion ended: the robot's whole configuration (base x, y,
    /// yaw, then the arm), as `goto --start` takes it.
    pub final_q: Vec<f64>,
}

/// Which motions a reaching sweep drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SweepOptions {
    /// Each view from where the last one ended (false: from the home pose).
    pub chained: bool,
    /// Every `every`-th candidate view (0 counts as 1).
    pub every: usize,
    /// Visit the chosen views in the order `k * stride mod count` (1 or 0: in
    /// id order). With a stride near count / 3 chained moves are long trips
    /// round the object, as in episodes. Must be coprime with the count.
    pub stride: usize,
    /// Keep the object's centre (the views' height on the axis) in view on the
    /// way, with the soft visibility constraint, as the only_visibility method does.
    pub focus_center: bool,
}

/// The reaching sweep: the robot drives to every `every`-th candidate view of
/// its view space, each from the home pose or (`chained`) from where the last
/// one ended, with the episode's controller and limits, in the given obstacles.
pub fn sweep(
    kind: &crate::robot::RobotRef,
    obstacles: Vec<crate::sim::scene::Obstacle>,
    opts: SweepOptions,
    sets: &[String],
    mut progress: impl FnMut(&SweepRow),
) -> Result<Vec<SweepRow>> {
    use crate::control::Task;
    use crate::motion::{controller_for, drive, robot_scene, Termination, Watch};
    let cfg = crate::episode::LoadedConfig::load(None, sets)?.for_robot(kind)?.config;
    let views = view_space::generate(&cfg.views);
    let (mut scene, robot) = robot_scene(kind, &obstacles, cfg.camera, None)?;
    let solids = obstacles.iter().map(|o| o.solid()).collect();
    let c = controller_for(&robot, cfg.controller, solids, &cfg.camera)?;
    let watch = Watch::new(&scene, obstacles.len());
    // a view above or below what the camera can reach is unreachable, not a stall
    let (z_lo, z_hi) = robot.camera_height_range(&mut scene, 4000);
    let mut rows = vec![];
    let focus = opts.focus_center.then(|| nalgebra::Point3::new(0.0, 0.0, cfg.views.height_m));
    let chosen: Vec<_> = views.iter().step_by(opts.every.max(1)).collect();
    let (count, stride) = (chosen.len(), opts.stride.max(1));
    if gcd(stride, count) != 1 {
        return Err(crate::error::Error::Input(format!(
            "--stride {stride}: expected a number coprime with the {count} views swept"
        )));
    }
    // stride taken modulo the count first: k * stride cannot overflow
    let stride_mod = stride % count.max(1);
    for v in (0..count).map(|k| chosen[k * stride_mod % count]) {
        if !opts.chained || rows.is_empty() {
            robot.set_home(&mut scene);
        }
        let mut task = Task { position: v.pose.position, direction: v.pose.optical_axis(), focus };
        let st = drive(&mut scene, &robot, &c, &mut task, &cfg.motion, &watch, |_, _, _| Ok(()))?;
        let (p, l) = (task.position, task.direction);
        let (mut termination, mut unreachable) = (st.termination, st.unreachable);
        if termination != Termination::Converged && unreachable.is_none() && !(z_lo - TOL..=z_hi + TOL).contains(&p.z) {
            termination = Termination::Unreachable;
            unreachable = Some(format!(
                "the view is at {:.3} m; the camera reaches {z_lo:.3}-{z_hi:.3} m over the arm's joint space",
                p.z
            ));
        }
        let row = SweepRow {
            view: v.id,
            target: [p.x, p.y, p.z],
            direction: [l.x, l.y, l.z],
            termination,
            sim_time_s: st.sim_time_s,
            position_error_m: st.final_position_error_m,
            direction_error: st.final_direction_error,
            contacts: st.robot_obstacle_contacts,
            unreachable,
            final_q: robot.q(&scene).iter().cloned().collect(),
        };
        progress(&row);
        rows.push(row);
    }
    Ok(rows)
}

/// How far (m) past the sampled camera heights a view still counts as
/// within reach: the sample's extremes are a little inside the true ones.
const TOL: f64 = 0.01;

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}
