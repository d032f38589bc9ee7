//! Executes a motion on MuJoCo: the controller at the control period, velocity
//! commands held over finer physics steps, the legged robot's gait, and the
//! measurements of a run (contacts, obstacle distances, visibility, QP
//! outcomes), until the task converges, stalls or runs out of time.

use mujoco_rs::prelude::*;
use nalgebra::Point3;
use serde::Serialize;

use crate::config::CameraConfig;
use crate::control::{task_error, ControlOutput, Controller, ControllerConfig, Task};
use crate::error::{Error, Result};
use crate::geometry::Solid;
use crate::robot::RobotRef;
use crate::robot::{KinematicState, Robot};
use crate::sim::objects::Object;
use crate::sim::scene::{is_robot_group, Obstacle, Scene, SceneSpec};

/// A scene of the robot among `obstacles`, without an object (goto, sweeps,
/// benchmarks), the robot at `start` (base x, y, yaw, arm...) or at home.
pub fn robot_scene(
    robot: &RobotRef,
    obstacles: &[Obstacle],
    camera: CameraConfig,
    start: Option<&[f64]>,
) -> Result<(Scene, Robot)> {
    robot_scene_drawn(robot, obstacles, camera, start, false)
}

/// [`robot_scene`] with the robot's visual meshes where `visuals` (a picture
/// of it is taken: [`SceneSpec::robot_visuals`]).
pub fn robot_scene_drawn(
    robot: &RobotRef,
    obstacles: &[Obstacle],
    camera: CameraConfig,
    start: Option<&[f64]>,
    visuals: bool,
) -> Result<(Scene, Robot)> {
    let empty = Object { name: "none".into(), parts: vec![] };
    let spec = SceneSpec {
        object: &empty,
        robot: Some(robot),
        obstacles: obstacles.to_vec(),
        camera,
        scan_rig: false,
        robot_visuals: visuals,
    };
    let mut scene = Scene::build(&spec)?;
    let robot = Robot::resolve(&scene, robot)?;
    match start {
        Some(q) if q.len() == robot.n => {
            check_start(q)?;
            robot.set_q(&mut scene, q)
        }
        Some(q) => {
            return Err(Error::Input(format!("start configuration has {} values, expected {}", q.len(), robot.n)))
        }
        None => robot.set_home(&mut scene),
    }
    Ok((scene, robot))
}

/// A start configuration's values: finite, the base within the scene's reach (a NaN
/// would reach MuJoCo's state and the QP). A joint past its limit is a start the
/// relaxed QP drives back, so limits are not checked.
fn check_start(q: &[f64]) -> Result<()> {
    if let Some((k, v)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::Input(format!("start configuration: value {} is {v}: expected a finite number", k + 1)));
    }
    let reach = crate::sim::scene::SCENE_EXTENT_M;
    if q.iter().take(2).any(|v| v.abs() > reach) {
        return Err(Error::Input(format!(
            "start configuration: base x, y = {}, {}: expected within {reach} m of the object's axis",
            q[0], q[1]
        )));
    }
    Ok(())
}

/// The controller of `robot` among `obstacles`, for a camera of `camera`'s
/// field of view (the visibility constraint's planes), pulled towards the
/// robot's home arm posture.
pub fn controller_for(
    robot: &Robot,
    cfg: ControllerConfig,
    obstacles: Vec<Solid>,
    camera: &CameraConfig,
) -> Result<Controller> {
    let (h, v) = (camera.hfov_deg().to_radians(), camera.vfov_deg.to_radians());
    Ok(Controller::new(cfg, obstacles, h, v, robot.arm_limits.clone())?
        .with_arm_home(&robot.spec.home_arm)
        .with_differential_base(robot.spec.base_kind == crate::robot::BaseKind::Differential, robot.home_camera))
}

/// Obstacle distances are measured up to this (m): MuJoCo's geom distance
/// needs a cap, and nothing farther matters to the controller.
pub const DISTANCE_CAP_M: f64 = 2.0;

