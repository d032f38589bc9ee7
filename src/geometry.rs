//! Geometry shared by the pipeline stages, as pure functions over nalgebra types.
//!
//! Camera frame convention (the one place it is defined): a camera rotation
//! maps MuJoCo's camera frame to the world, x right, y up in the image, and the
//! camera looks along its local -z. The optical axis `l` is therefore
//! `R * -z`.

use nalgebra::{Matrix3, Point3, Rotation3, UnitQuaternion, Vector3};

/// Optical axis (unit viewing direction) of a camera with rotation `r`.
pub fn optical_axis(r: &UnitQuaternion<f64>) -> Vector3<f64> {
    r * -Vector3::z()
}

/// The unit vector along `v`, for any finite non-zero `v` (scaled by its
/// largest component first, so that a huge vector's norm does not overflow
/// nor a tiny one's underflow); None for zero or non-finite vectors.
pub fn unit(v: &Vector3<f64>) -> Option<Vector3<f64>> {
    // amax passes over NaN: every component is checked first
    if !v.iter().all(|c| c.is_finite()) {
        return None;
    }
    let m = v.amax();
    if m <= 0.0 {
        return None;
    }
    Some((v / m).normalize())
}

/// Camera rotation looking along `forward` with the image's up as close to
/// `up` as possible. `forward` must not be parallel to `up`.
pub fn look_rotation(forward: &Vector3<f64>, up: &Vector3<f64>) -> UnitQuaternion<f64> {
    let f = forward.normalize();
    let right = f.cross(up).normalize();
    let cam_up = right.cross(&f);
    let m = Matrix3::from_columns(&[right, cam_up, -f]);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m))
}

/// Rotation from a row-major 3x3 matrix as MuJoCo stores it (`xmat`).
pub fn rotation_from_mujoco(m: &[f64; 9]) -> UnitQuaternion<f64> {
    let mat = Matrix3::new(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&mat))
}

/// A camera pose in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraPose {
    /// Optical centre of the camera, world frame (m).
    pub position: Point3<f64>,
    /// Rotation from MuJoCo's camera frame to the world (see the module's convention).
    pub rotation: UnitQuaternion<f64>,
}

impl CameraPose {
    /// Unit viewing direction `l` in the world.
    pub fn optical_axis(&self) -> Vector3<f64> {
        optical_axis(&self.rotation)
    }

    /// MuJoCo quaternion (w, x, y, z).
    pub fn mujoco_quat(&self) -> [f64; 4] {
        let q = self.rotation.quaternion();
        [q.w, q.i, q.j, q.k]
    }
}

/// Smooth minimum `-h ln(mean(exp(-d_i / h)))` (>= the true minimum) and its
/// weights `w_i = d smin / d d_i` (non-negative, summing to one).
pub fn smin(d: &[f64], h: f64) -> (f64, Vec<f64>) {
    let m = d.iter().cloned().fold(f64::INFINITY, f64::min);
    let e: Vec<f64> = d.iter().map(|v| (-(v - m) / h).exp()).collect();
    let sum: f64 = e.iter().sum();
    let value = m - h * (sum / d.len() as f64).ln();
    (value, e.iter().map(|v| v / sum).collect())
}

/// Smooth maximum `-smin(-d)` (<= the true maximum) and its weights.
pub fn smax(d: &[f64], h: f64) -> (f64, Vec<f64>) {
    let neg: Vec<f64> = d.iter().map(|v| -v).collect();
    let (v, w) = smin(&neg, h);
    (-v, w)
}

/// A distance and its gradient with respect to a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Distance {
    /// The distance (m; negative inside, for signed distances).
    pub value: f64,
    /// Its gradient with respect to the point, world frame.
    pub gradient: Vector3<f64>,
}

/// Signed distance from `p` to the plane through `point` with unit `normal`
/// (positive on the normal's side).
pub fn plane_distance(p: &Point3<f64>, point: &Point3<f64>, normal: &Vector3<f64>) -> Distance {
    Distance { value: normal.dot(&(p - point)), gradient: *normal }
}

