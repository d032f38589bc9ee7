//! `focusnbv goto`: drive the camera of a robot to a target position and
//! direction, optionally keeping a focus point in view; writes `goto.json`.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::{Point3, Vector3};
use serde::Serialize;

use crate::config::CameraConfig;
use crate::control::{Constraint, ControllerConfig, Task};
use crate::episode::overview::Overview;
use crate::error::{Error, Result};
use crate::motion::{self, MotionLimits, MotionStats, Watch};
use crate::robot::Robot;
use crate::robot::RobotRef;
use crate::sim::scene::{Obstacle, Scene};

/// What a goto runs: the robot, the camera's target and the settings it runs under.
#[derive(Debug, Clone)]
pub struct GotoOptions {
    /// Which robot drives.
    pub robot: RobotRef,
    /// Target camera position, world frame (m).
    pub target: Point3<f64>,
    /// Target optical axis (any non-zero length: normalised by `run`).
    pub direction: Vector3<f64>,
    /// A point to keep in view on the way (soft visibility constraint); None: none.
    pub focus: Option<Point3<f64>>,
    /// Static obstacles of the scene.
    pub obstacles: Vec<Obstacle>,
    /// Controller parameters.
    pub controller: ControllerConfig,
    /// Convergence and time limits.
    pub limits: MotionLimits,
    /// The depth camera (its FoV sets the visibility planes).
    pub camera: CameraConfig,
    /// Start configuration (base x, y, yaw, arm...); the robot's home when None.
    pub start: Option<Vec<f64>>,
    /// The overview camera's settings (`log.overview_*`, `log.video_speed`).
    pub log: crate::episode::config::LogConfig,
    /// A time-lapse of the overview camera (`.gif` or `.mp4`); None: none.
    pub video: Option<std::path::PathBuf>,
}

impl GotoOptions {
    /// The episode's defaults for this robot: the same controller, limits and camera.
    pub fn new(robot: RobotRef, target: Point3<f64>, direction: Vector3<f64>) -> Self {
        let cfg = crate::episode::LoadedConfig::load(None, &[])
            .and_then(|l| l.for_robot(&robot))
            .map(|l| l.config)
            .unwrap_or_default();
        Self::from_config(robot, target, direction, cfg)
    }

    /// The episode's settings with `sets` (`KEY=VALUE`, as `episode --set`) applied.
    pub fn with_settings(
        robot: RobotRef,
        target: Point3<f64>,
        direction: Vector3<f64>,
        sets: &[String],
    ) -> Result<Self> {
        let cfg = crate::episode::LoadedConfig::load(None, sets)?.for_robot(&robot)?.config;
        Ok(Self::from_config(robot, target, direction, cfg))
    }

    fn from_config(
        robot: RobotRef,
        target: Point3<f64>,
        direction: Vector3<f64>,
        cfg: crate::episode::EpisodeConfig,
    ) -> Self {
        Self {
            robot,
            target,
            direction,
            focus: None,
            obstacles: vec![],
            controller: cfg.controller,
            limits: cfg.motion,
            camera: cfg.camera,
            start: None,
            log: cfg.log,
            video: None,
        }
    }
}

/// The outcome of a goto (`goto.json`): the request, the motion's statistics and the
/// final pose.
#[derive(Debug, Clone, Serialize)]
pub struct GotoReport {
    /// The robot's name.
    pub robot: String,
    /// Target camera position (m).
    pub target: [f64; 3],
    /// Target optical axis, normalised.
    pub direction: [f64; 3],
    /// The focus point kept in view, if any (m).
    pub focus: Option<[f64; 3]>,
    /// Number of obstacles in the scene.
    pub obstacles: usize,
    /// What the motion measured (its fields appear at the top level of `goto.json`).
    #[serde(flatten)]
    pub stats: MotionStats,
    /// Camera position at the end (m).
    pub final_position: [f64; 3],
    /// Optical axis at the end (unit vector).
    pub final_direction: [f64; 3],
    /// Final base x, y (m) and yaw (rad).
    pub final_base: [f64; 3],
    /// Wall time of the motion (s).
    pub wall_s: f64,
    /// Simulated over wall time of the motion.
    pub real_time_factor: f64,
    /// The `--video` file written.
    #[serde(skip)]
    pub video: Option<crate::video::VideoStats>,
}

