//! One episode: one robot reconstructs one object with one method. After the
//! initial view (step 0), each step selects the NBV by RSV from the remaining
//! views and moves there by the method, integrating depth all along; metrics
//! after every step. Writes `result.json` (atomically, after every step),
//! `steps.csv`, `map.bt` and `episode.mcap` into the output folder.

pub mod config;

use std::io::Write as _;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use nalgebra::{Point3, Vector3};
use serde::Serialize;

use crate::control::{Controller, Task};
use crate::error::{Error, Result};
use crate::geometry::{CameraPose, Solid};
use crate::log::{EpisodeLog, LinkShape};
use crate::map::ground_truth::GroundTruth;
use crate::map::metrics::{self, Covered, KeyBox, Metrics};
use crate::map::pipeline::PipelinedMap;
use crate::map::Map;
use crate::motion::{self, MotionLimits, MotionStats, Termination, Watch};
use crate::planning::focus::{focus_point, view_entropy, FocusTracker};
use crate::planning::nbv::ViewSet;
use crate::planning::rays::{Fov, RayCounters, RsvGain};
use crate::planning::rng::Rng;
use crate::planning::rrt::{intermediate_nodes, plan, sample_views, FreeSpace};
use crate::planning::view_space;
use crate::robot::Robot;
use crate::sim::camera::{depth_to_cloud, Cloud, DepthCamera, DepthImage};
use crate::sim::objects;
use crate::sim::scene::{load_obstacles, RobotKind, Scene, SceneSpec};
use crate::util::write_json_atomic;
pub use config::{EpisodeConfig, LoadedConfig};

/// How the robot moves between NBVs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Focus point recomputed every metre, kept in view by the soft visibility constraint.
    Focus,
    /// The same controller, no visibility constraint.
    NoPath,
    /// RRT* path, sampled views around its nodes, best by ENT, visited in turn.
    Sampling,
    /// Ablation 1: focus points computed, no visibility constraint.
    OnlyFocus,
    /// Ablation 2: visibility constraint on the search-space centre.
    OnlyVisibility,
}

impl Method {
    pub const ALL: [Method; 5] =
        [Method::Focus, Method::NoPath, Method::Sampling, Method::OnlyFocus, Method::OnlyVisibility];

    pub fn name(&self) -> &'static str {
        match self {
            Method::Focus => "focus",
            Method::NoPath => "no_path",
            Method::Sampling => "sampling",
            Method::OnlyFocus => "only_focus",
            Method::OnlyVisibility => "only_visibility",
        }
    }

    pub fn parse(s: &str) -> Result<Self> {
        Method::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| {
            Error::Input(format!(
                "unknown method '{s}': expected focus, no_path, sampling, only_focus or only_visibility"
            ))
        })
    }

    fn computes_focus(&self) -> bool {
        matches!(self, Method::Focus | Method::OnlyFocus)
    }

    fn uses_visibility(&self) -> bool {
        matches!(self, Method::Focus | Method::OnlyVisibility)
    }
}

#[derive(Debug, Clone)]
pub struct EpisodeOptions {
    pub robot: RobotKind,
    pub object: String,
    pub method: Method,
    /// free, cluttered or a TOML scene file.
    pub scene: String,
    pub config: EpisodeConfig,
    /// Where the ground truth's reference scans are cached (None: not cached).
    pub cache_dir: Option<PathBuf>,
    pub out: PathBuf,
}