/// Distance from `p` to the infinite line through `point` along unit `dir`.
pub fn line_distance(p: &Point3<f64>, point: &Point3<f64>, dir: &Vector3<f64>) -> Distance {
    let v = p - point;
    let perp = v - dir * dir.dot(&v);
    let n = perp.norm();
    let gradient = if n > 1e-12 { perp / n } else { Vector3::zeros() };
    Distance { value: n, gradient }
}

/// The angle `a` (rad) wrapped into (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}

/// Distance in the plane from `p` to the segment from `a` to `b` (to `a`
/// when the segment has no length).
pub fn segment_point_distance(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let d2 = d[0] * d[0] + d[1] * d[1];
    let t = if d2 > 0.0 { (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / d2).clamp(0.0, 1.0) } else { 0.0 };
    (a[0] + t * d[0] - p[0]).hypot(a[1] + t * d[1] - p[1])
}

/// A static obstacle: a box (centre, half extents, yaw about z) or a finite
/// vertical cylinder (axis through `center`, from `z_min` to `z_max`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Solid {
    /// A box standing in the world, turned about the vertical.
    Box {
        /// Centre of the box (m).
        center: Point3<f64>,
        /// Half extents along the box's own axes (m).
        half: Vector3<f64>,
        /// Rotation about the world z axis (rad).
        yaw: f64,
    },
    /// A vertical cylinder.
    Cylinder {
        /// A point on the axis (its x and y place the axis; z is not used).
        center: Point3<f64>,
        /// Radius (m).
        radius: f64,
        /// Height of the bottom face (m).
        z_min: f64,
        /// Height of the top face (m).
        z_max: f64,
    },
}

/// Distances from `p` to the half-spaces whose intersection is the solid
/// (six planes of a box; two planes and the axis line of a cylinder, less its
/// radius): their maximum is a lower bound of the distance outside the solid.
pub fn solid_parts(solid: &Solid, p: &Point3<f64>) -> Vec<Distance> {
    match solid {
        Solid::Box { center, half, yaw } => {
            let (s, c) = yaw.sin_cos();
            let ax = [Vector3::new(c, s, 0.0), Vector3::new(-s, c, 0.0), Vector3::z()];
            let mut v = Vec::with_capacity(6);
            for (i, a) in ax.iter().enumerate() {
                for sign in [1.0, -1.0] {
                    let n = a * sign;
                    v.push(plane_distance(p, &(center + n * half[i]), &n));
                }
            }
            v
        }
        Solid::Cylinder { center, radius, z_min, z_max } => {
            let up = Vector3::z();
            let mut axis = line_distance(p, center, &up);
            axis.value -= radius;
            vec![
                plane_distance(p, &Point3::new(center.x, center.y, *z_max), &up),
                plane_distance(p, &Point3::new(center.x, center.y, *z_min), &(-up)),
                axis,
            ]
        }
    }
}

/// The largest half-space distance: a lower bound of the distance from `p`
/// to the solid (<= 0 inside).
pub fn solid_lower_bound(solid: &Solid, p: &Point3<f64>) -> f64 {
    solid_parts(solid, p).iter().map(|d| d.value).fold(f64::NEG_INFINITY, f64::max)
}

/// The lower bound of the distance between a sphere (centre `p`, radius `r`)
/// and a solid of the paper: the smooth maximum (parameter `h`) of the distances
/// to the half-spaces that make the solid (six planes of a box; two planes and
/// the axis line of a cylinder), each less `r`, plus `delta` (smax <= max).
pub fn solid_distance(solid: &Solid, p: &Point3<f64>, r: f64, h: f64, delta: f64) -> Distance {
    let parts = solid_parts(solid, p);
    let values: Vec<f64> = parts.iter().map(|d| d.value - r).collect();
    let (value, w) = smax(&values, h);
    let gradient = parts.iter().zip(&w).fold(Vector3::zeros(), |g, (d, wi)| g + d.gradient * *wi);
    Distance { value: value + delta, gradient }
}