/// The object-free scene of a goto: the robot (at its start) and the obstacles.
pub fn goto_scene(opts: &GotoOptions) -> Result<(Scene, Robot)> {
    motion::robot_scene_drawn(&opts.robot, &opts.obstacles, opts.camera, opts.start.as_deref(), opts.video.is_some())
}

/// One control step of a goto (a row of `trace.csv`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TraceRow {
    /// Simulated time since the start (s).
    pub time_s: f64,
    /// Base x, y (m) and yaw (rad).
    pub base_x: f64,
    /// See `base_x`.
    pub base_y: f64,
    /// See `base_x`.
    pub base_yaw: f64,
    /// Camera position (m).
    pub camera_x: f64,
    /// See `camera_x`.
    pub camera_y: f64,
    /// See `camera_x`.
    pub camera_z: f64,
    /// Camera position error (m).
    pub position_error_m: f64,
    /// Optical-axis error ||l - d||.
    pub direction_error: f64,
    /// Smallest visibility distance less d_th (m; empty without a focus point).
    pub visibility_min_m: Option<f64>,
    /// Smallest obstacle distance D~ of the camera and arm spheres (m; empty: none near).
    pub ee_distance_m: Option<f64>,
    /// Smallest obstacle distance D~ of the base spheres (m; empty: none near).
    pub base_distance_m: Option<f64>,
    /// Commanded base velocity: x, y (m/s), yaw (rad/s).
    pub base_vx: f64,
    /// See `base_vx`.
    pub base_vy: f64,
    /// See `base_vx`.
    pub base_wz: f64,
    /// The circulation row's unit tangent T in the plane (x, y; its sense
    /// included) in the QP that was solved; empty: no row this step.
    pub circulation_tx: Option<f64>,
    /// See `circulation_tx`.
    pub circulation_ty: Option<f64>,
    /// The row's beta: the least base speed along T it asks (m/s; negative:
    /// the most it allows against T).
    pub circulation_beta: Option<f64>,
    /// The QP was infeasible with the circulation row and was solved without it.
    pub circulation_dropped: bool,
}

/// Runs a goto; returns the report (and the final scene for inspection).
pub fn run(opts: &GotoOptions) -> Result<(GotoReport, Scene, Robot)> {
    run_traced(opts, &AtomicBool::new(false), &mut vec![])
}