/// One row of the results: step 0 is the initial view.
#[derive(Debug, Clone, Serialize)]
pub struct StepRecord {
    pub nbv: usize,
    /// Candidate view id (none for step 0).
    pub view: Option<usize>,
    pub gain: Option<u32>,
    /// Cumulative coverage of the ground truth (the paper's).
    pub coverage: f64,
    /// Ground-truth voxels occupied in the map now.
    pub map_coverage: f64,
    /// Cumulative coverage of every surface voxel.
    pub surface_coverage: f64,
    pub entropy: f64,
    pub covered_volume_m3: f64,
    pub occupied: u64,
    pub free: u64,
    pub unknown: u64,
    pub t_comp_s: f64,
    pub t_exec_s: f64,
    pub t_nbv_s: f64,
    pub focus_points: u32,
    pub views_evaluated: u32,
    pub termination: Option<Termination>,
    /// Camera position and direction errors, and the task-error norm (the
    /// residual), when the NBV segment ended.
    pub final_position_error_m: Option<f64>,
    pub final_direction_error: Option<f64>,
    pub residual: Option<f64>,
    pub camera_travel_m: f64,
    pub base_travel_m: f64,
    pub frames: u32,
    pub rays_cast: u64,
    pub voxels_visited: u64,
    pub qp_failures: usize,
    pub robot_obstacle_contacts: usize,
}

/// Wall time by stage (seconds), for the speed report.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct WallBreakdown {
    pub render_s: f64,
    /// Tracing frames on the simulation thread (waits for the map thread excluded).
    pub integrate_s: f64,
    /// Waiting for the map thread (it applies frames to the OctoMap meanwhile).
    pub map_wait_s: f64,
    pub plan_s: f64,
    pub nbv_s: f64,
    pub metrics_s: f64,
    pub control_s: f64,
    pub physics_and_rest_s: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct EpisodeResult {
    pub robot: &'static str,
    pub object: String,
    pub method: Method,
    pub seed: u64,
    pub scene: String,
    pub config: EpisodeConfig,
    pub steps: Vec<StepRecord>,
    pub coverage: f64,
    pub auc: f64,
    pub entropy: f64,
    pub t_comp_s: f64,
    pub t_exec_s: f64,
    pub t_nbv_s: f64,
    pub t_total_s: f64,
    pub wall_s: f64,
    pub real_time_factor: f64,
    pub min_obstacle_distance_m: f64,
    pub robot_obstacle_contacts: usize,
    pub contact_pairs: Vec<String>,
    /// NBV segments by how they ended.
    pub terminations: std::collections::BTreeMap<&'static str, usize>,
    /// Voxels of the ground truth `coverage` counts (`config.gt.mode`).
    pub ground_truth_voxels: usize,
    pub surface_voxels: usize,
    /// Surface voxels the reference scan hits (None: no reference scan).
    pub observable_voxels: Option<usize>,
    pub wall_breakdown: WallBreakdown,
    pub complete: bool,
}

/// AUC: trapezoid of coverage over NBV steps 0..N, divided by N.
pub fn auc(coverage: &[f64]) -> f64 {
    if coverage.len() < 2 {
        return 0.0;
    }
    let n = (coverage.len() - 1) as f64;
    coverage.windows(2).map(|w| (w[0] + w[1]) / 2.0).sum::<f64>() / n
}

/// Progress reporting (a bar on a terminal; nothing in tests).
pub trait Progress {
    /// The ground truth's reference scan: `done` of `total` views rendered.
    fn ground_truth(&mut self, _done: usize, _total: usize) {}
    fn start(&mut self, _total: usize) {}
    fn step(&mut self, _done: usize, _coverage: f64, _sim_time_s: f64) {}
    fn tick(&mut self, _sim_time_s: f64) {}
}

/// No progress output.
pub struct Quiet;
impl Progress for Quiet {}

/// Everything the sensing side keeps between frames.
struct Sensing {
    camera: DepthCamera,
    img: DepthImage,
    cloud: Cloud,
    last_t: f64,
    period: f64,
    /// Pose of the last integrated frame, and the motion below which a frame is skipped.
    last_pose: Option<CameraPose>,
    min_motion_m: f64,
    min_rotation_rad: f64,
    skipped: u32,
    frames: u32,
    render_s: f64,
    integrate_s: f64,
    log_depth: bool,
    log_cloud: bool,
    log_stride: usize,
}

