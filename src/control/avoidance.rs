//! Collision avoidance rows of the QP: vector-field inequalities (VFIs) with
//! the smooth-min distance to the obstacles for the end-effector and base
//! spheres, the forbidden vertical cylinder around the object, and the base's
//! circulation constraint (Goncalves et al.).

use nalgebra::{DVector, Point3, Vector3};

use crate::geometry::{
    line_distance, obstacles_distance, segment_point_distance, smin_nearby, Distance, SminCount, Solid,
};
use crate::robot::Sphere;

/// A distance in configuration space: value and gradient over the joints it
/// depends on (all n for the end effector, the 3 base joints for base spheres).
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigDistance {
    /// The distance (m).
    pub value: f64,
    /// Its gradient over the joints (n, or 3 for a base sphere).
    pub gradient: DVector<f64>,
    /// The planar size of the gradients combined into this one: the sum of
    /// their weighted norms over the first two joints (base x, y); the
    /// gradient's own planar norm when nothing was combined. Where the
    /// gradient's planar norm is a small fraction of this, the gradients
    /// cancel and its direction means nothing.
    pub planar_scale: f64,
}

impl ConfigDistance {
    /// A distance and its gradient, nothing combined.
    pub fn new(value: f64, gradient: DVector<f64>) -> Self {
        let planar_scale = planar_norm(&gradient);
        Self { value, gradient, planar_scale }
    }
}

fn planar_norm(g: &DVector<f64>) -> f64 {
    g[0].hypot(g[1])
}

fn to_config(d: &Distance, sphere: &Sphere) -> ConfigDistance {
    // dD/dq = J^T dD/dp
    ConfigDistance::new(d.value, sphere.jacobian.transpose() * d.gradient)
}

/// `D~` of a sphere to the obstacles (smooth min less `delta`, its mean over
/// `count` obstacles), in configuration space.
pub fn obstacle_distance(
    sphere: &Sphere,
    solids: &[Solid],
    h: f64,
    delta: f64,
    influence: f64,
    count: SminCount,
) -> Option<ConfigDistance> {
    obstacles_distance(solids, &sphere.center, sphere.radius, h, delta, influence, count).map(|d| to_config(&d, sphere))
}

/// Distance of a sphere to the outside of the forbidden vertical cylinder of
/// radius `radius` about the z axis (positive outside).
pub fn forbidden_distance(sphere: &Sphere, radius: f64) -> ConfigDistance {
    let mut d = line_distance(&sphere.center, &Point3::origin(), &Vector3::z());
    d.value -= radius + sphere.radius;
    to_config(&d, sphere)
}

/// Combines several base distances (one per base sphere, or obstacles and
/// the forbidden cylinder) into one smooth minimum, for the circulation; its
/// mean counts each distance continuously up to `influence`
/// ([`crate::geometry::smin_nearby`]), so that a sphere whose obstacle comes
/// into range does not make the combined distance jump.
pub fn combine(ds: &[ConfigDistance], h: f64, influence: f64) -> Option<ConfigDistance> {
    if ds.is_empty() {
        return None;
    }
    let values: Vec<f64> = ds.iter().map(|d| d.value).collect();
    let (value, w) = smin_nearby(&values, h, influence);
    let mut gradient = DVector::zeros(ds[0].gradient.len());
    let mut planar_scale = 0.0;
    for (d, wi) in ds.iter().zip(&w) {
        gradient += &d.gradient * *wi;
        planar_scale += wi.abs() * d.planar_scale;
    }
    Some(ConfigDistance { value, gradient, planar_scale })
}

/// Below this fraction of its [`ConfigDistance::planar_scale`], a combined
/// gradient's planar part is taken to cancel: its tangent would point
/// anywhere (two equal obstacles either side of the base).
pub const TANGENT_RELATIVE_THRESHOLD: f64 = 1e-3;

