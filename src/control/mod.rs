//! The whole-body controller: the QP of the paper's eq. (control-law), solved
//! with clarabel at every control step.
//!
//! ```text
//! min_{qdot, kappa} ||J qdot + lambda x~||^2 + lambda_q ||qdot||^2 + lambda_kappa ||kappa||^2
//! s.t.  -grad D^T qdot            <= lambda_e D          end-effector VFI (obstacles)
//!       -grad D_b^T qdot_base     <= lambda_d D_b        base-sphere VFIs
//!       -F'(q)^T qdot             <= lambda F            forbidden cylinder (EE, base spheres)
//!       -T^T qdot_base            <= -beta(D_b)          circulation
//!       |qdot|                    <= qdot_lim            velocity limits
//!       -lambda_phi (q - q_l) <= qdot_arm <= -lambda_phi (q - q_u)
//!       -J_v qdot - kappa         <= lambda_v d~_v       soft visibility, kappa >= 0
//!                                                      (a differential base: the arm's J_v)
//!       n_yaw^T qdot_base         =  0                   differential base only
//! ```
//! with `lambda_kappa = alpha ||p~||^gamma`. Every group can be switched off;
//! each has its file: [`task`] (the objective and its reference),
//! [`posture`], [`vfi`], [`forbidden`], [`circulation`], [`limits`] and
//! [`visibility`]; [`Controller::build`] stacks them. The settings, validated
//! when a [`Controller`] is made, are in [`config`].
//! The reference `-lambda x~` is ours in three ways, each a setting of
//! [`ControllerConfig`]: capped to what the robot can do, its optical-axis part
//! turned at most `direction_step_deg` at a time, and its position part the
//! shortest way round the forbidden cylinder where the straight line to the
//! view crosses it ([`avoidance::path_round_cylinder`]).

pub mod avoidance;
pub mod base_way;
pub mod circulation;
pub mod config;
pub mod forbidden;
pub mod limits;
pub mod nonholonomic;
pub mod posture;
pub mod qp;
pub mod steering;
pub mod task;
pub mod vfi;
pub mod visibility;

use std::cell::{Cell, RefCell};

use nalgebra::{DVector, Point3, Vector3};

use crate::error::Result;
use crate::geometry::Solid;
use crate::robot::KinematicState;
pub use config::{Constraint, ConstraintSet, ControllerConfig};
use qp::{Qp, QpStatus};

/// The slacks' weight lambda_kappa at camera position error `p_err` (m):
/// `alpha p_err^gamma`, and with `gamma_near` > 0, `alpha r^gamma (p_err / r)^gamma_near`
/// within `r = near_distance_m` (the same value at r).
///
/// Why a second exponent: near the target the task pulls with about
/// `lambda ||e||` while a violated FoV plane pushes with about
/// `lambda_kappa lambda_v |d|`; their ratio grows as `p_err^(gamma - 1)`, so
/// the task wins only below a crossover that, at gamma = 1.2, lies centimetres
/// from the target: the camera stalls there (issue 9's measurements).
pub fn slack_weight(c: &ControllerConfig, p_err: f64) -> f64 {
    let r = c.near_distance_m;
    if c.gamma_near > 0.0 && p_err < r {
        c.alpha * r.powf(c.gamma) * (p_err / r).powf(c.gamma_near)
    } else {
        c.alpha * p_err.powf(c.gamma)
    }
}

/// The factor (||p~|| / 1 m)^2, capped at 1, by which the terms that are not
/// the task (the arm's posture, the circulation's minimum speed) fade out
/// within a metre of the target, so that the target stays an equilibrium.
pub fn near_target_fade(p_err: f64) -> f64 {
    p_err.min(1.0).powi(2)
}

/// The target of a motion: camera position and optical axis, and optionally a
/// focus point to keep in view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Task {
    /// Target camera position, world frame (m).
    pub position: Point3<f64>,
    /// Target optical axis (unit vector).
    pub direction: Vector3<f64>,
    /// Point to keep in the camera's FoV (the soft visibility constraint); None: none.
    pub focus: Option<Point3<f64>>,
}

/// Task error x~ = x - x_d (6-vector).
pub fn task_error(st: &KinematicState, task: &Task) -> DVector<f64> {
    let ep = st.camera.position - task.position;
    let el = st.l - task.direction;
    DVector::from_vec(vec![ep.x, ep.y, ep.z, el.x, el.y, el.z])
}