impl Sensing {
    fn moved(&self, pose: &CameraPose) -> bool {
        match &self.last_pose {
            None => true,
            Some(p) => {
                (pose.position - p.position).norm() > self.min_motion_m
                    || pose.optical_axis().angle(&p.optical_axis()) > self.min_rotation_rad
                    || (pose.rotation.inverse() * p.rotation).angle() > self.min_rotation_rad
            }
        }
    }

    fn sense(
        &mut self,
        scene: &mut Scene,
        robot: &Robot,
        map: &mut PipelinedMap,
        log: Option<&EpisodeLog>,
        t: f64,
    ) -> Result<()> {
        let t0 = Instant::now();
        self.camera.render_into(scene, &mut self.img)?;
        self.render_s += t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let c = *self.camera.config();
        depth_to_cloud(&self.img, c.max_range_m, c.floor_z_m, &mut self.cloud);
        map.integrate(&self.cloud)?;
        self.integrate_s += t1.elapsed().as_secs_f64();
        self.frames += 1;
        self.last_t = t;
        self.last_pose = Some(self.img.pose);
        if let Some(log) = log {
            let q = robot.q(scene);
            log.transforms(t, [q[0], q[1], q[2]], &self.img.pose);
            log.robot(t, &robot_links(scene));
            let k = self.log_stride.max(1);
            if self.log_depth {
                let (w, h) = (self.img.width.div_ceil(k), self.img.height.div_ceil(k));
                let mut d = Vec::with_capacity(w * h);
                for row in (0..self.img.height).step_by(k) {
                    d.extend(self.img.depth[row * self.img.width..(row + 1) * self.img.width].iter().step_by(k));
                }
                log.depth(t, w, h, &d);
            }
            if self.log_cloud {
                let pts: Vec<f32> = self.cloud.hits.chunks_exact(3).step_by(k * k).flatten().copied().collect();
                log.cloud(t, &pts);
            }
            let c = self.camera.config();
            log.frustum(t, &self.img.pose, c.hfov_deg().to_radians(), c.vfov_deg.to_radians(), 0.5);
        }
        Ok(())
    }
}

/// The robot's geoms (group 2) as primitives in the world frame.
fn robot_links(scene: &Scene) -> Vec<(Point3<f64>, nalgebra::UnitQuaternion<f64>, LinkShape)> {
    let m = &*scene.model;
    let n = m.ffi().ngeom as usize;
    let groups = m.geom_group();
    let types = m.geom_type();
    let sizes = m.geom_size();
    let pos = scene.data.geom_xpos();
    let mat = scene.data.geom_xmat();
    let mut out = vec![];
    for g in 0..n {
        if groups[g] as usize != crate::sim::scene::ROBOT_GEOM_GROUP {
            continue;
        }
        let s = sizes[g];
        let shape = match types[g] as i32 {
            6 => LinkShape::Box { half: Vector3::new(s[0], s[1], s[2]) },
            5 => LinkShape::Cylinder { radius: s[0], half_length: s[1] },
            3 => LinkShape::Cylinder { radius: s[0], half_length: s[1] + s[0] },
            2 => LinkShape::Sphere { radius: s[0] },
            _ => continue,
        };
        let p = pos[g];
        out.push((Point3::new(p[0], p[1], p[2]), crate::geometry::rotation_from_mujoco(&mat[g]), shape));
    }
    out
}

fn csv_header() -> &'static str {
    "nbv,view,gain,coverage,map_coverage,surface_coverage,entropy,covered_volume_m3,occupied,free,unknown,t_comp_s,t_exec_s,t_nbv_s,focus_points,views_evaluated,termination,final_position_error_m,final_direction_error,residual,camera_travel_m,base_travel_m,frames,rays_cast,voxels_visited,qp_failures,robot_obstacle_contacts\n"
}

