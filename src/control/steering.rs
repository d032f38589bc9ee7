//! A differential base's way to its view. The whole-body QP alone is a local
//! law: with no sideways velocity, a view beside the base is reached only
//! through the yaw and the camera's lever arm, and the head or arm that keeps
//! the optical axis runs into its joint limits while the base turns the wrong
//! way (measured: TIAGo's head camera stalled 1.14 m short of the view 20 deg
//! round the ring). So the base gets its own reference, a unicycle's parking
//! law towards the base pose that puts the camera at the view facing the
//! object's axis, the arm or head turning the rest (Astolfi's polar-coordinate law as in Siegwart, Nourbakhsh and
//! Scaramuzza, *Introduction to Autonomous Mobile Robots*, 2nd ed., sec.
//! 3.6.2.4: `v = k_rho rho`, `w = k_alpha alpha + k_beta beta`, reversing
//! when the goal lies behind), and the objective pulls the base's velocity
//! towards it; the camera task keeps the rest (height, optical axis, focus).

use nalgebra::Vector3;

use super::avoidance::path_round_cylinder;
use super::base_way::WayMap;
use super::qp::Qp;
use super::{ControllerConfig, Task};
use crate::geometry::{segment_point_distance, wrap_angle as wrap};

/// The law's gains: `k_rho > 0`, `k_beta < 0`, `k_alpha > k_rho` make it
/// converge (the book's example values).
pub const K_RHO: f64 = 3.0;
/// See [`K_RHO`].
pub const K_ALPHA: f64 = 8.0;
/// See [`K_RHO`].
pub const K_BETA: f64 = -1.5;

/// The heading's gain along a grid's way (1/s): its direction moves by a few
/// degrees from cell to cell, and at [`K_ALPHA`] the turn rate saturated at
/// 0.7 deg: it answered by turns of +-0.1 rad/s at every step (TIAGo wiggled
/// round the clutter, 1.5 mm/s sideways from its servos' lag). At this gain
/// it saturates beyond 11 deg.
pub const K_WAY: f64 = 0.5;

/// Closer than this (m) the base turns to its final heading and closes the
/// rest along its heading only.
const AT_GOAL_M: f64 = 0.005;

/// The way round the object keeps this much (m) outside the forbidden
/// circle of the base's spheres: following the arc, the base cuts inside
/// its way by up to 8 cm (the unicycle test).
pub const WAY_MARGIN_M: f64 = 0.1;

/// Within this distance (m) of its goal the base hands over to the camera task.
pub const HANDOVER_M: f64 = 0.03;
/// ... and within this heading error (rad).
pub const HANDOVER_RAD: f64 = 0.05;

/// The approach point is this far behind the goal along its heading (m).
pub const APPROACH_M: f64 = 0.5;

/// Within the approach distance and this much more (m), the polar law parks the base.
const APPROACH_SLACK_M: f64 = 0.05;

/// Where the camera is on the base with the arm at home: what the steering
/// parks the base for.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HomeCamera {
    /// The optical axis's azimuth from the base's heading (rad; 0 for an
    /// axis straight up or down).
    pub look_yaw: f64,
    /// The optical axis's elevation (rad, up positive).
    pub look_pitch: f64,
    /// The camera's position in the base's frame, horizontally (m: ahead, left).
    pub offset: [f64; 2],
    /// The point in the base's frame (m) the camera swings round when the
    /// arm turns its look's azimuth (a head's pan axis; the camera itself
    /// for an arm that turns it in place).
    pub pivot: [f64; 2],
    /// The camera's position from the point it swings round when the arm
    /// pitches its look (a head's tilt axis), in the base's vertical plane
    /// (m: ahead, up).
    pub pitch_lever: [f64; 2],
}

impl HomeCamera {
    /// The camera's offset on the base with its look turned `turn` (rad)
    /// and pitched up `pitch` (rad) from home by the arm: swung round the
    /// pivot, then moved along the turned look by the pitch's swing.
    pub fn offset_turned(&self, turn: f64, pitch: f64) -> [f64; 2] {
        let ([ox, oy], [px, py]) = (self.offset, self.pivot);
        let (c, s) = (turn.cos(), turn.sin());
        let (dx, dy) = (ox - px, oy - py);
        // pitching up turns the lever about the base's left axis by -pitch
        let [ax, az] = self.pitch_lever;
        let ahead = ax * pitch.cos() - az * pitch.sin() - ax;
        [px + c * dx - s * dy + ahead * c, py + s * dx + c * dy + ahead * s]
    }
}

