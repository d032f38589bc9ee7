//! Collision avoidance rows of the QP: vector-field inequalities (VFIs) with
//! the smooth-min distance to the obstacles for the end-effector and base
//! spheres, the forbidden vertical cylinder around the object, and the base's
//! circulation constraint (Goncalves et al.).

use nalgebra::{DVector, Point3, Vector3};

use crate::geometry::{line_distance, obstacles_distance, smin, Distance, Solid};
use crate::robot::Sphere;

/// A distance in configuration space: value and gradient over the joints it
/// depends on (all n for the end effector, the 3 base joints for base spheres).
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigDistance {
    /// The distance (m).
    pub value: f64,
    /// Its gradient over the joints (n, or 3 for a base sphere).
    pub gradient: DVector<f64>,
}

fn to_config(d: &Distance, sphere: &Sphere) -> ConfigDistance {
    // dD/dq = J^T dD/dp
    ConfigDistance { value: d.value, gradient: sphere.jacobian.transpose() * d.gradient }
}

/// `D~` of a sphere to the obstacles (smooth min less `delta`), in configuration space.
pub fn obstacle_distance(
    sphere: &Sphere,
    solids: &[Solid],
    h: f64,
    delta: f64,
    influence: f64,
) -> Option<ConfigDistance> {
    obstacles_distance(solids, &sphere.center, sphere.radius, h, delta, influence).map(|d| to_config(&d, sphere))
}

/// Distance of a sphere to the outside of the forbidden vertical cylinder of
/// radius `radius` about the z axis (positive outside).
pub fn forbidden_distance(sphere: &Sphere, radius: f64) -> ConfigDistance {
    let mut d = line_distance(&sphere.center, &Point3::origin(), &Vector3::z());
    d.value -= radius + sphere.radius;
    to_config(&d, sphere)
}

/// Combines several base distances (one per base sphere, or obstacles and
/// the forbidden cylinder) into one smooth minimum, for the circulation.
pub fn combine(ds: &[ConfigDistance], h: f64) -> Option<ConfigDistance> {
    if ds.is_empty() {
        return None;
    }
    let values: Vec<f64> = ds.iter().map(|d| d.value).collect();
    let (value, w) = smin(&values, h);
    let mut gradient = DVector::zeros(ds[0].gradient.len());
    for (d, wi) in ds.iter().zip(&w) {
        gradient += &d.gradient * *wi;
    }
    Some(ConfigDistance { value, gradient })
}

/// The circulation row for the base: `-T^T qdot_base <= -beta(D_b)` with
/// `T = Omega grad D_b / ||Omega grad D_b||`, `beta = b (1 - D_b / D_0)`.
/// Returns (row over the 3 base joints, bound), or None where the tangent is undefined.
///
/// `sense` (+1 or -1, see [`sense_towards`]) multiplies `T`: +1 is `Omega`'s
/// fixed sense as in the paper, -1 the other way round.
pub fn circulation_row(d: &ConfigDistance, b: f64, d0: f64, sense: f64) -> Option<([f64; 3], f64)> {
    let g = &d.gradient;
    // Omega = [[0, 1, 0], [-1, 0, 0], [0, 0, 0]]
    let t = [g[1], -g[0], 0.0];
    let norm = (t[0] * t[0] + t[1] * t[1]).sqrt();
    if norm < 1e-9 {
        return None;
    }
    let t = [sense * t[0] / norm, sense * t[1] / norm, 0.0];
    let beta = b * (1.0 - d.value / d0);
    Some(([-t[0], -t[1], -t[2]], -beta))
}

/// The circulation sense (+1: the paper's Omega, -1: the other way) whose
/// tangent heads towards `v` (the camera-to-target vector in the plane).
pub fn sense_towards(d: &ConfigDistance, v: [f64; 2]) -> f64 {
    let g = &d.gradient;
    if g[1] * v[0] - g[0] * v[1] < 0.0 {
        -1.0
    } else {
        1.0
    }
}