/// Over how many obstacles the smooth minimum of the VFIs takes its mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SminCount {
    /// The obstacles near the sphere, counted continuously ([`count_weight`]):
    /// the mean's offset `h ln N` stays that of the few obstacles within the
    /// influence distance, which `delta` covers.
    Nearby,
    /// Every obstacle of the scene, the paper's fixed `N_o` (eq. softmin): the
    /// smooth minimum exceeds the true one by up to `h ln N_o` (6 cm for the
    /// eight obstacles of a cluttered scene at h = 0.03, more than delta).
    Scene,
}

/// How much a solid at distance `d` counts in the smooth minimum's mean
/// ([`SminCount::Nearby`]), and its derivative: 1 within half the influence
/// distance, 0 beyond it, a C1 smoothstep between, so that the mean's count,
/// and with it the distance and its gradient, change continuously as
/// obstacles come into range (a count that jumped from 1 to 2 at the
/// influence distance moved the distance by h ln 2 at once).
pub fn count_weight(d: f64, influence: f64) -> (f64, f64) {
    let inner = influence / 2.0;
    if d <= inner {
        (1.0, 0.0)
    } else if d >= influence {
        (0.0, 0.0)
    } else {
        let w = influence - inner;
        let t = (d - inner) / w;
        (1.0 - t * t * (3.0 - 2.0 * t), -6.0 * t * (1.0 - t) / w)
    }
}

/// Smooth minimum with a continuous count: `-h ln(sum exp(-d_i / h) / N)`
/// with `N = max(1, sum count_weight(d_i))`, and its derivatives
/// `w_i = d smin / d d_i`. Equal to [`smin`] over the solids within half the
/// influence distance wherever none lies between half of it and all of it
/// (but for the far terms' `exp(-d_i / h)`, below 1e-7 of the nearest's at
/// h = 0.03), and never below the true minimum less `h ln` the number of
/// terms summed.
pub fn smin_nearby(d: &[f64], h: f64, influence: f64) -> (f64, Vec<f64>) {
    let m = d.iter().cloned().fold(f64::INFINITY, f64::min);
    let e: Vec<f64> = d.iter().map(|v| (-(v - m) / h).exp()).collect();
    let sum: f64 = e.iter().sum();
    let counts: Vec<(f64, f64)> = d.iter().map(|&v| count_weight(v, influence)).collect();
    let n: f64 = counts.iter().map(|c| c.0).sum();
    let lse = m - h * sum.ln();
    let mut w: Vec<f64> = e.iter().map(|v| v / sum).collect();
    if n > 1.0 {
        for (wi, c) in w.iter_mut().zip(&counts) {
            *wi += h * c.1 / n;
        }
        (lse + h * n.ln(), w)
    } else {
        (lse, w)
    }
}

/// Smooth-min distance of a sphere to the solids, less `delta` (smin >= min
/// for the terms counted): the `D~` of the paper's VFIs, with its gradient.
/// None when no solid is within `influence` (the constraint is inactive).
/// `count` says over how many obstacles the mean is taken.
pub fn obstacles_distance(
    solids: &[Solid],
    p: &Point3<f64>,
    r: f64,
    h: f64,
    delta: f64,
    influence: f64,
    count: SminCount,
) -> Option<Distance> {
    let ds: Vec<Distance> = solids.iter().map(|s| solid_distance(s, p, r, h, delta)).collect();
    if !ds.iter().any(|d| d.value < influence) {
        return None;
    }
    let values: Vec<f64> = ds.iter().map(|d| d.value).collect();
    let (value, w) = match count {
        SminCount::Nearby => smin_nearby(&values, h, influence),
        SminCount::Scene => smin(&values, h),
    };
    let gradient = ds.iter().zip(&w).fold(Vector3::zeros(), |g, (d, wi)| g + d.gradient * *wi);
    Some(Distance { value: value - delta, gradient })
}