/// The base pose (x, y, yaw) that puts the camera at `task`'s position: the
/// base faces the object's axis from there (the camera's home azimuth
/// allowed for), and the arm or head turns the rest of the view's direction
/// (a view 30 deg to the side turned by the base would swing a held second
/// arm into the forbidden cylinder). The camera's offset on the base is its
/// home offset swung round the pivot by that turn.
/// A target on the axis keeps the view's azimuth, a vertical one the base's heading.
pub fn base_goal(q: &[f64], task: &Task, home: &HomeCamera) -> [f64; 3] {
    let (t, d) = (task.position, task.direction);
    let azimuth = (d.x.hypot(d.y) > 1e-6).then(|| d.y.atan2(d.x));
    let heading = if t.x.hypot(t.y) > 1e-6 {
        wrap((-t.y).atan2(-t.x) - home.look_yaw)
    } else {
        azimuth.map_or(q[2], |a| wrap(a - home.look_yaw))
    };
    // the look's turn from home that the arm makes at the goal
    let turn = azimuth.map_or(0.0, |a| wrap(a - heading - home.look_yaw));
    let [lx, ly] = home.offset_turned(turn, d.z.clamp(-1.0, 1.0).asin() - home.look_pitch);
    let (cg, sg) = (heading.cos(), heading.sin());
    [t.x - (cg * lx - sg * ly), t.y - (sg * lx + cg * ly), heading]
}

/// The point [`APPROACH_M`] behind `goal` (x, y, yaw) along its heading,
/// where the parking law takes over.
pub fn approach_point(goal: [f64; 3]) -> [f64; 2] {
    approach_at(goal, APPROACH_M)
}

/// The point `distance` (m) behind `goal` along its heading.
pub fn approach_at(goal: [f64; 3], distance: f64) -> [f64; 2] {
    [goal[0] - distance * goal[2].cos(), goal[1] - distance * goal[2].sin()]
}

/// The base's reference velocity (x_dot, y_dot, yaw_dot, world frame) towards
/// `goal` (x, y, yaw). Far from it (farther than the `approach` point and a
/// little, or where the straight line crosses a circle of `radius` about the
/// object's axis), the base drives to the approach point ([`approach_point`],
/// or one a grid's way found free), along `way` where one is given (round the
/// obstacles, [`super::base_way`]) and else the shortest way round that
/// circle, turning on the spot when the way is more than 45 deg off its
/// heading; there it turns to the goal's heading, and from within reach the
/// polar law parks it (speed and turn scaled together to the velocity limit:
/// the law's path keeps its shape, which converges; reversing when the goal
/// is behind). A turn on the spot takes the shorter sense, or `turn_sense`
/// (+1 counterclockwise, -1 clockwise) where the controller holds one (the
/// shorter was blocked: [`turn_is_blocked`]).
pub fn reference(
    c: &ControllerConfig,
    q: &[f64],
    goal: [f64; 3],
    approach: [f64; 2],
    radius: f64,
    way: Option<&WayMap>,
    turn_sense: Option<f64>,
) -> Vector3<f64> {
    let (x, y, yaw) = (q[0], q[1], q[2]);
    let lim = c.base_velocity_limit;
    let straight = (goal[0] - x).hypot(goal[1] - y);
    // the law parks from the approach distance whatever the approach point (a
    // nearer one, where an obstacle stands behind the view, only shortens
    // the way there: a base between it and the law's reach stalled 0.3 m short)
    let park_within = (goal[0] - approach[0]).hypot(goal[1] - approach[1]).max(APPROACH_M) + APPROACH_SLACK_M;
    // the straight line to a goal inside the circle may enter it, no deeper
    // than the goal and a little (with none, a base parked a hair nearer the
    // axis than its goal left the law every other step: the yaw chattered
    // +-0.1 rad/s and the camera stalled 1.7 cm short)
    let clear = segment_point_distance([x, y], [goal[0], goal[1]], [0.0, 0.0])
        >= radius.min(goal[0].hypot(goal[1])) - APPROACH_SLACK_M;
    let (v, w) = if clear && straight <= park_within {
        let (v, w) = park(x, y, yaw, goal);
        let scale = [v.abs() / lim, w.abs() / lim].into_iter().fold(1.0, f64::max);
        (v / scale, w / scale)
    } else {
        let (len, way, gain) = match way.and_then(|m| m.way([x, y])) {
            Some((len, w)) => (len, w, K_WAY),
            None => {
                let (len, mut way) = path_round_cylinder([x, y], approach, radius);
                let r = x.hypot(y);
                if r < radius && r > 0.0 && len > radius - r {
                    // inside the way's circle: out onto it as well as along it
                    let out = ((radius - r) / WAY_MARGIN_M).min(1.0);
                    let (wx, wy) = (way[0] + out * x / r, way[1] + out * y / r);
                    let n = wx.hypot(wy).max(1e-12);
                    way = [wx / n, wy / n];
                }
                (len, way, K_ALPHA)
            }
        };
        if len < AT_GOAL_M {
            (0.0, K_ALPHA * wrap(goal[2] - yaw))
        } else {
            let mut alpha = wrap(way[1].atan2(way[0]) - yaw);
            let on_the_spot = alpha.abs() > std::f64::consts::FRAC_PI_4;
            let v = if on_the_spot { 0.0 } else { (K_RHO * len).min(lim) * alpha.cos() };
            if let Some(sense) = turn_sense.filter(|s| on_the_spot && s * alpha < 0.0) {
                alpha += sense * std::f64::consts::TAU;
            }
            (v, gain * alpha)
        }
    };
    let w = w.clamp(-lim, lim);
    Vector3::new(v * yaw.cos(), v * yaw.sin(), w)
}