/// Convergence and time limits (docs/architecture.md's defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotionLimits {
    /// Simulated time between control steps (s); physics steps at the model's timestep in between.
    pub control_period_s: f64,
    /// Converged when the norm of the 6-vector task error is below this.
    pub tolerance: f64,
    /// Stalled when the error norm stayed within `stall_delta` over
    /// `stall_steps` control steps.
    pub stall_delta: f64,
    /// Length of the stall window, control steps.
    pub stall_steps: usize,
    /// Simulated-time limit of a motion (s). The paper says 120 s; the wheeled robot needs
    /// 133-138 s for the views on the far side of the object at its 0.1 m/s
    /// base limit (`focusnbv bench sweep`), so 300 s.
    pub time_limit_s: f64,
}

impl Default for MotionLimits {
    fn default() -> Self {
        Self { control_period_s: 0.05, tolerance: 0.01, stall_delta: 0.001, stall_steps: 250, time_limit_s: 300.0 }
    }
}

impl MotionLimits {
    /// Checks that the period, tolerance, time limit and stall window are
    /// positive and finite and the stall band not negative; an input error
    /// naming the key otherwise.
    pub fn validate(&self) -> Result<()> {
        for (k, v) in [
            ("motion.control_period_s", self.control_period_s),
            ("motion.tolerance", self.tolerance),
            ("motion.time_limit_s", self.time_limit_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::Input(format!("{k} = {v}: expected a positive number")));
            }
        }
        // a motion's simulated time stays bounded (11.6 days)
        if self.time_limit_s > 1e6 {
            return Err(Error::Input(format!("motion.time_limit_s = {}: expected at most 1e6 s", self.time_limit_s)));
        }
        if !(self.stall_delta.is_finite() && self.stall_delta >= 0.0) {
            return Err(Error::Input(format!("motion.stall_delta = {}: expected a number >= 0", self.stall_delta)));
        }
        if self.stall_steps == 0 {
            return Err(Error::Input("motion.stall_steps = 0: expected at least 1".into()));
        }
        Ok(())
    }
}

/// How a motion ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// The task error fell below the tolerance.
    Converged,
    /// The error stopped changing short of the tolerance.
    Stalled,
    /// The simulated-time limit ran out.
    TimeLimit,
    /// Stopped short of a target that the controller's own constraints rule
    /// out (inside the forbidden cylinder or an obstacle, for the camera's sphere).
    Unreachable,
}

impl Termination {
    /// Every termination.
    pub const ALL: [Termination; 4] =
        [Termination::Converged, Termination::Stalled, Termination::TimeLimit, Termination::Unreachable];

    /// The termination's name in results (`time_limit`, ...).
    pub fn name(&self) -> &'static str {
        match self {
            Termination::Converged => "converged",
            Termination::Stalled => "stalled",
            Termination::TimeLimit => "time_limit",
            Termination::Unreachable => "unreachable",
        }
    }
}