fn csv_row(s: &StepRecord) -> String {
    let opt = |v: Option<String>| v.unwrap_or_default();
    format!(
        "{},{},{},{:.6},{:.6},{:.6},{:.3},{:.6},{},{},{},{:.6},{:.3},{:.6},{},{},{},{},{},{},{:.4},{:.4},{},{},{},{},{}\n",
        s.nbv,
        opt(s.view.map(|v| v.to_string())),
        opt(s.gain.map(|v| v.to_string())),
        s.coverage,
        s.map_coverage,
        s.surface_coverage,
        s.entropy,
        s.covered_volume_m3,
        s.occupied,
        s.free,
        s.unknown,
        s.t_comp_s,
        s.t_exec_s,
        s.t_nbv_s,
        s.focus_points,
        s.views_evaluated,
        opt(s.termination.map(|t| t.name().to_string())),
        opt(s.final_position_error_m.map(|v| format!("{v:.5}"))),
        opt(s.final_direction_error.map(|v| format!("{v:.5}"))),
        opt(s.residual.map(|v| format!("{v:.5}"))),
        s.camera_travel_m,
        s.base_travel_m,
        s.frames,
        s.rays_cast,
        s.voxels_visited,
        s.qp_failures,
        s.robot_obstacle_contacts,
    )
}

/// What one NBV segment measured.
#[derive(Debug, Default)]
struct Segment {
    t_comp: f64,
    t_exec: f64,
    focus_points: u32,
    views_evaluated: u32,
    termination: Option<Termination>,
    final_errors: Option<(f64, f64, f64)>,
    camera_travel: f64,
    base_travel: f64,
    qp_failures: usize,
    contacts: usize,
    contact_pairs: Vec<String>,
    min_distance: f64,
    control_s: f64,
}

impl Segment {
    fn add_motion(&mut self, s: &MotionStats) {
        self.t_exec += s.sim_time_s;
        self.termination = Some(s.termination);
        self.final_errors = Some((s.final_position_error_m, s.final_direction_error, s.final_error));
        self.camera_travel += s.camera_travel_m;
        self.base_travel += s.base_travel_m;
        self.qp_failures += s.qp_failures;
        self.contacts += s.robot_obstacle_contacts;
        for p in &s.contact_pairs {
            if !self.contact_pairs.contains(p) {
                self.contact_pairs.push(p.clone());
            }
        }
        self.min_distance = self.min_distance.min(s.min_obstacle_distance_m);
    }
}