/// True when the steering asks a turn on the spot (`reference`: no forward
/// speed, a turn of at least half the velocity limit) and the QP's answer
/// `yaw_rate` turns less than a quarter of it that way: a row holds the turn
/// (TIAGo parked with an elbow on the forbidden cylinder, which the shorter
/// sense swings inwards: 0.01 of the 0.1 rad/s asked).
pub fn turn_is_blocked(c: &ControllerConfig, reference: &Vector3<f64>, yaw_rate: f64) -> bool {
    let w = reference[2];
    reference.xy().norm() < 1e-12 && w.abs() >= 0.5 * c.base_velocity_limit && yaw_rate * w < 0.25 * w * w
}

/// The polar law towards `goal` (forward speed, turn rate), unscaled.
fn park(x: f64, y: f64, yaw: f64, goal: [f64; 3]) -> (f64, f64) {
    let (dx, dy) = (goal[0] - x, goal[1] - y);
    let rho = dx.hypot(dy);
    if rho < AT_GOAL_M {
        // at the goal the bearing means nothing: turn to the final heading,
        // closing what is left along the heading
        return (K_RHO * (dx * yaw.cos() + dy * yaw.sin()), K_ALPHA * wrap(goal[2] - yaw));
    }
    let bearing = dy.atan2(dx);
    let mut alpha = wrap(bearing - yaw);
    let mut beta = wrap(goal[2] - bearing);
    let mut v = K_RHO * rho;
    if alpha.abs() > std::f64::consts::FRAC_PI_2 {
        // the goal is behind: reverse
        alpha = wrap(alpha + std::f64::consts::PI);
        beta = wrap(beta + std::f64::consts::PI);
        v = -v;
    }
    (v, K_ALPHA * alpha + K_BETA * beta)
}

/// How much of the steering's weight holds with the base at `q` (x, y, yaw)
/// near its `goal`: all of it farther than [`HANDOVER_M`] or
/// [`HANDOVER_RAD`] from the goal, fading as the square within: the goal is
/// the arm-at-home estimate of the pose that puts the camera at the view
/// (a tilted head moves the camera by millimetres), so the camera task has
/// the last centimetres, where the yaw's lever and the arm do what the base
/// cannot.
pub fn handover(q: &[f64], goal: [f64; 3]) -> f64 {
    let rho = (goal[0] - q[0]).hypot(goal[1] - q[1]);
    let s = (rho / HANDOVER_M).max(wrap(goal[2] - q[2]).abs() / HANDOVER_RAD);
    s.min(1.0).powi(2)
}

