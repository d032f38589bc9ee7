//! The visibility constraint (Dursun et al. 2023): signed distances from the
//! focus point to the four side planes of the real camera's frustum, less
//! the threshold `d_th`, their Jacobian, and the soft rows they make.

use nalgebra::{DMatrix, Point3};

use super::qp::Qp;
use super::{Constraint, ControllerConfig};
use crate::geometry::frustum_normals;
use crate::robot::KinematicState;

/// `d~_v` (4: left, right, top, bottom) and `J_v = d d~_v / dq` (4 x n).
/// A focus point is inside the FoV with margin `d_th` when all are >= 0.
pub fn visibility_distances(
    st: &KinematicState,
    focus: &Point3<f64>,
    hfov: f64,
    vfov: f64,
    d_th: f64,
) -> ([f64; 4], DMatrix<f64>) {
    let r = st.camera.rotation.to_rotation_matrix();
    let rel = focus - st.camera.position;
    let mut d = [0.0; 4];
    let mut jv = DMatrix::zeros(4, st.q.len());
    for (k, nc) in frustum_normals(hfov, vfov).iter().enumerate() {
        let n = r * nc;
        d[k] = n.dot(&rel) - d_th;
        // d/dt (n . (f - p)) = (w x n) . (f - p) - n . p_dot = w . (n x rel) - n . p_dot
        let a = n.cross(&rel);
        for j in 0..st.q.len() {
            let w = st.jr.column(j);
            let v = st.jp.column(j);
            jv[(k, j)] = a.x * w[0] + a.y * w[1] + a.z * w[2] - (n.x * v[0] + n.y * v[1] + n.z * v[2]);
        }
    }
    (d, jv)
}

/// Which joints the visibility rows act through.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VisibilityJoints {
    /// Every joint, the base's included (the paper's whole-body rows).
    WholeBody,
    /// The arm's (or head's) joints only: a differential base's heading is
    /// its way's ([`super::steering`]), and rows that turn the base towards
    /// a focus point beyond the head's reach held it in place (TIAGo: the
    /// pan's 75 deg short of a point beside a base driving round the
    /// object, 23 of 40 segments converged; with the arm's rows, 40).
    ArmOnly,
}

/// The soft visibility rows (group `visibility`) into `qp`, whose last four
/// variables are their slacks kappa: `-J_v qdot - kappa <= lambda_v d~_v`
/// and `kappa >= 0` per side plane, over `joints`. Returns `d~_v`.
pub fn rows(
    qp: &mut Qp,
    c: &ControllerConfig,
    st: &KinematicState,
    focus: &Point3<f64>,
    hfov: f64,
    vfov: f64,
    joints: VisibilityJoints,
) -> [f64; 4] {
    let n = st.q.len();
    let (d, jv) = visibility_distances(st, focus, hfov, vfov, c.d_th_m);
    // the base's joints are the state's first three (x, y, yaw)
    let first = match joints {
        VisibilityJoints::WholeBody => 0,
        VisibilityJoints::ArmOnly => 3.min(n),
    };
    for k in 0..4 {
        let mut r = vec![0.0; qp.n()];
        for a in first..n {
            r[a] = -jv[(k, a)];
        }
        r[n + k] = -1.0;
        qp.push(r, c.lambda_v * d[k], Constraint::Visibility);
        let mut s = vec![0.0; qp.n()];
        s[n + k] = -1.0;
        qp.push(s, 0.0, Constraint::Visibility);
    }
    d
}