/// The direction the controller turns the unit optical axis `l` towards: the
/// unit target `d` itself within `max_step` (radians) of it, else `l` turned
/// by `max_step` towards `d`. The error l - d has no gradient when d = -l
/// (J_l^T l = 0: a saddle at 180 deg); when l x d vanishes the turn is about
/// world z (a fixed sense, as the circulation's).
pub fn turn_target(l: &Vector3<f64>, d: &Vector3<f64>, max_step: f64) -> Vector3<f64> {
    let angle = l.dot(d).clamp(-1.0, 1.0).acos();
    if angle <= max_step {
        return *d;
    }
    let axis = l.cross(d);
    let axis = if axis.norm() > 1e-6 {
        axis.normalize()
    } else {
        // world z made orthogonal to l: a turn about it stays as level as l is
        let z = Vector3::z() - l * l.z;
        if z.norm() > 1e-6 {
            z.normalize()
        } else {
            l.cross(&Vector3::x()).normalize()
        }
    };
    // l rotated by max_step about the axis (Rodrigues; the axis is orthogonal to l)
    l * max_step.cos() + axis.cross(l) * max_step.sin()
}

/// How far the base's and the arm's spheres reach from the base's origin,
/// horizontally (m): the arm's, as a held second arm, swing round with the base.
fn robot_reach(st: &KinematicState) -> f64 {
    st.base_spheres
        .iter()
        .chain(&st.arm_spheres)
        .map(|s| (s.center.x - st.q[0]).hypot(s.center.y - st.q[1]) + s.radius)
        .fold(0.0, f64::max)
}

/// One control step's answer and what it saw.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlOutput {
    /// Joint velocities (zero when the QP failed).
    pub qdot: DVector<f64>,
    /// The solver's outcome.
    pub status: QpStatus,
    /// The QP was infeasible with the circulation row and was solved without it.
    pub circulation_dropped: bool,
    /// Safety rows relaxed because the QP was infeasible without them
    /// relaxed (0: none; see [`Qp::relaxed`]).
    pub relaxed_rows: usize,
    /// Rows left out of the QP for a non-finite entry or bound.
    pub dropped_rows: usize,
    /// Wall time of the QP solve (s).
    pub solve_s: f64,
    /// Task error x~ = x - x_d: camera position (m), then optical axis l - d.
    pub error: DVector<f64>,
    /// Visibility distances less d_th (left, right, top, bottom), when a focus point is set.
    pub visibility: Option<[f64; 4]>,
    /// Smallest obstacle D~ (m) of the end-effector and arm spheres (None:
    /// no obstacle within the influence distance).
    pub ee_distance: Option<f64>,
    /// Smallest obstacle D~ (m) of the base spheres (None as for `ee_distance`).
    pub base_distance: Option<f64>,
    /// The QP that was solved (for checks).
    pub qp: Qp,
}

/// The whole-body QP controller for one robot.
#[derive(Debug, Clone)]
pub struct Controller {
    /// The controller's parameters.
    pub cfg: ControllerConfig,
    /// The static obstacles, as solids.
    pub obstacles: Vec<Solid>,
    /// Real camera's horizontal FoV (rad), for the visibility planes.
    pub hfov: f64,
    /// Real camera's vertical FoV (rad), for the visibility planes.
    pub vfov: f64,
    /// Arm joint limits (lower, upper), rad.
    pub arm_limits: Vec<(f64, f64)>,
    /// The arm's home posture, for the posture term (empty: no term).
    pub arm_home: Vec<f64>,
    /// The base cannot move sideways (a differential base): an equality row,
    /// and the steering term.
    pub differential_base: bool,
    /// The camera on the base with the arm at home: the steering parks the base for it.
    pub home_camera: steering::HomeCamera,
    /// The circulation's sense at the last step built while the base was
    /// within D_0 of something (`circulation_sense_hold`); None otherwise.
    circulation_sense: Cell<Option<f64>>,
    /// A differential base's way round the obstacles to its current goal.
    way: RefCell<Option<BaseWay>>,
}

/// A differential base's way for one goal and the approach point it leads
/// to: planned when the goal, the robot's reach or the circle it keeps out of
/// moves by more than a millimetre or a centimetre.
#[derive(Debug, Clone)]
struct BaseWay {
    key: [i64; 5],
    approach: [f64; 2],
    map: base_way::WayMap,
    /// The sense a turn on the spot holds once its shorter sense was
    /// blocked (once a goal: a turn blocked both ways is not flipped back).
    turn_sense: Cell<Option<f64>>,
    flipped: Cell<bool>,
}