/// Runs a goto until it ends or `stop` is set (then an "interrupted" error);
/// returns the report and the final scene, and leaves the per-step trace in
/// `trace` either way.
pub fn run_traced(
    opts: &GotoOptions,
    stop: &AtomicBool,
    trace: &mut Vec<TraceRow>,
) -> Result<(GotoReport, Scene, Robot)> {
    let n = opts.direction.norm();
    if !(n > 1e-9 && n.is_finite()) {
        return Err(Error::Input(format!("--direction {:?}: expected a non-zero vector", opts.direction)));
    }
    if !opts.target.coords.iter().all(|v| v.is_finite()) {
        return Err(Error::Input("--target must be finite".into()));
    }
    let (mut scene, robot) = goto_scene(opts)?;
    let solids = opts.obstacles.iter().map(|o| o.solid()).collect();
    let controller = motion::controller_for(&robot, opts.controller, solids, &opts.camera)?;
    let mut task = Task { position: opts.target, direction: opts.direction / n, focus: opts.focus };
    let watch = Watch::new(&scene, opts.obstacles.len());
    // a goto has no log: its overview is for the video alone, framing the
    // start and the target
    let start = robot.camera_pose(&scene).position;
    let centre = nalgebra::center(&start, &opts.target);
    let arena = (Point3::new(centre.x, centre.y, 0.5), (opts.target - start).norm() / 2.0 + 1.5);
    let mut overview = Overview::new(&scene, &opts.log, arena, None, opts.video.as_deref())?;
    let t = std::time::Instant::now();
    let stats = motion::drive(&mut scene, &robot, &controller, &mut task, &opts.limits, &watch, |sc, task, rec| {
        if stop.load(Ordering::Relaxed) {
            return Err(Error::Runtime("interrupted".into()));
        }
        if let Some(o) = overview.as_mut() {
            o.capture_if_due(sc, &robot, task, rec.time_s)?;
        }
        let q = robot.q(sc);
        let e = &rec.output.error;
        let v = &rec.output.qdot;
        let qp = &rec.output.qp;
        // the row is -T^T qdot_base <= -beta
        let circulation =
            qp.groups.iter().position(|g| *g == Constraint::Circulation).map(|i| (qp.a[i].clone(), qp.b[i]));
        trace.push(TraceRow {
            time_s: rec.time_s,
            base_x: q[0],
            base_y: q[1],
            base_yaw: q[2],
            camera_x: rec.camera.x,
            camera_y: rec.camera.y,
            camera_z: rec.camera.z,
            position_error_m: e.rows(0, 3).norm(),
            direction_error: e.rows(3, 3).norm(),
            visibility_min_m: rec.output.visibility.map(|d| d.iter().cloned().fold(f64::INFINITY, f64::min)),
            ee_distance_m: rec.output.ee_distance,
            base_distance_m: rec.output.base_distance,
            base_vx: v[0],
            base_vy: v[1],
            base_wz: v[2],
            circulation_tx: circulation.as_ref().map(|(a, _)| -a[0]),
            circulation_ty: circulation.as_ref().map(|(a, _)| -a[1]),
            circulation_beta: circulation.as_ref().map(|(_, b)| -b),
            circulation_dropped: rec.output.circulation_dropped,
        });
        Ok(())
    })?;
    let wall_s = t.elapsed().as_secs_f64();
    let video = overview.take().map(|o| o.finish()).transpose()?.flatten();
    let cam = robot.camera_pose(&scene);
    let l = cam.optical_axis();
    let q = robot.q(&scene);
    let report = GotoReport {
        robot: opts.robot.name.clone(),
        target: [opts.target.x, opts.target.y, opts.target.z],
        direction: [task.direction.x, task.direction.y, task.direction.z],
        focus: opts.focus.map(|f| [f.x, f.y, f.z]),
        obstacles: opts.obstacles.len(),
        real_time_factor: stats.sim_time_s / wall_s.max(1e-9),
        stats,
        final_position: [cam.position.x, cam.position.y, cam.position.z],
        final_direction: [l.x, l.y, l.z],
        final_base: [q[0], q[1], q[2]],
        wall_s,
        video,
    };
    Ok((report, scene, robot))
}

/// Runs a goto and writes `out/goto.json` and `out/trace.csv` (one row per control step).
/// `stop` (Ctrl-C, SIGTERM) ends it early with an error; the trace so far is written.
pub fn run_to_dir(opts: &GotoOptions, out: &Path, stop: &AtomicBool) -> Result<GotoReport> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let mut trace = vec![];
    let ran = run_traced(opts, stop, &mut trace);
    write_trace(&out.join("trace.csv"), &trace)?;
    let (report, _, _) = ran?;
    crate::util::write_json_atomic(&out.join("goto.json"), &report)?;
    Ok(report)
}

/// Written whole or not at all: a failure leaves no half trace beside an older goto.json.
fn write_trace(path: &Path, trace: &[TraceRow]) -> Result<()> {
    let mut w = csv::Writer::from_writer(vec![]);
    for row in trace {
        w.serialize(row).map_err(|e| Error::Runtime(format!("{}: {e}", path.display())))?;
    }
    let bytes = w.into_inner().map_err(|e| Error::Runtime(format!("{}: {e}", path.display())))?;
    crate::util::write_atomic(path, &bytes)
}