/// The circulation row for the base: `-T^T qdot_base <= -beta(D_b)` with
/// `T = Omega grad D_b / ||Omega grad D_b||`, `beta = b (1 - D_b / D_0)`.
/// Returns (row over the 3 base joints, bound), or None where the tangent is
/// undefined: the planar gradient vanishes, or is below
/// [`TANGENT_RELATIVE_THRESHOLD`] of the gradients it combines.
///
/// `sense` (+1 or -1, see [`sense_towards`]) multiplies `T`: +1 is `Omega`'s
/// fixed sense as in the paper, -1 the other way round. `fade` (0..1)
/// multiplies beta where it is positive (within D_0: the push along T) and
/// leaves it where it is negative: beyond D_0 the paper's row caps the speed
/// against T at `b (D_b / D_0 - 1)`, and a faded cap would hold the base
/// still near the target.
pub fn circulation_row(d: &ConfigDistance, b: f64, d0: f64, sense: f64, fade: f64) -> Option<([f64; 3], f64)> {
    let g = &d.gradient;
    // Omega = [[0, 1, 0], [-1, 0, 0], [0, 0, 0]]
    let t = [g[1], -g[0], 0.0];
    let norm = (t[0] * t[0] + t[1] * t[1]).sqrt();
    if !(norm > 1e-12 && norm >= TANGENT_RELATIVE_THRESHOLD * d.planar_scale) {
        return None;
    }
    let t = [sense * t[0] / norm, sense * t[1] / norm, 0.0];
    let paper = b * (1.0 - d.value / d0);
    let beta = if paper > 0.0 { paper * fade } else { paper };
    Some(([-t[0], -t[1], -t[2]], -beta))
}

/// The circulation sense (+1: the paper's Omega, -1: the other way) whose
/// tangent heads towards `v` (the camera's way to the target in the plane).
/// A `held` sense is kept unless its tangent heads away from `v` by more
/// than `hold` (the cosine of the angle between them): where an obstacle
/// stands straight in the way the choice is a toss-up at every step, and
/// flipping it every step holds the base in place.
pub fn sense_towards(d: &ConfigDistance, v: [f64; 2], held: Option<f64>, hold: f64) -> f64 {
    let g = &d.gradient;
    let norm = g[0].hypot(g[1]) * v[0].hypot(v[1]);
    // cos(T, v) for the paper's sense, T = (g_y, -g_x)
    let cos = if norm > 0.0 { (g[1] * v[0] - g[0] * v[1]) / norm } else { 0.0 };
    match held {
        Some(s) if s * cos >= -hold => s,
        _ if cos < 0.0 => -1.0,
        _ => 1.0,
    }
}

