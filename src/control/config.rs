//! The controller's settings: which constraint groups are in the QP and
//! every gain, limit and distance, validated before a [`super::Controller`]
//! is made of them.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::geometry::SminCount;

/// A group of the QP's inequality rows, switchable as a whole.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Constraint {
    /// The camera's sphere away from obstacles (VFI, paper Eq. 10).
    EeObstacles,
    /// The base's spheres away from obstacles.
    BaseObstacles,
    /// Base and camera outside the cylinder around the object.
    ForbiddenRegion,
    /// Circulation around obstacles (paper Eq. 12).
    Circulation,
    /// Joint velocity limits, base and arm.
    VelocityLimits,
    /// Arm joint position limits (as velocity bounds, gain lambda_phi).
    JointLimits,
    /// The focus point inside the camera's FoV planes (soft, with slacks).
    Visibility,
}

impl Constraint {
    /// Every group, in the order the QP adds them.
    pub const ALL: [Constraint; 7] = [
        Constraint::EeObstacles,
        Constraint::BaseObstacles,
        Constraint::ForbiddenRegion,
        Constraint::Circulation,
        Constraint::VelocityLimits,
        Constraint::JointLimits,
        Constraint::Visibility,
    ];

    /// The group's name in settings and on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Constraint::EeObstacles => "ee_obstacles",
            Constraint::BaseObstacles => "base_obstacles",
            Constraint::ForbiddenRegion => "forbidden_region",
            Constraint::Circulation => "circulation",
            Constraint::VelocityLimits => "velocity_limits",
            Constraint::JointLimits => "joint_limits",
            Constraint::Visibility => "visibility",
        }
    }

    /// The group of a name (an input error listing the valid ones otherwise).
    pub fn parse(s: &str) -> Result<Self> {
        Constraint::ALL.into_iter().find(|c| c.name() == s).ok_or_else(|| {
            let names: Vec<&str> = Constraint::ALL.iter().map(|c| c.name()).collect();
            Error::Input(format!("unknown constraint group '{s}': expected one of {}", names.join(", ")))
        })
    }
}

/// Which constraint groups are in the QP.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConstraintSet {
    /// The camera's (and the arm's) spheres away from obstacles.
    pub ee_obstacles: bool,
    /// The base's spheres away from obstacles.
    pub base_obstacles: bool,
    /// Every sphere outside the forbidden cylinder around the object.
    pub forbidden_region: bool,
    /// The base circulates around what is near it (a robot default unless set).
    pub circulation: bool,
    /// Joint velocity limits.
    pub velocity_limits: bool,
    /// Arm joint position limits.
    pub joint_limits: bool,
    /// The focus point in the FoV (soft); only for methods that keep it in view.
    pub visibility: bool,
}

impl ConstraintSet {
    /// The switch of group `c`.
    pub fn flag(&mut self, c: Constraint) -> &mut bool {
        match c {
            Constraint::EeObstacles => &mut self.ee_obstacles,
            Constraint::BaseObstacles => &mut self.base_obstacles,
            Constraint::ForbiddenRegion => &mut self.forbidden_region,
            Constraint::Circulation => &mut self.circulation,
            Constraint::VelocityLimits => &mut self.velocity_limits,
            Constraint::JointLimits => &mut self.joint_limits,
            Constraint::Visibility => &mut self.visibility,
        }
    }
}

impl Default for ConstraintSet {
    fn default() -> Self {
        Self {
            ee_obstacles: true,
            base_obstacles: true,
            forbidden_region: true,
            circulation: true,
            velocity_limits: true,
            joint_limits: true,
            visibility: true,
        }
    }
}