/// Skew-symmetric matrix of `v`: `skew(v) * u = v x u`.
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Inward unit normals, in the camera frame, of the four side planes of a
/// frustum with horizontal / vertical FoV `hfov`, `vfov` (radians): left,
/// right, top, bottom. A point `x` (camera frame) is inside the frustum when
/// `n . x >= 0` for all four.
pub fn frustum_normals(hfov: f64, vfov: f64) -> [Vector3<f64>; 4] {
    let (sh, ch) = (hfov / 2.0).sin_cos();
    let (sv, cv) = (vfov / 2.0).sin_cos();
    [
        Vector3::new(ch, 0.0, -sh),  // left plane
        Vector3::new(-ch, 0.0, -sh), // right plane
        Vector3::new(0.0, -cv, -sv), // top plane
        Vector3::new(0.0, cv, -sv),  // bottom plane
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_is_into_minus_pi_pi() {
        use std::f64::consts::PI;
        for (a, w) in [(0.0, 0.0), (PI, PI), (-PI, PI), (3.0 * PI, PI), (2.0 * PI + 0.1, 0.1), (-0.1, -0.1)] {
            assert!((wrap_angle(a) - w).abs() < 1e-12, "wrap_angle({a}) = {} not {w}", wrap_angle(a));
        }
    }

    #[test]
    fn segment_point_distance_takes_the_nearest_point_of_the_segment() {
        // beside the middle, past an end, and a segment of no length
        assert!((segment_point_distance([0.0, 0.0], [2.0, 0.0], [1.0, 0.5]) - 0.5).abs() < 1e-12);
        assert!((segment_point_distance([0.0, 0.0], [2.0, 0.0], [3.0, 4.0]) - 17f64.sqrt()).abs() < 1e-12);
        assert!((segment_point_distance([1.0, 1.0], [1.0, 1.0], [4.0, 5.0]) - 5.0).abs() < 1e-12);
    }

    fn fd_gradient(f: impl Fn(&Point3<f64>) -> f64, p: &Point3<f64>) -> Vector3<f64> {
        let e = 1e-6;
        Vector3::from_fn(|i, _| {
            let (mut a, mut b) = (*p, *p);
            a[i] += e;
            b[i] -= e;
            (f(&a) - f(&b)) / (2.0 * e)
        })
    }

    #[test]
    fn smooth_min_and_max_bound_the_true_ones() {
        let d = [0.3, 0.5, 1.2, 0.31];
        let (lo, w) = smin(&d, 0.03);
        assert!(lo >= 0.3 && lo < 0.3 + 0.03 * (4.0f64).ln() + 1e-12);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12 && w.iter().all(|v| *v >= 0.0));
        let (hi, _) = smax(&d, 0.03);
        assert!(hi <= 1.2 && hi > 1.2 - 0.03 * (4.0f64).ln() - 1e-12);
        // the weights are the gradient
        for i in 0..4 {
            let mut a = d;
            a[i] += 1e-6;
            let mut b = d;
            b[i] -= 1e-6;
            let fd = (smin(&a, 0.03).0 - smin(&b, 0.03).0) / 2e-6;
            assert!((fd - w[i]).abs() < 1e-6, "{fd} vs {}", w[i]);
        }
    }

    #[test]
    fn distance_gradients_match_finite_differences() {
        let solids = [
            Solid::Box { center: Point3::new(1.0, -0.5, 0.4), half: Vector3::new(0.3, 0.6, 0.4), yaw: 0.7 },
            Solid::Cylinder { center: Point3::new(-0.8, 0.9, 0.0), radius: 0.25, z_min: 0.0, z_max: 1.1 },
        ];
        let mut seed = 0.37_f64;
        for _ in 0..200 {
            let mut r = || {
                seed = (seed * 9301.0 + 49297.0) % 233280.0;
                seed / 233280.0
            };
            let p = Point3::new(r() * 4.0 - 2.0, r() * 4.0 - 2.0, r() * 2.0);
            for s in &solids {
                let d = solid_distance(s, &p, 0.1, 0.03, 0.05);
                let fd = fd_gradient(|x| solid_distance(s, x, 0.1, 0.03, 0.05).value, &p);
                assert!((fd - d.gradient).norm() < 1e-5, "{s:?} at {p:?}: {fd:?} vs {:?}", d.gradient);
            }
            for (count, inf) in [(SminCount::Scene, 100.0), (SminCount::Nearby, 100.0), (SminCount::Nearby, 1.5)] {
                let Some(d) = obstacles_distance(&solids, &p, 0.1, 0.03, 0.05, inf, count) else { continue };
                let fd =
                    fd_gradient(|x| obstacles_distance(&solids, x, 0.1, 0.03, 0.05, inf, count).unwrap().value, &p);
                assert!((fd - d.gradient).norm() < 1e-5, "{count:?}, {inf}: {fd:?} vs {:?}", d.gradient);
            }
            let l = line_distance(&p, &Point3::origin(), &Vector3::z());
            let fd = fd_gradient(|x| line_distance(x, &Point3::origin(), &Vector3::z()).value, &p);
            assert!((fd - l.gradient).norm() < 1e-6);
        }
    }

    #[test]
    fn the_obstacle_distance_is_continuous_as_obstacles_come_into_range() {
        // a sphere walking past a row of posts 1.5 m apart brings them into
        // and out of the 1 m influence distance one after another
        let posts: Vec<Solid> = (0..4)
            .map(|k| Solid::Cylinder {
                center: Point3::new(1.5 * k as f64, 0.9, 0.0),
                radius: 0.2,
                z_min: 0.0,
                z_max: 1.0,
            })
            .collect();
        let step = 1e-4;
        let at =
            |x: f64| obstacles_distance(&posts, &Point3::new(x, 0.0, 0.5), 0.1, 0.03, 0.05, 1.0, SminCount::Nearby);
        let (mut last, mut last_g) = (at(-0.5).unwrap().value, at(-0.5).unwrap().gradient);
        let (mut worst, mut worst_g) = (0.0f64, 0.0f64);
        let mut x = -0.5;
        while x < 5.0 {
            x += step;
            let d = at(x).expect("a post is always within range on this walk");
            worst = worst.max((d.value - last).abs());
            worst_g = worst_g.max((d.gradient - last_g).norm());
            last = d.value;
            last_g = d.gradient;
        }
        // a Lipschitz-1 distance moves at most a step per step; a count that
        // jumped would move it by h ln 2 = 0.021 m at once, and its gradient by
        // the count term
        assert!(worst < 2.0 * step, "largest change per step {worst}");
        assert!(worst_g < 0.05, "largest gradient change per step {worst_g}");
        // where the count is whole, the mean over the posts counted
        let (v, _) = smin_nearby(&[0.3, 0.45, 2.0], 0.03, 1.0);
        let (m, _) = smin(&[0.3, 0.45], 0.03);
        assert!((v - m).abs() < 1e-9, "{v} vs {m}");
        // the derivatives are the weights, inside the ramp too
        let d = [0.3, 0.7, 0.85];
        let (_, w) = smin_nearby(&d, 0.03, 1.0);
        for i in 0..3 {
            let (mut a, mut b) = (d, d);
            a[i] += 1e-7;
            b[i] -= 1e-7;
            let fd = (smin_nearby(&a, 0.03, 1.0).0 - smin_nearby(&b, 0.03, 1.0).0) / 2e-7;
            assert!((fd - w[i]).abs() < 1e-6, "{i}: {fd} vs {}", w[i]);
        }
    }

    #[test]
    fn solid_distance_is_a_lower_bound_outside() {
        let b = Solid::Box { center: Point3::new(0.0, 0.0, 0.5), half: Vector3::new(0.5, 0.5, 0.5), yaw: 0.0 };
        // 1 m in front of a face: true distance 1.0 less the radius
        let d = solid_distance(&b, &Point3::new(1.5, 0.0, 0.5), 0.1, 0.03, 0.0);
        assert!(d.value <= 0.9 + 1e-9 && d.value >= 0.9 - 0.03 * 6f64.ln() - 1e-9);
        assert!((d.gradient - Vector3::x()).norm() < 1e-3);
        let c = Solid::Cylinder { center: Point3::origin(), radius: 0.5, z_min: 0.0, z_max: 1.0 };
        let d = solid_distance(&c, &Point3::new(0.0, 2.0, 0.5), 0.0, 0.03, 0.0);
        assert!(d.value <= 1.5 + 1e-9 && d.value >= 1.5 - 0.03 * 3f64.ln() - 1e-9);
    }

    #[test]
    fn frustum_normals_point_inwards() {
        let ns = frustum_normals(74f64.to_radians(), 60f64.to_radians());
        for n in &ns {
            assert!((n.norm() - 1.0).abs() < 1e-12);
            assert!(n.dot(&-Vector3::z()) > 0.0, "the optical axis is inside");
        }
        // a point on the right edge of the FoV is on the right plane
        let edge = Vector3::new(37f64.to_radians().tan(), 0.0, -1.0);
        assert!(ns[1].dot(&edge).abs() < 1e-12 && ns[0].dot(&edge) > 0.0);
    }

    #[test]
    fn the_visibility_zone_starts_d_th_over_sin_half_fov_out_on_the_axis() {
        // a point z out on the optical axis is z sin(fov / 2) inside each
        // side plane, so with a threshold d_th none nearer than
        // d_th / sin(vfov / 2) is inside all four (docs/sensitivity.md, Table III)
        let (h, v) = (45f64.to_radians(), 36f64.to_radians());
        let ns = frustum_normals(h, v);
        for z in [0.5, 2.5, 4.0] {
            let p = Vector3::new(0.0, 0.0, -z);
            let d: Vec<f64> = ns.iter().map(|n| n.dot(&p)).collect();
            assert!((d[0] - z * (h / 2.0).sin()).abs() < 1e-12 && (d[1] - d[0]).abs() < 1e-12);
            assert!((d[2] - z * (v / 2.0).sin()).abs() < 1e-12 && (d[3] - d[2]).abs() < 1e-12);
        }
        let start = |d_th: f64| d_th / (v / 2.0).sin();
        assert!((start(0.75) - 2.427).abs() < 1e-3 && (start(0.477) - 1.544).abs() < 1e-3);
        // off the axis it only gets nearer a plane: the axis is the zone's nearest way in
        let tilted = Vector3::new(0.0, 0.1, -2.43);
        assert!(ns[2].dot(&tilted).min(ns[3].dot(&tilted)) < 2.43 * (v / 2.0).sin());
    }

    #[test]
    fn unit_vectors_of_huge_tiny_zero_and_non_finite_vectors() {
        let u = unit(&Vector3::new(1e308, 1e308, 0.0)).unwrap();
        assert!((u - Vector3::new(1.0, 1.0, 0.0) / 2f64.sqrt()).norm() < 1e-15);
        let u = unit(&Vector3::new(0.0, -1e-320, 0.0)).unwrap();
        assert_eq!(u, -Vector3::y());
        for bad in [Vector3::zeros(), Vector3::new(f64::NAN, 0.0, 1.0), Vector3::new(f64::INFINITY, 0.0, 0.0)] {
            assert_eq!(unit(&bad), None, "{bad:?}");
        }
    }

    #[test]
    fn look_rotation_points_the_optical_axis() {
        let f = Vector3::new(-1.0, 0.2, -0.3).normalize();
        let r = look_rotation(&f, &Vector3::z());
        assert!((optical_axis(&r) - f).norm() < 1e-12);
        // Image up has a positive world-z component, image right is horizontal.
        assert!((r * Vector3::y()).z > 0.0);
        assert!((r * Vector3::x()).z.abs() < 1e-12);
    }
}