impl BaseWay {
    fn key(goal: [f64; 3], reach: f64, radius: f64) -> [i64; 5] {
        let mm = |v: f64| (v * 1e3).round() as i64;
        [mm(goal[0]), mm(goal[1]), mm(goal[2]), mm(reach / 10.0), mm(radius / 10.0)]
    }

    /// The grid round `obstacles` from the base at `q`; the approach point is
    /// the farthest free one behind the goal up to [`steering::APPROACH_M`]
    /// (an obstacle behind the view shortens it), else the goal itself.
    fn plan(obstacles: &[Solid], q: &[f64], goal: [f64; 3], reach: f64, radius: f64) -> Self {
        let mut map = base_way::WayMap::new(obstacles, reach + base_way::OBSTACLE_MARGIN_M, radius, [q[0], q[1]]);
        let approach = (0..=10)
            .rev()
            .map(|k| steering::approach_at(goal, steering::APPROACH_M * k as f64 / 10.0))
            .find(|p| map.is_free(*p))
            .unwrap_or([goal[0], goal[1]]);
        map.plan(approach);
        Self {
            key: Self::key(goal, reach, radius),
            approach,
            map,
            turn_sense: Cell::new(None),
            flipped: Cell::new(false),
        }
    }
}

impl Controller {
    /// A controller with validated parameters, no posture term yet (see
    /// [`Controller::with_arm_home`]); FoVs in radians.
    pub fn new(
        cfg: ControllerConfig,
        obstacles: Vec<Solid>,
        hfov: f64,
        vfov: f64,
        arm_limits: Vec<(f64, f64)>,
    ) -> Result<Self> {
        cfg.validate()?;
        Ok(Self {
            cfg,
            obstacles,
            hfov,
            vfov,
            arm_limits,
            arm_home: vec![],
            differential_base: false,
            home_camera: steering::HomeCamera::default(),
            circulation_sense: Cell::new(None),
            way: RefCell::new(None),
        })
    }

    /// Forgets the circulation's held sense and the base's way: a new motion
    /// chooses afresh.
    pub fn reset(&self) {
        self.circulation_sense.set(None);
        self.way.replace(None);
    }

    /// Sets the arm posture the posture term pulls towards.
    pub fn with_arm_home(mut self, home: &[f64]) -> Self {
        self.arm_home = home.to_vec();
        self
    }

    /// Makes the base differential (no sideways velocity) or not; its
    /// steering parks the base for the camera at `home_camera`.
    pub fn with_differential_base(mut self, differential: bool, home_camera: steering::HomeCamera) -> Self {
        self.differential_base = differential;
        self.home_camera = home_camera;
        self
    }

    /// A differential base's steering follows a grid's way round the
    /// obstacles (there are some, and the base's obstacle rows are on).
    fn steers_round_obstacles(&self) -> bool {
        self.differential_base && self.cfg.constraints.base_obstacles && !self.obstacles.is_empty()
    }

    /// Why no motion can bring the camera (a sphere of `ee_radius`) to the
    /// task's position under this controller's constraints: inside the
    /// forbidden cylinder or an obstacle. None when it may be reachable.
    pub fn unreachable_reason(&self, ee_radius: f64, task: &Task) -> Option<String> {
        let c = &self.cfg;
        let p = task.position;
        if c.constraints.forbidden_region && c.forbidden_radius_m > 0.0 {
            let d = p.x.hypot(p.y) - c.forbidden_radius_m - ee_radius;
            if d < 0.0 {
                return Some(format!(
                    "the target is {:.3} m inside the forbidden cylinder for the camera's sphere",
                    -d
                ));
            }
        }
        if c.constraints.ee_obstacles {
            let inf = c.influence_distance_m;
            let count = c.smin_count;
            if let Some(d) =
                crate::geometry::obstacles_distance(&self.obstacles, &p, ee_radius, c.h_m, c.delta_m, inf, count)
            {
                if d.value < 0.0 {
                    return Some(format!("the target is {:.3} m inside an obstacle's margin", -d.value));
                }
            }
        }
        None
    }