/// Controller parameters: the paper's Table I, and ours (marked) where the
/// paper's law as written failed; the measurement behind each of ours is in
/// docs/controller.md, "The settings and why".
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerConfig {
    /// Task gain lambda: the reference velocity is -lambda x~ (1/s).
    pub lambda: f64,
    /// Damping weight lambda_q of ||qdot||^2 in the objective.
    pub lambda_q: f64,
    /// Weight w of the arm's posture term w ||qdot_arm + lambda (q_arm - q_home)||^2,
    /// faded out as (||p~|| / 1 m)^2 within a metre of the target. Ours; 0: off.
    pub posture_weight: f64,
    /// Cap of the reference's camera speed (m/s), divided by (||p~|| / 1 m)^3
    /// within a metre of the target. Ours; 0: not capped (the paper's law).
    pub task_speed_limit_m_s: f64,
    /// Cap of the reference's optical-axis turn rate (rad/s), opened alike. Ours; 0: not capped.
    pub task_turn_limit_rad_s: f64,
    /// Largest step (deg) towards the target direction the optical axis is
    /// steered at a time. Ours; 180: the paper's error.
    pub direction_step_deg: f64,
    /// Factor alpha of the slacks' weight lambda_kappa = alpha ||p~||^gamma.
    pub alpha: f64,
    /// Exponent gamma of lambda_kappa = alpha ||p~||^gamma.
    pub gamma: f64,
    /// Exponent of lambda_kappa within `near_distance_m` of the target
    /// (continuous there; [`super::slack_weight`]). Ours; 0: gamma everywhere.
    pub gamma_near: f64,
    /// Where `gamma_near` takes over (m).
    pub near_distance_m: f64,
    /// Visibility threshold d_th (m): how far inside each side plane of the FoV
    /// the focus point is (softly) kept.
    pub d_th_m: f64,
    /// Visibility gain lambda_v (1/s).
    pub lambda_v: f64,
    /// VFI gain lambda_e of the end effector's and arm's spheres (obstacles, forbidden cylinder; 1/s).
    pub lambda_e: f64,
    /// VFI gain lambda_d of the base spheres (obstacles, forbidden cylinder; 1/s).
    pub lambda_d: f64,
    /// Joint-limit gain lambda_phi (1/s).
    pub lambda_phi: f64,
    /// Smoothing parameter h of smin / smax (m).
    pub h_m: f64,
    /// Offset delta (m) the smooth-min distance is lowered by (smin >= min).
    pub delta_m: f64,
    /// Distance (m) beyond which no obstacle enters a sphere's VFI.
    pub influence_distance_m: f64,
    /// Obstacles the smooth minimum's mean counts: `nearby` (within the
    /// influence distance, continuously) or `scene` (the paper's fixed N_o).
    pub smin_count: SminCount,
    /// Circulation speed factor b (m/s): the base's speed along the tangent is
    /// at least beta = b (1 - D_b / D_0).
    pub circulation_b: f64,
    /// Circulation activation distance D_0 (m).
    pub circulation_d0_m: f64,
    /// The circulation goes round the forbidden cylinder too. Ours.
    pub circulate_forbidden: bool,
    /// Circulate in the sense that heads for the target instead of the
    /// paper's fixed sense. Ours.
    pub circulation_toward_target: bool,
    /// The circulation's push fades out near the target as the posture term
    /// does. Ours; false: the paper's beta everywhere.
    pub circulation_fades_near_target: bool,
    /// Cosine (0..1) below which a held circulation sense is given up for the
    /// one towards the target while the base stays within D_0. Ours; 0:
    /// chosen afresh at every step.
    pub circulation_sense_hold: f64,
    /// The reference's position error is the shortest way round the
    /// forbidden cylinder ([`super::avoidance::path_round_cylinder`]). Ours; false:
    /// the paper's straight error.
    pub task_path_round_cylinder: bool,
    /// Radius of the forbidden vertical cylinder round the object's axis (m).
    pub forbidden_radius_m: f64,
    /// Velocity limit of each base joint: x and y (m/s), yaw (rad/s).
    pub base_velocity_limit: f64,
    /// Weight of a differential base's steering term, its velocity pulled
    /// towards a parking law's ([`super::steering`]); 0: none. Other bases
    /// have no such term. Large: the base follows the law and the camera
    /// task has the arm (at 10 and 100 the task held the camera near the view
    /// while the base had yet to turn, and TIAGo stalled 0.1-3.9 m short).
    pub steering_weight: f64,
    /// Velocity limit of each arm joint (rad/s).
    pub arm_velocity_limit: f64,
    /// Which constraint groups are in the QP.
    pub constraints: ConstraintSet,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        Self {
            lambda: 5.0,
            lambda_q: 0.01,
            posture_weight: 0.05,
            task_speed_limit_m_s: 0.2,
            task_turn_limit_rad_s: 0.2,
            direction_step_deg: 90.0,
            alpha: 2.0,
            gamma: 1.2,
            gamma_near: 2.0,
            near_distance_m: 1.0,
            d_th_m: 0.75,
            lambda_v: 5.0,
            lambda_e: 1.0,
            lambda_d: 1.0,
            lambda_phi: 1.0,
            h_m: 0.03,
            delta_m: 0.05,
            influence_distance_m: 1.0,
            smin_count: SminCount::Nearby,
            circulation_b: 0.044,
            circulation_d0_m: 0.14,
            circulate_forbidden: true,
            circulation_toward_target: true,
            circulation_fades_near_target: true,
            circulation_sense_hold: 0.2,
            task_path_round_cylinder: true,
            forbidden_radius_m: 2.75,
            base_velocity_limit: 0.1,
            steering_weight: 1000.0,
            arm_velocity_limit: 0.1,
            constraints: ConstraintSet::default(),
        }
    }
}