/// What a run measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotionStats {
    /// True when the motion converged.
    pub converged: bool,
    /// How the motion ended.
    pub termination: Termination,
    /// Simulated duration of the motion (s).
    pub sim_time_s: f64,
    /// Control steps taken.
    pub control_steps: usize,
    /// Norm of the 6-vector task error at the end.
    pub final_error: f64,
    /// Camera position error at the end (m).
    pub final_position_error_m: f64,
    /// Optical-axis error ||l - d|| at the end (unitless).
    pub final_direction_error: f64,
    /// Why the target is unreachable (with `Termination::Unreachable`).
    pub unreachable: Option<String>,
    /// Smallest distance between a robot geom and an obstacle geom (MuJoCo's
    /// geom distance, capped at [`DISTANCE_CAP_M`]; the cap without obstacles).
    pub min_obstacle_distance_m: f64,
    /// MuJoCo contacts between robot geoms and obstacle or object geoms,
    /// summed over all physics steps.
    pub robot_obstacle_contacts: usize,
    /// Names of the robot and obstacle geoms that touched ("robot/obstacle").
    pub contact_pairs: Vec<String>,
    /// Largest amount by which the focus point came closer than `d_th` to a
    /// FoV plane (m; 0 when it never did).
    pub max_visibility_violation_m: f64,
    /// The smallest distance of the focus point to a FoV plane itself (m;
    /// negative: the point was outside the real FoV; None: no focus point).
    pub min_visibility_distance_m: Option<f64>,
    /// Control steps whose QP was not accepted (zero velocities sent).
    pub qp_failures: usize,
    /// Control steps whose QP was infeasible with the circulation row and
    /// was solved without it.
    pub circulation_dropped: usize,
    /// Control steps whose QP was still infeasible and was solved with its
    /// violated safety rows relaxed ([`crate::control::qp::Qp::relaxed`]).
    pub qp_relaxed_steps: usize,
    /// Safety rows relaxed, summed over control steps.
    pub qp_relaxed_rows: usize,
    /// QP rows left out for a non-finite entry or bound, summed over control steps.
    pub qp_rows_dropped: usize,
    /// Median QP solve time (ms, wall).
    pub qp_solve_ms_median: f64,
    /// Largest excursion past an arm joint limit (rad; 0 when none).
    pub max_joint_limit_violation_rad: f64,
    /// Camera path length (m), summed over control steps.
    pub camera_travel_m: f64,
    /// Base path length in the plane (m), summed over control steps.
    pub base_travel_m: f64,
}

/// Per-control-step record passed to the hook.
#[derive(Debug, Clone)]
pub struct StepRecord<'a> {
    /// Simulated time since the motion started (s).
    pub time_s: f64,
    /// The control step's output.
    pub output: &'a ControlOutput,
    /// Camera position at the step (m).
    pub camera: Point3<f64>,
}

/// Geoms the run watches: the robot's and the obstacles' (and the object's).
#[derive(Debug, Clone)]
pub struct Watch {
    robot: Vec<usize>,
    obstacles: Vec<usize>,
    solids: Vec<bool>,
}

impl Watch {
    /// The robot's colliding geoms, the scene's first `n_obstacles` obstacle geoms, and
    /// the object's geoms (for contacts).
    pub fn new(scene: &Scene, n_obstacles: usize) -> Self {
        let m = &*scene.model;
        let ngeom = m.ffi().ngeom as usize;
        let groups = m.geom_group();
        let contype = m.geom_contype();
        let robot: Vec<usize> = (0..ngeom).filter(|&g| is_robot_group(groups[g]) && contype[g] != 0).collect();
        let obstacles: Vec<usize> =
            (0..n_obstacles).filter_map(|i| m.name_to_id(MjtObjBase::mjOBJ_GEOM, &format!("obstacle_{i}"))).collect();
        let mut solids = vec![false; ngeom];
        for &g in &obstacles {
            solids[g] = true;
        }
        let mut i = 0;
        while let Some(g) = m.name_to_id(MjtObjBase::mjOBJ_GEOM, &format!("object_{i}")) {
            solids[g] = true;
            i += 1;
        }
        Self { robot, obstacles, solids }
    }

    /// Robot-obstacle contacts now; new pairs are added to `pairs`.
    fn contacts(&self, scene: &Scene, pairs: &mut Vec<String>) -> usize {
        let is_robot = |g: i32| g >= 0 && self.robot.binary_search(&(g as usize)).is_ok();
        let is_solid = |g: i32| g >= 0 && self.solids[g as usize];
        let mut n = 0;
        for c in scene.data.contact().iter() {
            let (a, b) = (c.geom[0], c.geom[1]);
            let (r, o) = if is_robot(a) && is_solid(b) {
                (a, b)
            } else if is_robot(b) && is_solid(a) {
                (b, a)
            } else {
                continue;
            };
            n += 1;
            let name = |g: i32| scene.model.id_to_name(MjtObjBase::mjOBJ_GEOM, g as usize).unwrap_or("?").to_string();
            crate::util::extend_unique(pairs, &[format!("{}/{}", name(r), name(o))]);
        }
        n
    }