/// Adds `steering_weight handover ||qdot_base - r||^2` to the objective.
pub fn objective(qp: &mut Qp, c: &ControllerConfig, r: &Vector3<f64>, handover: f64) {
    let w = c.steering_weight * handover;
    if w <= 0.0 {
        return;
    }
    for k in 0..3 {
        qp.p[(k, k)] += 2.0 * w;
        qp.q[k] -= 2.0 * w * r[k];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrates the law alone as a unicycle (no QP) from `start` to `goal`.
    fn park(start: [f64; 3], goal: [f64; 3], radius: f64) -> ([f64; 3], f64) {
        let c = ControllerConfig::default();
        let mut q = start;
        let mut worst_sideways: f64 = 0.0;
        for _ in 0..100_000 {
            let r = reference(&c, &q, goal, approach_point(goal), radius, None, None);
            worst_sideways = worst_sideways.max((-q[2].sin() * r[0] + q[2].cos() * r[1]).abs());
            let dt = 0.01;
            q = [q[0] + r[0] * dt, q[1] + r[1] * dt, q[2] + r[2] * dt];
        }
        (q, worst_sideways)
    }

    #[test]
    fn the_law_parks_a_unicycle_sideways_behind_and_round_the_cylinder() {
        use std::f64::consts::PI;
        for (start, goal, radius) in [
            ([3.5, 0.0, PI], [3.3, 1.2, PI + 0.35], 0.0), // beside
            ([3.5, 0.0, PI], [4.5, 0.1, PI], 0.0),        // behind: reverses
            ([3.5, 0.0, PI], [-3.4, 0.2, 0.0], 3.05),     // across the object
        ] {
            let (q, sideways) = park(start, goal, radius);
            let e = (q[0] - goal[0]).hypot(q[1] - goal[1]);
            assert!(e < 5e-3 && wrap(q[2] - goal[2]).abs() < 1e-3, "{start:?} -> {goal:?}: ended at {q:?}");
            assert!(sideways < 1e-12, "the reference has no sideways part: {sideways}");
        }
    }

    #[test]
    fn a_held_turn_sense_turns_the_long_way_and_a_held_turn_is_told() {
        let c = ControllerConfig::default();
        // facing away from the way round the cylinder: a turn on the spot
        let (q, goal) = ([3.5, 0.0, 0.0], [-3.4, 0.2, 0.0]);
        let short = reference(&c, &q, goal, approach_point(goal), 3.05, None, None);
        assert!(short.xy().norm() == 0.0 && short[2].abs() == c.base_velocity_limit, "{short:?}");
        let sense = -short[2].signum();
        let long = reference(&c, &q, goal, approach_point(goal), 3.05, None, Some(sense));
        assert_eq!(long[2], sense * c.base_velocity_limit, "the other sense, at the limit");
        // a sense that is already the shorter changes nothing
        assert_eq!(reference(&c, &q, goal, approach_point(goal), 3.05, None, Some(-sense)), short);
        // held: a tenth of the turn asked, or the other way; not held: most of it
        assert!(turn_is_blocked(&c, &short, 0.1 * short[2]));
        assert!(turn_is_blocked(&c, &short, -0.5 * short[2]));
        assert!(!turn_is_blocked(&c, &short, 0.9 * short[2]));
        // driving is not a turn on the spot
        let driving = Vector3::new(0.05, 0.0, short[2]);
        assert!(!turn_is_blocked(&c, &driving, 0.0));
    }

    #[test]
    fn a_base_parked_a_hair_nearer_the_axis_than_its_goal_turns_to_its_heading() {
        // the goal inside the way's circle (a view's parking pose), the base
        // 0.1 mm nearer the axis and 0.18 rad off the heading: the law turns it
        // (it left the law every other step and chattered +-0.1 rad/s)
        let goal = [0.0, 3.195, -std::f64::consts::FRAC_PI_2];
        let (q, _) = park([0.0004, 3.1949, goal[2] - 0.18], goal, 3.24);
        let e = (q[0] - goal[0]).hypot(q[1] - goal[1]);
        assert!(e < 5e-3 && wrap(q[2] - goal[2]).abs() < 1e-3, "ended at {q:?}");
    }

    #[test]
    fn the_way_round_the_cylinder_never_enters_it() {
        let c = ControllerConfig::default();
        let mut q = [3.5, 0.0, std::f64::consts::PI];
        let goal = [-3.4, 0.2, 0.0];
        let mut closest = f64::INFINITY;
        for _ in 0..60_000 {
            let r = reference(&c, &q, goal, approach_point(goal), 3.05, None, None);
            q = [q[0] + r[0] * 0.01, q[1] + r[1] * 0.01, q[2] + r[2] * 0.01];
            closest = closest.min(q[0].hypot(q[1]));
        }
        assert!(closest > 3.05 - WAY_MARGIN_M, "came within {closest} m of the axis");
    }
}