/// Runs an episode. `stop` ends it early (Ctrl-C): what was done stays written.
pub fn run(opts: &EpisodeOptions, progress: &mut dyn Progress, stop: &AtomicBool) -> Result<EpisodeResult> {
    let cfg = &opts.config;
    cfg.validate()?;
    let out = &opts.out;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let wall0 = Instant::now();
    let object = objects::resolve(&opts.object, &cfg.object, &cfg.fit())?;
    let obstacles = load_obstacles(&opts.scene)?;
    let solids: Vec<Solid> = obstacles.iter().map(|o| o.solid()).collect();
    let spec = SceneSpec {
        object: &object,
        robot: Some(opts.robot),
        obstacles: obstacles.clone(),
        camera: cfg.camera,
        scan_rig: false,
    };
    let mut scene = Scene::build(&spec)?;
    let robot = Robot::resolve(&scene, opts.robot)?;
    robot.set_home(&mut scene);
    let camera = DepthCamera::new(&scene, robot.spec.camera, &cfg.camera)?;
    let mut map = PipelinedMap::new(Map::new(&cfg.map, &cfg.camera)?, cfg.threaded_integration)?;
    let gt = GroundTruth::build(
        &object,
        cfg.map.resolution_m,
        cfg.map.gt_z_min_m,
        &cfg.gt,
        &cfg.reference_scan(),
        opts.cache_dir.as_deref(),
        &mut |d, t| progress.ground_truth(d, t),
    )?;
    let mut covered = Covered::new();
    let kb = KeyBox::from_config(&cfg.map);
    // the authors' RSV test sees the floor layer too
    let rsv_box = match cfg.rays.rsv_gain {
        RsvGain::RearSide => kb,
        RsvGain::AnyOccupied => kb.with_floor(cfg.map.resolution_m),
    };
    let res = cfg.map.resolution_m;
    let fov = Fov { h: cfg.camera.hfov_deg().to_radians(), v: cfg.camera.vfov_deg.to_radians() };
    let mut views = ViewSet::new(view_space::generate(&cfg.views));
    let mut ccfg = cfg.controller;
    ccfg.constraints.visibility = ccfg.constraints.visibility && opts.method.uses_visibility();
    let controller = Controller::new(ccfg, solids.clone(), fov.h, fov.v, robot.arm_limits.clone())?
        .with_arm_home(robot.spec.home_arm);
    let watch = Watch::new(&scene, obstacles.len());
    let mut log = if cfg.log.mcap { Some(EpisodeLog::create(&out.join("episode.mcap"))?) } else { None };
    let mut img = camera.placeholder();
    img.depth.clear();
    let mut sensing = Sensing {
        camera,
        img,
        cloud: Cloud::default(),
        last_t: f64::NEG_INFINITY,
        period: cfg.camera.integration_period_s,
        last_pose: None,
        min_motion_m: cfg.camera.min_motion_m,
        min_rotation_rad: cfg.camera.min_rotation_deg.to_radians(),
        skipped: 0,
        frames: 0,
        render_s: 0.0,
        integrate_s: 0.0,
        log_depth: cfg.log.depth_images,
        log_cloud: cfg.log.clouds,
        log_stride: cfg.log.pixel_stride as usize,
    };
    let mut result = EpisodeResult {
        robot: opts.robot.name(),
        object: object.name.clone(),
        method: opts.method,
        seed: cfg.seed,
        scene: opts.scene.clone(),
        config: cfg.clone(),
        steps: vec![],
        coverage: 0.0,
        auc: 0.0,
        entropy: 0.0,
        t_comp_s: 0.0,
        t_exec_s: 0.0,
        t_nbv_s: 0.0,
        t_total_s: 0.0,
        wall_s: 0.0,
        real_time_factor: 0.0,
        min_obstacle_distance_m: 2.0,
        robot_obstacle_contacts: 0,
        contact_pairs: vec![],
        terminations: Default::default(),
        ground_truth_voxels: gt.len(),
        surface_voxels: gt.surface.len(),
        observable_voxels: gt.observable_len,
        wall_breakdown: WallBreakdown::default(),
        complete: false,
    };
    let mut csv = std::fs::File::create(out.join("steps.csv")).map_err(|e| Error::io(out.join("steps.csv"), e))?;
    csv.write_all(csv_header().as_bytes()).map_err(|e| Error::io(out.join("steps.csv"), e))?;
    let mut breakdown = WallBreakdown::default();
    let mut counters = RayCounters::default();

    let outcome = (|| -> Result<()> {
        progress.start(cfg.nbvs);
        // step 0: the initial view
        sensing.sense(&mut scene, &robot, &mut map, log.as_ref(), 0.0)?;
        // appends a step to steps.csv, the log and result.json (rewritten atomically)
        let mut record =
            |result: &mut EpisodeResult, rec: StepRecord, log: Option<&EpisodeLog>, t: f64| -> Result<()> {
                csv.write_all(csv_row(&rec).as_bytes())
                    .and_then(|_| csv.flush())
                    .map_err(|e| Error::io(out.join("steps.csv"), e))?;
                if let Some(log) = log {
                    log.metrics(t, &serde_json::to_value(&rec).unwrap_or_default());
                }
                if let Some(t) = rec.termination {
                    *result.terminations.entry(t.name()).or_insert(0) += 1;
                }
                result.steps.push(rec);
                let cov: Vec<f64> = result.steps.iter().map(|s| s.coverage).collect();
                result.coverage = *cov.last().unwrap_or(&0.0);
                result.auc = auc(&cov);
                result.entropy = result.steps.last().map_or(0.0, |s| s.entropy);
                result.t_comp_s = result.steps.iter().map(|s| s.t_comp_s).sum();
                result.t_exec_s = result.steps.iter().map(|s| s.t_exec_s).sum();
                result.t_nbv_s = result.steps.iter().map(|s| s.t_nbv_s).sum();
                result.t_total_s = result.t_comp_s + result.t_exec_s;
                result.wall_s = wall0.elapsed().as_secs_f64();
                result.real_time_factor = result.t_exec_s / result.wall_s.max(1e-9);
                write_json_atomic(&out.join("result.json"), result)
            };
        let m0 = {
            let m = map.map()?;
            let t0 = Instant::now();
            let m0 = metrics::compute(&m.tree, &cfg.map, &gt, &mut covered)?;
            breakdown.metrics_s += t0.elapsed().as_secs_f64();
            m0
        };
        let rec0 = step_record(0, None, None, &m0, &Segment::default(), 0.0, sensing.frames, &RayCounters::default());
        record(&mut result, rec0, log.as_ref(), 0.0)?;
        progress.step(0, m0.coverage, 0.0);

        let mut tracker = FocusTracker::default();
        for k in 1..=cfg.nbvs {
            if stop.load(Ordering::Relaxed) {
                return Err(Error::Runtime("interrupted".into()));
            }
            let frames_before = sensing.frames;
            let mut step_counters = RayCounters::default();
            let mm = map.map()?;
            let t = Instant::now();
            let choice = views.best(&mm.mirror, &rsv_box, res, fov, &cfg.rays, &mut step_counters);
            let t_nbv = t.elapsed().as_secs_f64();
            drop(mm);
            let Some(choice) = choice else { break };
            breakdown.nbv_s += t_nbv;
            let view = views.remove(choice.view).ok_or_else(|| Error::Runtime("chosen view vanished".into()))?;
            let sim_t = scene.data.time();
            if let Some(log) = &log {
                let remaining: Vec<CameraPose> = views.views.iter().map(|v| v.pose).collect();
                log.views(sim_t, Some(&view.pose), &remaining);
            }
            let mut seg = Segment { min_distance: 2.0, ..Default::default() };
            let target = Task { position: view.pose.position, direction: view.pose.optical_axis(), focus: None };
            let mut drive_to = |scene: &mut Scene,
                                sensing: &mut Sensing,
                                map: &mut PipelinedMap,
                                seg: &mut Segment,
                                tracker: &mut FocusTracker,
                                counters: &mut RayCounters,
                                mut task: Task,
                                limits: &MotionLimits|
             -> Result<MotionStats> {
                // the task's focus point for this method, at the start
                match opts.method {
                    Method::OnlyVisibility => task.focus = Some(Point3::new(0.0, 0.0, cfg.views.height_m)),
                    m if m.computes_focus() => {
                        let cam = robot.camera_pose(scene).position;
                        if tracker.due(&cam, &cfg.focus) || tracker.current.is_none() {
                            let m = map.map()?;
                            let t = Instant::now();
                            let f = focus_point(&m.mirror, &kb, res, &cam, &cfg.focus, &cfg.rays, counters);
                            drop(m);
                            seg.t_comp += t.elapsed().as_secs_f64();
                            tracker.set(f);
                            seg.focus_points += 1;
                            if let Some(log) = &log {
                                log.focus(scene.data.time(), &f.point);
                            }
                        }
                        if m == Method::Focus {
                            task.focus = tracker.current.map(|f| f.point);
                        }
                    }
                    _ => {}
                }
                let t_ctrl = std::cell::Cell::new(0.0);
                let stats =
                    motion::drive(scene, &robot, &controller, &mut task, limits, &watch, |scene, task, rec| {
                        t_ctrl.set(t_ctrl.get() + rec.output.solve_s);
                        if stop.load(Ordering::Relaxed) {
                            return Err(Error::Runtime("interrupted".into()));
                        }
                        let now = scene.data.time();
                        if now - sensing.last_t >= sensing.period - 1e-9 {
                            // integrated while the robot moves: a camera that has
                            // not moved since the last frame would see that frame again
                            if sensing.moved(&robot.camera_pose(scene)) {
                                sensing.sense(scene, &robot, map, log.as_ref(), now)?;
                            } else {
                                sensing.last_t = now;
                                sensing.skipped += 1;
                            }
                            progress.tick(now);
                        }
                        if opts.method.computes_focus() && tracker.due(&rec.camera, &cfg.focus) {
                            let m = map.map()?;
                            let t = Instant::now();
                            let f = focus_point(&m.mirror, &kb, res, &rec.camera, &cfg.focus, &cfg.rays, counters);
                            drop(m);
                            seg.t_comp += t.elapsed().as_secs_f64();
                            tracker.set(f);
                            seg.focus_points += 1;
                            if opts.method == Method::Focus {
                                task.focus = Some(f.point);
                            }
                            if let Some(log) = &log {
                                log.focus(now, &f.point);
                            }
                        }
                        Ok(())
                    })?;
                seg.control_s += t_ctrl.get();
                seg.add_motion(&stats);
                Ok(stats)
            };
            if opts.method == Method::Sampling {
                let t = Instant::now();
                let start = robot.camera_pose(&scene).position;
                let rcfg = cfg.rrt;
                let space = FreeSpace { obstacles: &solids, cfg: rcfg };
                let mut rng = Rng::new(cfg.seed.wrapping_mul(1_000_003).wrapping_add(k as u64));
                let tree = plan(&start, &view.pose.position, &space, &mut rng);
                let nodes = intermediate_nodes(&tree.path, &rcfg);
                seg.t_comp += t.elapsed().as_secs_f64();
                breakdown.plan_s += t.elapsed().as_secs_f64();
                if let Some(log) = &log {
                    log.rrt(scene.data.time(), &tree.nodes, &tree.parents, &tree.path);
                }
                let inter = MotionLimits { time_limit_s: cfg.sampling.intermediate_time_limit_s, ..cfg.motion };
                for node in &nodes {
                    let m = map.map()?;
                    let t = Instant::now();
                    let candidates = sample_views(node, &space, &mut rng);
                    let mut best: Option<(f64, CameraPose)> = None;
                    for c in &candidates {
                        let e = view_entropy(&m.mirror, &kb, res, c, fov, &cfg.rays, &mut step_counters);
                        if best.is_none_or(|b| e > b.0) {
                            best = Some((e, *c));
                        }
                    }
                    drop(m);
                    seg.views_evaluated += candidates.len() as u32;
                    seg.t_comp += t.elapsed().as_secs_f64();
                    breakdown.plan_s += t.elapsed().as_secs_f64();
                    if let Some((_, pose)) = best {
                        let task = Task { position: pose.position, direction: pose.optical_axis(), focus: None };
                        drive_to(
                            &mut scene,
                            &mut sensing,
                            &mut map,
                            &mut seg,
                            &mut tracker,
                            &mut step_counters,
                            task,
                            &inter,
                        )?;
                    }
                }
            }
            let t_plan0 = seg.t_comp;
            drive_to(
                &mut scene,
                &mut sensing,
                &mut map,
                &mut seg,
                &mut tracker,
                &mut step_counters,
                target,
                &cfg.motion,
            )?;
            if opts.method.computes_focus() {
                breakdown.plan_s += seg.t_comp - t_plan0;
            }
            breakdown.control_s += seg.control_s;
            let mm = map.map()?;
            let t = Instant::now();
            let m = metrics::compute(&mm.tree, &cfg.map, &gt, &mut covered)?;
            breakdown.metrics_s += t.elapsed().as_secs_f64();
            drop(mm);
            counters.add(&step_counters);
            result.robot_obstacle_contacts += seg.contacts;
            for p in &seg.contact_pairs {
                if !result.contact_pairs.contains(p) {
                    result.contact_pairs.push(p.clone());
                }
            }
            result.min_obstacle_distance_m = result.min_obstacle_distance_m.min(seg.min_distance);
            let now = scene.data.time();
            if let Some(log) = &log {
                log.occupied(now, &occupied_centres(&*map.map()?, &kb), res);
            }
            let rec = step_record(
                k,
                Some(view.id),
                Some(choice.gain),
                &m,
                &seg,
                t_nbv,
                sensing.frames - frames_before,
                &step_counters,
            );
            record(&mut result, rec, log.as_ref(), now)?;
            progress.step(k, m.coverage, now);
        }
        Ok(())
    })();

    // whatever happened, keep what was done readable
    breakdown.render_s = sensing.render_s;
    breakdown.map_wait_s = map.send_wait_s.get() + map.flush_wait_s.get();
    // frames waited for the map thread inside sense(); flushes before queries too
    breakdown.integrate_s = (sensing.integrate_s - map.send_wait_s.get()).max(0.0);
    result.wall_s = wall0.elapsed().as_secs_f64();
    breakdown.physics_and_rest_s = (result.wall_s
        - breakdown.render_s
        - breakdown.integrate_s
        - breakdown.map_wait_s
        - breakdown.plan_s
        - breakdown.nbv_s
        - breakdown.metrics_s
        - breakdown.control_s)
        .max(0.0);
    result.wall_breakdown = breakdown;
    let map_written = map.map().and_then(|mut m| Ok(m.tree.write_binary(&out.join("map.bt"))?));
    let log_closed = log.as_mut().map_or(Ok(()), |l| l.close());
    result.complete = outcome.is_ok() && result.steps.len() == cfg.nbvs + 1;
    write_json_atomic(&out.join("result.json"), &result)?;
    outcome?;
    map_written?;
    log_closed?;
    Ok(result)
}