    /// Builds the QP for a state and task; remembers the circulation's sense
    /// for the next step (`circulation_sense_hold`; [`Controller::reset`] forgets it).
    pub fn build(&self, st: &KinematicState, task: &Task) -> (Qp, ControlInfo) {
        let c = &self.cfg;
        let reference = task::Reference::new(c, st, task);
        let focus = if c.constraints.visibility { task.focus } else { None };
        // the soft visibility rows' slacks follow the joints
        let nk = if focus.is_some() { 4 } else { 0 };
        let mut qp = Qp::new(st.q.len() + nk);
        let mut info = ControlInfo { error: reference.error.clone(), ..Default::default() };
        task::objective(&mut qp, c, st, &reference, nk);
        posture::objective(&mut qp, c, st, &self.arm_home, reference.p_err);
        // the row groups, in this order (the solver's iterates depend on it)
        vfi::end_effector(&mut qp, c, st, &self.obstacles, &mut info);
        let near = vfi::base(&mut qp, c, st, &self.obstacles, &mut info);
        let mut forbidden = forbidden::rows(&mut qp, c, st);
        let steered = self.differential_base && c.steering_weight > 0.0;
        if steered {
            // the steering's way goes round the cylinder; a circulation round
            // it would hold the base against the way's sense (TIAGo stalled)
            forbidden.clear();
        }
        if !(steered && self.steers_round_obstacles()) {
            // (the grid's way goes round the obstacles too: a circulation
            // round them, with no sideways velocity a push along the heading,
            // reversed TIAGo away from its way and held it there)
            circulation::row(&mut qp, c, near, forbidden, reference.heading, reference.p_err, &self.circulation_sense);
        }
        limits::velocity(&mut qp, c, st);
        limits::position(&mut qp, c, st, &self.arm_limits);
        if self.differential_base {
            nonholonomic::row(&mut qp, st);
            let q = st.q.as_slice();
            let goal = steering::base_goal(q, task, &self.home_camera);
            let reach = robot_reach(st);
            let radius = if c.constraints.forbidden_region {
                c.forbidden_radius_m + reach + steering::WAY_MARGIN_M
            } else {
                0.0
            };
            let r = if self.steers_round_obstacles() {
                // round the obstacles: the grid's way (planned once a goal)
                let key = BaseWay::key(goal, reach, radius);
                let mut way = self.way.borrow_mut();
                let w = match &mut *way {
                    Some(w) if w.key == key => w,
                    slot => slot.insert(BaseWay::plan(&self.obstacles, q, goal, reach, radius)),
                };
                let r = steering::reference(c, q, goal, w.approach, radius, Some(&w.map), w.turn_sense.get());
                if r.xy().norm() > 0.0 {
                    // driving: the turn is over
                    w.turn_sense.set(None);
                }
                info.way_reference = Some(r);
                r
            } else {
                steering::reference(c, q, goal, steering::approach_point(goal), radius, None, None)
            };
            steering::objective(&mut qp, c, &r, steering::handover(q, goal));
        }
        if let Some(f) = focus {
            let joints = if self.differential_base {
                visibility::VisibilityJoints::ArmOnly
            } else {
                visibility::VisibilityJoints::WholeBody
            };
            info.visibility = Some(visibility::rows(&mut qp, c, st, &f, self.hfov, self.vfov, joints));
        }
        (qp, info)
    }

    /// One control step: the QP's joint velocities, or zero velocities when the
    /// solver does not report Solved or AlmostSolved. Never non-finite.
    ///
    /// When the QP is infeasible with the circulation row in, it is solved
    /// again without it (`circulation_dropped`): the row asks a minimum speed
    /// along the obstacle, a way out of local minima, not safety, and next to
    /// the forbidden cylinder that speed can exceed what the VFIs allow the
    /// camera (measured: the wheeled robot wedged between a box and the
    /// cylinder, every QP infeasible, zero commands for the rest of a sweep).
    /// When it is still infeasible, a safety row (VFI, forbidden cylinder,
    /// joint limit) asks more than the velocity limits allow (a state deep in
    /// a margin or past a limit): the QP is solved once more with those rows
    /// relaxed, never past "no further in" ([`Qp::relaxed`], `relaxed_rows`).
    pub fn compute(&self, st: &KinematicState, task: &Task) -> ControlOutput {
        let (mut qp, info) = self.build(st, task);
        let dropped_rows = qp.dropped;
        let t = std::time::Instant::now();
        let mut sol = qp.solve();
        let mut circulation_dropped = false;
        if matches!(sol, Ok((_, QpStatus::Infeasible))) && qp.groups.contains(&Constraint::Circulation) {
            qp = qp.without(Constraint::Circulation);
            sol = qp.solve();
            circulation_dropped = true;
        }
        let mut relaxed_rows = 0;
        if matches!(sol, Ok((_, QpStatus::Infeasible))) {
            let (r, k) = qp.relaxed(&SAFETY_GROUPS, RELAXATION_WEIGHT);
            if k > 0 {
                qp = r;
                sol = qp.solve();
                relaxed_rows = k;
            }
        }
        let solve_s = t.elapsed().as_secs_f64();
        let n = st.q.len();
        if let (Some(r), Ok((x, status))) = (info.way_reference, &sol) {
            // the shorter sense held by a row: the other one, from the next step
            if let Some(w) = self.way.borrow().as_ref() {
                if status.accepted() && !w.flipped.get() && steering::turn_is_blocked(&self.cfg, &r, x[2]) {
                    w.turn_sense.set(Some(-r[2].signum()));
                    w.flipped.set(true);
                }
            }
        }
        let (qdot, status) = match sol {
            Ok((x, status)) if status.accepted() && x.iter().take(n).all(|v| v.is_finite()) => {
                (DVector::from_iterator(n, x.iter().take(n).cloned()), status)
            }
            Ok((_, status)) => (DVector::zeros(n), status),
            Err(_) => (DVector::zeros(n), QpStatus::SetupFailed),
        };
        ControlOutput {
            qdot,
            status,
            circulation_dropped,
            relaxed_rows,
            dropped_rows,
            solve_s,
            error: info.error,
            visibility: info.visibility,
            ee_distance: info.ee_distance,
            base_distance: info.base_distance,
            qp,
        }
    }
}