    fn min_distance(&self, scene: &mut Scene) -> f64 {
        let mut best = DISTANCE_CAP_M;
        for &r in &self.robot {
            for &o in &self.obstacles {
                let d = scene.data.geom_distance(r, o, DISTANCE_CAP_M, None);
                best = best.min(d);
            }
        }
        best
    }
}

/// Drives the robot until the task converges, stalls or times out. `hook` runs
/// after every control step (sensing, focus-point updates: it may change the
/// task's focus point).
pub fn drive(
    scene: &mut Scene,
    robot: &Robot,
    controller: &Controller,
    task: &mut Task,
    limits: &MotionLimits,
    watch: &Watch,
    mut hook: impl FnMut(&mut Scene, &mut Task, &StepRecord) -> Result<()>,
) -> Result<MotionStats> {
    limits.validate()?;
    controller.reset();
    let dt = scene.model.opt().timestep;
    let substeps = ((limits.control_period_s / dt).round() as usize).max(1);
    let t0 = scene.data.time();
    let mut errors: Vec<f64> = vec![];
    let mut solve_ms = vec![];
    let mut stats = MotionStats::new();
    let mut moving = 0.0;
    scene.data.forward();
    let mut last_cam = robot.camera_pose(scene).position;
    let mut last_base = robot.q(scene);
    loop {
        let st = robot.state(scene);
        let out = controller.compute(&st, task);
        let e = out.error.norm();
        errors.push(e);
        solve_ms.push(out.solve_s * 1e3);
        stats.record_step(&out, &st, robot, controller, watch, scene);
        let elapsed = scene.data.time() - t0;
        let termination = termination(&errors, elapsed, limits);
        hook(scene, task, &StepRecord { time_s: elapsed, output: &out, camera: st.camera.position })?;
        if let Some(t) = termination {
            robot.command(scene, &vec![0.0; robot.n]);
            stats.end(t, &st, task, controller);
            break;
        }
        let qdot: Vec<f64> = out.qdot.iter().cloned().collect();
        robot.command(scene, &qdot);
        // the legged robot trots in proportion to its base command
        if let Some(g) = &robot.spec.gait {
            moving += (g.amplitude_for(qdot[0], qdot[1], qdot[2]) - moving) * g.ease_per_step;
        }
        for _ in 0..substeps {
            robot.drive_gait(scene, scene.data.time(), moving);
            robot.steer_base(scene);
            scene.data.step();
            stats.robot_obstacle_contacts += watch.contacts(scene, &mut stats.contact_pairs);
        }
        scene.data.forward();
        stats.control_steps += 1;
        let cam = robot.camera_pose(scene).position;
        stats.camera_travel_m += (cam - last_cam).norm();
        last_cam = cam;
        let q = robot.q(scene);
        stats.base_travel_m += (q[0] - last_base[0]).hypot(q[1] - last_base[1]);
        last_base = q;
    }
    stats.sim_time_s = scene.data.time() - t0;
    stats.qp_solve_ms_median = crate::util::median(&solve_ms);
    Ok(stats)
}

/// How a motion ends after the task errors `errors` (the last one now) at
/// `elapsed` simulated seconds: converged below the tolerance, stalled
/// (the error stayed within `stall_delta` over the last `stall_steps`
/// steps), out of time, or not yet (None).
pub fn termination(errors: &[f64], elapsed: f64, limits: &MotionLimits) -> Option<Termination> {
    let e = *errors.last()?;
    let stalled = errors.len() > limits.stall_steps && {
        let w = &errors[errors.len() - 1 - limits.stall_steps..];
        let (lo, hi) = w.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        hi - lo < limits.stall_delta
    };
    if e < limits.tolerance {
        Some(Termination::Converged)
    } else if stalled {
        Some(Termination::Stalled)
    } else if elapsed >= limits.time_limit_s - 1e-9 {
        Some(Termination::TimeLimit)
    } else {
        None
    }
}