impl ControllerConfig {
    /// Checks that gains, limits and distances are finite and in range; an input error
    /// naming the key otherwise.
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("controller.lambda", self.lambda),
            ("controller.lambda_q", self.lambda_q),
            ("controller.alpha", self.alpha),
            ("controller.gamma", self.gamma),
            ("controller.near_distance_m", self.near_distance_m),
            ("controller.lambda_v", self.lambda_v),
            ("controller.lambda_e", self.lambda_e),
            ("controller.lambda_d", self.lambda_d),
            ("controller.lambda_phi", self.lambda_phi),
            ("controller.h_m", self.h_m),
            ("controller.influence_distance_m", self.influence_distance_m),
            ("controller.circulation_d0_m", self.circulation_d0_m),
            ("controller.base_velocity_limit", self.base_velocity_limit),
            ("controller.arm_velocity_limit", self.arm_velocity_limit),
        ];
        for (k, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::Input(format!("{k} = {v}: expected a positive number")));
            }
        }
        if !(self.direction_step_deg > 0.0 && self.direction_step_deg <= 180.0) {
            return Err(Error::Input(format!(
                "controller.direction_step_deg = {}: expected 0 < angle <= 180",
                self.direction_step_deg
            )));
        }
        for (k, v) in [
            ("controller.gamma_near", self.gamma_near),
            ("controller.d_th_m", self.d_th_m),
            ("controller.delta_m", self.delta_m),
            ("controller.circulation_b", self.circulation_b),
            ("controller.posture_weight", self.posture_weight),
            ("controller.task_speed_limit_m_s", self.task_speed_limit_m_s),
            ("controller.task_turn_limit_rad_s", self.task_turn_limit_rad_s),
            ("controller.forbidden_radius_m", self.forbidden_radius_m),
            ("controller.steering_weight", self.steering_weight),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::Input(format!("{k} = {v}: expected a number >= 0")));
            }
        }
        let hold = self.circulation_sense_hold;
        if !(0.0..=1.0).contains(&hold) {
            return Err(Error::Input(format!("controller.circulation_sense_hold = {hold}: expected a number in 0..1")));
        }
        Ok(())
    }
}
