//! `focusnbv goto`: drive the camera of a robot to a target position and
//! direction, optionally keeping a focus point in view; writes `goto.json`.

use std::path::Path;

use nalgebra::{Point3, Vector3};
use serde::Serialize;

use crate::config::CameraConfig;
use crate::control::{ControllerConfig, Task};
use crate::error::{Error, Result};
use crate::motion::{self, MotionLimits, MotionStats, Watch};
use crate::robot::Robot;
use crate::sim::scene::{Obstacle, RobotKind, Scene};

/// What a goto runs: the robot, the camera's target and the settings it runs under.
#[derive(Debug, Clone)]
pub struct GotoOptions {
    /// Which robot drives.
    pub robot: RobotKind,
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
}

impl GotoOptions {
    /// The episode's defaults for this robot: the same controller, limits and camera.
    pub fn new(robot: RobotKind, target: Point3<f64>, direction: Vector3<f64>) -> Self {
        let cfg = crate::episode::LoadedConfig::load(None, &[])
            .and_then(|l| l.for_robot(robot.spec()))
            .map(|l| l.config)
            .unwrap_or_default();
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
        }
    }
}

/// The outcome of a goto (`goto.json`): the request, the motion's statistics and the
/// final pose.
#[derive(Debug, Clone, Serialize)]
pub struct GotoReport {
    /// The robot's name.
    pub robot: &'static str,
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
}

/// The object-free scene of a goto: the robot (at its start) and the obstacles.
pub fn goto_scene(opts: &GotoOptions) -> Result<(Scene, Robot)> {
    motion::robot_scene(opts.robot, &opts.obstacles, opts.camera, opts.start.as_deref())
}

/// Runs a goto; returns the report (and the final scene for inspection).
pub fn run(opts: &GotoOptions) -> Result<(GotoReport, Scene, Robot)> {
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
    let t = std::time::Instant::now();
    let stats = motion::drive(&mut scene, &robot, &controller, &mut task, &opts.limits, &watch, |_, _, _| Ok(()))?;
    let wall_s = t.elapsed().as_secs_f64();
    let cam = robot.camera_pose(&scene);
    let l = cam.optical_axis();
    let q = robot.q(&scene);
    let report = GotoReport {
        robot: opts.robot.name(),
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
    };
    Ok((report, scene, robot))
}

/// Runs a goto and writes `out/goto.json`.
pub fn run_to_dir(opts: &GotoOptions, out: &Path) -> Result<GotoReport> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let (report, _, _) = run(opts)?;
    crate::util::write_json_atomic(&out.join("goto.json"), &report)?;
    Ok(report)
}
