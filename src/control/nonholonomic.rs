//! A differential base moves along its own forward axis only: the row
//! `-sin(yaw) x_dot + cos(yaw) y_dot = 0` of the whole-body QP (the base's
//! joints are world x, y and yaw; at yaw 0 the base faces world +x). An
//! equality of the QP, not a filter on its answer: the arm and the yaw make
//! up for the missing direction in the same solve.

use super::qp::Qp;
use crate::robot::KinematicState;

/// The no-sideways-velocity row, for a differential base.
pub fn row(qp: &mut Qp, st: &KinematicState) {
    let yaw = st.q[2];
    let mut r = vec![0.0; qp.n()];
    r[0] = -yaw.sin();
    r[1] = yaw.cos();
    qp.push_eq(r);
}

/// The base's sideways velocity (m/s) for joint velocities `qdot` at yaw `yaw`.
pub fn sideways_velocity(yaw: f64, qdot: &[f64]) -> f64 {
    -yaw.sin() * qdot[0] + yaw.cos() * qdot[1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sideways_is_across_the_bases_heading() {
        use std::f64::consts::PI;
        assert!(sideways_velocity(PI / 2.0, &[0.0, 1.0]).abs() < 1e-12, "forwards at yaw 90 deg is +y");
        assert!((sideways_velocity(0.0, &[0.0, 1.0]) - 1.0).abs() < 1e-12);
        assert!((sideways_velocity(PI, &[0.0, 1.0]) + 1.0).abs() < 1e-12);
    }
}