impl MotionStats {
    /// The statistics of a motion about to start.
    fn new() -> Self {
        Self {
            converged: false,
            termination: Termination::TimeLimit,
            sim_time_s: 0.0,
            control_steps: 0,
            final_error: f64::NAN,
            final_position_error_m: f64::NAN,
            final_direction_error: f64::NAN,
            unreachable: None,
            min_obstacle_distance_m: DISTANCE_CAP_M,
            robot_obstacle_contacts: 0,
            contact_pairs: vec![],
            max_visibility_violation_m: 0.0,
            min_visibility_distance_m: None,
            qp_failures: 0,
            circulation_dropped: 0,
            qp_relaxed_steps: 0,
            qp_relaxed_rows: 0,
            qp_rows_dropped: 0,
            qp_solve_ms_median: f64::NAN,
            max_joint_limit_violation_rad: 0.0,
            camera_travel_m: 0.0,
            base_travel_m: 0.0,
        }
    }

    /// What one control step measured: the QP's outcome, the visibility
    /// distances, joint-limit violations and the nearest obstacle.
    fn record_step(
        &mut self,
        out: &ControlOutput,
        st: &KinematicState,
        robot: &Robot,
        controller: &Controller,
        watch: &Watch,
        scene: &mut Scene,
    ) {
        if !out.status.accepted() {
            self.qp_failures += 1;
        }
        self.circulation_dropped += usize::from(out.circulation_dropped);
        self.qp_relaxed_steps += usize::from(out.relaxed_rows > 0);
        self.qp_relaxed_rows += out.relaxed_rows;
        self.qp_rows_dropped += out.dropped_rows;
        if let Some(d) = out.visibility {
            let m = d.iter().cloned().fold(f64::INFINITY, f64::min);
            self.max_visibility_violation_m = self.max_visibility_violation_m.max(-m);
            let raw = m + controller.cfg.d_th_m;
            self.min_visibility_distance_m = Some(self.min_visibility_distance_m.map_or(raw, |v: f64| v.min(raw)));
        }
        for (k, &(lo, hi)) in robot.arm_limits.iter().enumerate() {
            let q = st.q[robot.n_base() + k];
            self.max_joint_limit_violation_rad = self.max_joint_limit_violation_rad.max(lo - q).max(q - hi);
        }
        if !watch.obstacles.is_empty() {
            self.min_obstacle_distance_m = self.min_obstacle_distance_m.min(watch.min_distance(scene));
        }
    }

    /// The motion ended with `t` in state `st`: a stop short of a target the
    /// controller's own constraints rule out is `Unreachable`; the final errors.
    fn end(&mut self, mut t: Termination, st: &KinematicState, task: &Task, controller: &Controller) {
        if t != Termination::Converged {
            self.unreachable = controller.unreachable_reason(st.ee_sphere.radius, task);
            if self.unreachable.is_some() {
                t = Termination::Unreachable;
            }
        }
        self.termination = t;
        self.converged = t == Termination::Converged;
        let err = task_error(st, task);
        self.final_error = err.norm();
        self.final_position_error_m = err.rows(0, 3).norm();
        self.final_direction_error = err.rows(3, 3).norm();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_motion_converges_stalls_or_times_out_in_that_order() {
        let l = MotionLimits {
            tolerance: 0.01,
            stall_delta: 1e-3,
            stall_steps: 3,
            time_limit_s: 10.0,
            ..Default::default()
        };
        assert_eq!(termination(&[], 0.0, &l), None);
        assert_eq!(termination(&[0.5, 0.3, 0.1], 1.0, &l), None);
        // below the tolerance wins over a flat window and the time limit
        assert_eq!(termination(&[0.005; 5], 20.0, &l), Some(Termination::Converged));
        // flat over stall_steps + 1 errors: stalled (not with only stall_steps)
        assert_eq!(termination(&[0.2, 0.2, 0.2], 1.0, &l), None);
        assert_eq!(termination(&[0.9, 0.2, 0.2004, 0.2, 0.2008], 1.0, &l), Some(Termination::Stalled));
        assert_eq!(termination(&[0.9, 0.2, 0.2004, 0.2, 0.2020], 1.0, &l), None);
        assert_eq!(termination(&[0.9, 0.5], 10.0 - 1e-10, &l), Some(Termination::TimeLimit));
    }
}