/// The rows that keep the robot safe, relaxed as a last resort ([`Qp::relaxed`]).
pub const SAFETY_GROUPS: [Constraint; 4] =
    [Constraint::EeObstacles, Constraint::BaseObstacles, Constraint::ForbiddenRegion, Constraint::JointLimits];

/// Weight of a relaxed row's slack, per m/s (or rad/s) and its square: the
/// task's terms are of order 0.1 at the velocity limits, so the solver gives
/// up task progress before it uses any slack it can avoid.
pub const RELAXATION_WEIGHT: f64 = 1e4;

/// Joints of the base (x, y, yaw), first in `qdot`.
pub const BASE_DOFS: usize = 3;

/// `[-grad; 0...]`: a VFI row over all joints, padded to the QP's size.
fn full_row(grad: &DVector<f64>, len: usize) -> Vec<f64> {
    let mut r: Vec<f64> = grad.iter().map(|g| -g).collect();
    r.resize(len, 0.0);
    r
}

/// `[-grad_base; 0...]`: a VFI row over the base's joints only.
fn base_row(grad: &DVector<f64>, len: usize) -> Vec<f64> {
    let mut r = vec![0.0; len];
    for k in 0..BASE_DOFS {
        r[k] = -grad[k];
    }
    r
}

/// What building the QP measured.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ControlInfo {
    /// Task error x~ = x - x_d: camera position (m), then optical axis l - d.
    pub error: DVector<f64>,
    /// Visibility distances less d_th (left, right, top, bottom), when the constraint is in.
    pub visibility: Option<[f64; 4]>,
    /// Smallest obstacle D~ of the end-effector and arm spheres (m).
    pub ee_distance: Option<f64>,
    /// Smallest obstacle D~ of the base spheres (m).
    pub base_distance: Option<f64>,
    /// A differential base's steering reference along a grid's way (x_dot,
    /// y_dot, yaw_dot), to tell a blocked turn on the spot.
    pub way_reference: Option<nalgebra::Vector3<f64>>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slack_weight_is_the_papers_law_unless_a_near_exponent_is_set() {
        let c = ControllerConfig { gamma_near: 0.0, ..ControllerConfig::default() };
        for e in [0.01, 0.3, 1.0, 5.9] {
            assert!((slack_weight(&c, e) - 2.0 * e.powf(1.2)).abs() < 1e-12);
        }
        let near = ControllerConfig { gamma_near: 2.0, ..c };
        // unchanged beyond a metre, continuous at it, faster below it
        assert!((slack_weight(&near, 5.9) - slack_weight(&c, 5.9)).abs() < 1e-12);
        assert!((slack_weight(&near, 1.0 - 1e-12) - slack_weight(&c, 1.0)).abs() < 1e-9);
        assert!((slack_weight(&near, 0.1) - 2.0 * 0.01).abs() < 1e-12);
        assert!(slack_weight(&near, 0.1) < slack_weight(&c, 0.1) / 3.0);
        let bad = ControllerConfig { gamma_near: -1.0, ..c };
        assert!(bad.validate().unwrap_err().to_string().contains("gamma_near"));
    }
}