/// The shortest way from `from` to `target` in the plane that stays outside
/// the circle of `radius` about the origin (the forbidden cylinder seen from
/// above): its length and the unit direction of its first leg. The straight
/// segment where it clears the circle; else the line from `from` touching the
/// circle on the side of the shorter angular way round, the arc, and the line
/// touching it to `target` (points on or inside the circle count as on it).
///
/// Why: the paper's task error pulls the camera straight at a view across the
/// object, into the forbidden cylinder; where the pull is radial its
/// component along the cylinder vanishes, and the camera stood pressed
/// against it (`bench sweep --focus-center`, views across from home). The
/// length of this path is a navigation function round one convex obstacle:
/// no point but the target is a minimum of it.
pub fn path_round_cylinder(from: [f64; 2], target: [f64; 2], radius: f64) -> (f64, [f64; 2]) {
    let v = [target[0] - from[0], target[1] - from[1]];
    let len = v[0].hypot(v[1]);
    let straight = (len, if len > 0.0 { [v[0] / len, v[1] / len] } else { [0.0, 0.0] });
    let (rf, rt) = (from[0].hypot(from[1]).max(radius), target[0].hypot(target[1]).max(radius));
    if radius <= 0.0 {
        return straight;
    }
    // the segment between the ends moved out onto the circle (a target inside
    // it is approached straight, up to the circle): does it clear the circle?
    let scale = |p: [f64; 2], r: f64| {
        let n = p[0].hypot(p[1]);
        if n > 0.0 {
            [p[0] * r / n, p[1] * r / n]
        } else {
            [r, 0.0]
        }
    };
    if segment_point_distance(scale(from, rf), scale(target, rt), [0.0, 0.0]) >= radius * (1.0 - 1e-9) {
        return straight;
    }
    let a = from[1].atan2(from[0]);
    let mut turn = target[1].atan2(target[0]) - a;
    turn = (turn + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    let s = if turn >= 0.0 { 1.0 } else { -1.0 };
    // each touching line leaves its end acos(radius / r) round from it
    let (off_f, off_t) = ((radius / rf).acos(), (radius / rt).acos());
    let arc = (turn.abs() - off_f - off_t).max(0.0);
    let length = (rf * rf - radius * radius).sqrt() + radius * arc + (rt * rt - radius * radius).sqrt();
    // the direction to the axis turned by the touching line's angle asin(radius / r)
    let h = a + std::f64::consts::PI - s * (radius / rf).asin();
    (length, [h.cos(), h.sin()])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 2], b: [f64; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12
    }

    #[test]
    fn the_path_is_straight_past_the_cylinder_and_wraps_round_it_behind() {
        // a neighbour on the same side: the straight segment
        let (l, h) = path_round_cylinder([3.0, 0.0], [3.0, 1.0], 2.75);
        assert!((l - 1.0).abs() < 1e-12 && close(h, [0.0, 1.0]));
        // across the object, a little counter-clockwise: the line touching the
        // cylinder on the counter-clockwise side (its touch point is at
        // acos(2.75 / 3) from the start's azimuth, at right angles to the heading)
        let a = 170f64.to_radians();
        let (l, h) = path_round_cylinder([3.0, 0.0], [3.0 * a.cos(), 3.0 * a.sin()], 2.75);
        // two touching lines and the arc between the touch points
        let arc = a - 2.0 * (2.75f64 / 3.0).acos();
        assert!((l - (2.0 * (9.0f64 - 2.75 * 2.75).sqrt() + 2.75 * arc)).abs() < 1e-12, "{l}");
        // longer than the chord through the object, shorter than the ring at 3 m
        assert!(l > 6.0 * (a / 2.0).sin() && l < 3.0 * a);
        let touch = (2.75f64 / 3.0).acos();
        let p = [2.75 * touch.cos(), 2.75 * touch.sin()];
        assert!((h[0].hypot(h[1]) - 1.0).abs() < 1e-12);
        assert!((h[0] * p[0] + h[1] * p[1]).abs() < 1e-12, "{h:?}");
        assert!(h[1] > 0.0 && h[0] < 0.0, "{h:?}");
        // the line from the start through the touch point
        let (u, w) = (p[0] - 3.0, p[1]);
        assert!((u * h[1] - w * h[0]).abs() < 1e-12 && u * h[0] + w * h[1] > 0.0);
        // a little clockwise of straight across: mirrored
        let (m, g) = path_round_cylinder([3.0, 0.0], [3.0 * (-a).cos(), 3.0 * (-a).sin()], 2.75);
        assert!(close(g, [h[0], -h[1]]) && (m - l).abs() < 1e-12, "{g:?}");
        // on the cylinder: its tangent, in the shorter sense
        let b = 100f64.to_radians();
        let (_, h) = path_round_cylinder([2.75 * b.cos(), 2.75 * b.sin()], [-3.0, -0.5], 2.75);
        assert!(close(h, [-b.sin(), b.cos()]), "{h:?}");
        // a target inside the cylinder at the same azimuth: straight at it
        let (l, h) = path_round_cylinder([3.0, 0.0], [2.0, 0.0], 2.87);
        assert!((l - 1.0).abs() < 1e-12 && close(h, [-1.0, 0.0]));
        // no cylinder: always straight
        let (l, h) = path_round_cylinder([3.0, 0.0], [-3.0, 0.0], 0.0);
        assert!((l - 6.0).abs() < 1e-12 && close(h, [-1.0, 0.0]));
    }

    #[test]
    fn the_path_length_falls_along_its_heading_everywhere_but_at_the_target() {
        // a navigation function: from points all round the ring, a small step
        // along the heading shortens the path by the step (its gradient is the
        // heading), and the length is continuous where the segment starts to clear
        let target = [-2.9, 0.6];
        for k in 0..72 {
            let a = (k as f64 * 5.0 + 1.0).to_radians();
            for r in [2.9, 3.3, 4.0] {
                let p = [r * a.cos(), r * a.sin()];
                let (l, h) = path_round_cylinder(p, target, 2.75);
                let e = 1e-6;
                let (l2, _) = path_round_cylinder([p[0] + e * h[0], p[1] + e * h[1]], target, 2.75);
                assert!(((l - l2) / e - 1.0).abs() < 1e-4, "at {k}, {r}: {l} -> {l2}");
            }
        }
    }

    #[test]
    fn the_circulation_sense_follows_the_heading() {
        // a distance growing with x (an obstacle at -x): Omega grad = (0, -1)
        let d = ConfigDistance::new(0.05, DVector::from_vec(vec![1.0, 0.0, 0.0]));
        for (v, sense, ty) in [([0.0, -1.0], 1.0, -1.0), ([0.0, 1.0], -1.0, 1.0)] {
            let s = sense_towards(&d, v, None, 0.2);
            assert_eq!(s, sense);
            // a held sense heading straight away gives way
            assert_eq!(sense_towards(&d, v, Some(-sense), 0.2), sense);
            let (row, bound) = circulation_row(&d, 0.044, 0.14, s, 1.0).unwrap();
            // -T^T qdot <= -beta: the row is -T; T heads along v
            assert!((-row[1] - ty).abs() < 1e-12 && row[0].abs() < 1e-12);
            assert!((bound + 0.044 * (1.0 - 0.05 / 0.14)).abs() < 1e-12);
        }
    }

    #[test]
    fn the_fade_takes_the_push_within_d0_and_leaves_the_cap_beyond_it() {
        let at = |value: f64| ConfigDistance::new(value, DVector::from_vec(vec![1.0, 0.0, 0.0]));
        // within D_0: beta > 0, faded
        let (_, bound) = circulation_row(&at(0.07), 0.044, 0.14, 1.0, 0.25).unwrap();
        assert!((bound + 0.25 * 0.044 * 0.5).abs() < 1e-12, "{bound}");
        // beyond D_0: the paper's cap on motion against T, whatever the fade
        // (faded, it would tend to 0 at the target and hold the base still)
        let (_, bound) = circulation_row(&at(0.28), 0.044, 0.14, 1.0, 0.0).unwrap();
        assert!((bound - 0.044).abs() < 1e-12, "{bound}");
    }

    #[test]
    fn a_tangent_of_cancelling_gradients_is_undefined() {
        // the base midway between two equal obstacles: their gradients cancel
        // but for rounding, and the tangent of what is left points anywhere
        let left = ConfigDistance::new(0.1, DVector::from_vec(vec![1.0, 0.0, 0.0]));
        let right = ConfigDistance::new(0.1 + 1e-9, DVector::from_vec(vec![-1.0, 1e-10, 0.0]));
        let d = combine(&[left.clone(), right], 0.03, 1.0).unwrap();
        assert!(d.gradient.norm() > 1e-9, "an absolute threshold of 1e-9 lets it through");
        assert!(circulation_row(&d, 0.044, 0.14, 1.0, 1.0).is_none());
        // one obstacle clearly nearer: defined, along the nearer one's tangent
        let far = ConfigDistance::new(0.3, DVector::from_vec(vec![-1.0, 0.0, 0.0]));
        let d = combine(&[left, far], 0.03, 1.0).unwrap();
        let (row, _) = circulation_row(&d, 0.044, 0.14, 1.0, 1.0).unwrap();
        assert!((row[1] - 1.0).abs() < 1e-6 && row[0].abs() < 1e-9, "{row:?}");
    }

    #[test]
    fn a_held_sense_gives_way_only_when_it_heads_clearly_away() {
        let d = ConfigDistance::new(0.05, DVector::from_vec(vec![1.0, 0.0, 0.0]));
        // T = (0, -1) for +1; v at 60 deg from T: cos(T, v) = 0.5
        let v = [0.866, -0.5];
        assert_eq!(sense_towards(&d, v, None, 0.2), 1.0);
        assert_eq!(sense_towards(&d, v, Some(-1.0), 0.6), -1.0, "within the band: held");
        assert_eq!(sense_towards(&d, v, Some(-1.0), 0.4), 1.0, "beyond it: flipped");
        assert_eq!(sense_towards(&d, v, Some(1.0), 0.0), 1.0);
    }
}