#[allow(clippy::too_many_arguments)]
fn step_record(
    nbv: usize,
    view: Option<usize>,
    gain: Option<u32>,
    m: &Metrics,
    seg: &Segment,
    t_nbv: f64,
    frames: u32,
    counters: &RayCounters,
) -> StepRecord {
    StepRecord {
        nbv,
        view,
        gain,
        coverage: m.coverage,
        map_coverage: m.map_coverage,
        surface_coverage: m.surface_coverage,
        entropy: m.entropy,
        covered_volume_m3: m.covered_volume_m3,
        occupied: m.occupied,
        free: m.free,
        unknown: m.unknown,
        t_comp_s: seg.t_comp,
        t_exec_s: seg.t_exec,
        t_nbv_s: t_nbv,
        focus_points: seg.focus_points,
        views_evaluated: seg.views_evaluated,
        termination: seg.termination,
        final_position_error_m: seg.final_errors.map(|e| e.0),
        final_direction_error: seg.final_errors.map(|e| e.1),
        residual: seg.final_errors.map(|e| e.2),
        camera_travel_m: seg.camera_travel,
        base_travel_m: seg.base_travel,
        frames,
        rays_cast: counters.rays_cast,
        voxels_visited: counters.voxels_visited,
        qp_failures: seg.qp_failures,
        robot_obstacle_contacts: seg.contacts,
    }
}

/// Centres of the occupied voxels in the box (for the log).
fn occupied_centres(map: &Map, kb: &KeyBox) -> Vec<Point3<f64>> {
    let (lo, hi) = kb.coord_bounds(map.resolution());
    let mut leaves = vec![];
    if map.tree.leaves_in_box(lo, hi, &mut leaves).is_err() {
        return vec![];
    }
    leaves
        .iter()
        .filter(|l| l.log_odds >= 0.0 && l.depth == octomap_sys::TREE_DEPTH)
        .map(|l| {
            let c = map.tree.key_to_coord(l.key);
            Point3::new(c[0], c[1], c[2])
        })
        .collect()
}
