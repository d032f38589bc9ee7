//! The curved-surface toolkit of the vehicle, container, wearable and
//! hand-held generators: closed meshes from rings (lofts, lathes, domes,
//! tubes), outlines made into plates, arcs and smoothing.

use std::f64::consts::{FRAC_PI_2, TAU};

use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::{signed_volume, Builder};

pub(super) type V3 = [f64; 3];

/// Segments around a tube (handles, rods, straps).
pub(super) const TUBE_SEGMENTS: usize = 12;

/// Segments around a dome or ring.
pub(super) const RING_SEGMENTS: usize = 32;

// --- mesh helpers -----------------------------------------------------------

/// Pushes a closed mesh, turned outward if its rings ran the other way.
pub(super) fn push_outward(b: &mut Builder, vertices: Vec<Point3<f64>>, mut triangles: Vec<[u32; 3]>) {
    if signed_volume(&vertices, &triangles) < 0.0 {
        for t in &mut triangles {
            t.swap(1, 2);
        }
    }
    b.mesh(vertices, triangles);
}

/// The solid swept through `rings` (closed loops of equally many points),
/// its two ends closed by `cap` (triangles of indices into a ring).
pub(super) fn loft(b: &mut Builder, rings: &[Vec<Point3<f64>>], cap: &[[u32; 3]]) {
    let n = rings[0].len() as u32;
    let m = rings.len() as u32;
    let vertices: Vec<Point3<f64>> = rings.iter().flatten().copied().collect();
    let mut tris = Vec::new();
    for k in 0..m - 1 {
        for i in 0..n {
            let j = (i + 1) % n;
            let (p0, p1, q1, q0) = (k * n + i, k * n + j, (k + 1) * n + j, (k + 1) * n + i);
            tris.push([p0, p1, q1]);
            tris.push([p0, q1, q0]);
        }
    }
    // the first cap faces back, the last forward: opposite windings
    let last = (m - 1) * n;
    for t in cap {
        tris.push([t[0], t[2], t[1]]);
        tris.push([last + t[0], last + t[1], last + t[2]]);
    }
    push_outward(b, vertices, tris);
}

/// Cap of a convex ring of `n` points.
pub(super) fn fan(n: usize) -> Vec<[u32; 3]> {
    (1..n as u32 - 1).map(|k| [0, k, k + 1]).collect()
}

/// Cap of a ring made of an outer row of `m + 1` points followed by the inner
/// row in reverse: a band, such as a hull's wall or a curved plate.
pub(super) fn band_cap(m: usize) -> Vec<[u32; 3]> {
    let m = m as u32;
    (0..m).flat_map(|i| [[i, i + 1, 2 * m - i], [i, 2 * m - i, 2 * m + 1 - i]]).collect()
}

/// Closed surface through `rows` of points (a row of one point is a pole),
/// each row joined to the next, the last back to the first when `wrap`.
pub(super) fn grid(b: &mut Builder, rows: &[Vec<Point3<f64>>], wrap: bool) {
    let n = rows.iter().map(Vec::len).max().unwrap_or(0);
    let mut start = Vec::new();
    let mut vertices = Vec::new();
    for r in rows {
        start.push(vertices.len() as u32);
        vertices.extend_from_slice(r);
    }
    let at = |k: usize, i: usize| if rows[k].len() == 1 { start[k] } else { start[k] + (i % n) as u32 };
    let mut tris = Vec::new();
    let joins = if wrap { rows.len() } else { rows.len() - 1 };
    for k in 0..joins {
        let q = (k + 1) % rows.len();
        for i in 0..n {
            let (p0, p1, q0, q1) = (at(k, i), at(k, i + 1), at(q, i), at(q, i + 1));
            if rows[k].len() > 1 {
                tris.push([p0, p1, q1]);
            }
            if rows[q].len() > 1 {
                tris.push([p0, q1, q0]);
            }
        }
    }
    push_outward(b, vertices, tris);
}

/// Horizontal ellipse of `n` points about `c`, starting towards +x.
pub(super) fn ellipse(c: V3, rx: f64, ry: f64, n: usize) -> Vec<Point3<f64>> {
    (0..n)
        .map(|i| {
            let a = TAU * i as f64 / n as f64;
            Point3::new(c[0] + rx * a.cos(), c[1] + ry * a.sin(), c[2])
        })
        .collect()
}

/// [`Builder::lathe`] stretched by `scale` along x and y: oval vessels and rings.
pub(super) fn lathe_oval(b: &mut Builder, base: V3, profile: &[(f64, f64)], scale: [f64; 2]) {
    let rows: Vec<Vec<Point3<f64>>> = profile
        .iter()
        .map(|&(r, h)| {
            let c = [base[0], base[1], base[2] + h];
            if r <= 1e-12 {
                vec![Point3::from(c)]
            } else {
                ellipse(c, r * scale[0], r * scale[1], RING_SEGMENTS)
            }
        })
        .collect();
    let poles = rows[0].len() == 1 && rows[rows.len() - 1].len() == 1;
    grid(b, &rows, !poles);
}

/// Hollow dome: an ellipsoid shell (outer semi-axes `radii`, `t` thick) about
/// `c`, open below a rim at elevation `rim(azimuth)` (rad; azimuth 0 is +x).
pub(super) fn dome(b: &mut Builder, c: V3, radii: V3, t: f64, rim: impl Fn(f64) -> f64) {
    let rows_up = 10;
    let row = |j: usize, inset: f64| -> Vec<Point3<f64>> {
        (0..RING_SEGMENTS)
            .map(|i| {
                let th = TAU * i as f64 / RING_SEGMENTS as f64;
                let lo = rim(th);
                let ph = lo + (FRAC_PI_2 - lo) * j as f64 / rows_up as f64;
                Point3::new(
                    c[0] + (radii[0] - inset) * ph.cos() * th.cos(),
                    c[1] + (radii[1] - inset) * ph.cos() * th.sin(),
                    c[2] + (radii[2] - inset) * ph.sin(),
                )
            })
            .collect()
    };
    // inner pole, inner wall down to the rim, outer wall up, outer pole
    let mut rows = vec![vec![Point3::new(c[0], c[1], c[2] + radii[2] - t)]];
    rows.extend((0..rows_up).rev().map(|j| row(j, t)));
    rows.extend((0..rows_up).map(|j| row(j, 0.0)));
    rows.push(vec![Point3::new(c[0], c[1], c[2] + radii[2])]);
    grid(b, &rows, false);
}

/// A curved plate: the part of an ellipsoid shell (outer semi-axes `radii`,
/// `t` thick) about `c` between azimuths `az` and elevations `el` (rad).
pub(super) fn shell_patch(b: &mut Builder, c: V3, radii: V3, t: f64, az: (f64, f64), el: (f64, f64)) {
    let m = 6;
    let pt = |th: f64, ph: f64, s: f64| {
        Point3::new(
            c[0] + (radii[0] - s) * ph.cos() * th.cos(),
            c[1] + (radii[1] - s) * ph.cos() * th.sin(),
            c[2] + (radii[2] - s) * ph.sin(),
        )
    };
    let rings: Vec<Vec<Point3<f64>>> = (0..=12)
        .map(|k| {
            let th = az.0 + (az.1 - az.0) * k as f64 / 12.0;
            let ph = |j: usize| el.0 + (el.1 - el.0) * j as f64 / m as f64;
            (0..=m).map(|j| pt(th, ph(j), 0.0)).chain((0..=m).rev().map(|j| pt(th, ph(j), t))).collect()
        })
        .collect();
    loft(b, &rings, &band_cap(m));
}

/// Round tube of radius `r` along the polyline `path`, closed at both ends.
pub(super) fn tube(b: &mut Builder, path: &[V3], r: f64) {
    let pts: Vec<Vector3<f64>> = path.iter().map(|q| Vector3::from(*q)).collect();
    let n = pts.len();
    if n < 2 {
        return;
    }
    let tangent = |i: usize| (pts[(i + 1).min(n - 1)] - pts[i.saturating_sub(1)]).normalize();
    let t0 = tangent(0);
    let mut normal = if t0.z.abs() < 0.9 { Vector3::z() } else { Vector3::x() };
    let mut rings = Vec::with_capacity(n);
    for (i, q) in pts.iter().enumerate() {
        // carry the normal along the path so the rings do not twist
        let t = tangent(i);
        normal = (normal - t * normal.dot(&t)).normalize();
        let side = t.cross(&normal);
        rings.push(
            (0..TUBE_SEGMENTS)
                .map(|k| {
                    let a = TAU * k as f64 / TUBE_SEGMENTS as f64;
                    Point3::from(q + r * (a.cos() * normal + a.sin() * side))
                })
                .collect(),
        );
    }
    loft(b, &rings, &fan(TUBE_SEGMENTS));
}

/// A tube of `radius` swept along the polyline `path` (bends gentle next to
/// the radius; repeated points skipped), its ends closed by fans round their
/// centre points. [`tube`]'s rings start from another normal and its ends
/// are flat fans of the rings: the household objects were made with this one.
pub(super) fn centre_capped_tube(b: &mut Builder, path: &[V3], radius: f64) {
    const SIDES: usize = 12;
    let mut p: Vec<Vector3<f64>> = Vec::new();
    for q in path.iter().map(|q| Vector3::from(*q)) {
        if p.last().is_none_or(|l: &Vector3<f64>| (q - l).norm() > 1e-6) {
            p.push(q);
        }
    }
    let n = p.len();
    if n < 2 {
        return;
    }
    let tangent = |k: usize| (p[(k + 1).min(n - 1)] - p[k.saturating_sub(1)]).normalize();
    let t0 = tangent(0);
    let helper = if t0.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let mut normal = t0.cross(&helper).normalize();
    let mut vertices = Vec::new();
    for (k, pk) in p.iter().enumerate() {
        // carry the normal along (parallel transport), so the tube does not twist
        let t = tangent(k);
        normal = (normal - t * normal.dot(&t)).normalize();
        let binormal = t.cross(&normal);
        for j in 0..SIDES {
            let a = TAU * j as f64 / SIDES as f64;
            vertices.push(Point3::from(pk + radius * (a.cos() * normal + a.sin() * binormal)));
        }
    }
    vertices.push(Point3::from(p[0]));
    vertices.push(Point3::from(p[n - 1]));
    let id = |k: usize, j: usize| (k * SIDES + j % SIDES) as u32;
    let (c0, c1) = ((n * SIDES) as u32, (n * SIDES + 1) as u32);
    let mut triangles = Vec::new();
    for k in 0..n - 1 {
        for j in 0..SIDES {
            triangles.push([id(k, j), id(k + 1, j), id(k + 1, j + 1)]);
            triangles.push([id(k, j), id(k + 1, j + 1), id(k, j + 1)]);
        }
    }
    for j in 0..SIDES {
        triangles.push([c0, id(0, j), id(0, j + 1)]);
        triangles.push([c1, id(n - 1, j + 1), id(n - 1, j)]);
    }
    push_outward(b, vertices, triangles);
}

/// `n + 1` points on the arc about `c` in the plane of unit vectors `u`, `v`,
/// radius `radius`, from angle `a.0` to `a.1` (rad, from `u` towards `v`).
pub(super) fn arc(c: V3, u: V3, v: V3, radius: f64, a: (f64, f64), n: usize) -> Vec<V3> {
    ellipse_arc(c, u, v, [radius, radius], [a.0, a.1], n)
}

/// `n + 1` points on the elliptic arc about `c` with semi-axes `radii[0]`
/// along the unit vector `u` and `radii[1]` along `v`, from angle `a[0]` to
/// `a[1]` (rad, from `u` towards `v`).
pub(super) fn ellipse_arc(c: V3, u: V3, v: V3, radii: [f64; 2], a: [f64; 2], n: usize) -> Vec<V3> {
    (0..=n)
        .map(|k| {
            let t = a[0] + (a[1] - a[0]) * k as f64 / n as f64;
            let (s, co) = t.sin_cos();
            [0, 1, 2].map(|i| c[i] + radii[0] * co * u[i] + radii[1] * s * v[i])
        })
        .collect()
}

/// Prism of `outline` (u, v points) in the plane through `origin` spanned by
/// the unit vectors `u` and `v`, `thickness` along u x v.
pub(super) fn plate(b: &mut Builder, outline: &[[f64; 2]], thickness: f64, origin: V3, u: V3, v: V3) {
    let (u, v) = (Vector3::from(u), Vector3::from(v));
    let rot = Rotation3::from_basis_unchecked(&[u, v, u.cross(&v)]);
    let pose =
        Isometry3::from_parts(Translation3::from(Vector3::from(origin)), UnitQuaternion::from_rotation_matrix(&rot));
    b.prism(outline, thickness, pose);
}

/// Prism of the annulus sector between radii `r.0 < r.1` about (x, z) = `c`
/// from angle `a.0` to `a.1` (rad, 0 towards +x, up positive), `width`
/// across y at `y`: fenders, trigger guards, curved magazines.
pub(super) fn arc_band(b: &mut Builder, c: [f64; 2], r: (f64, f64), a: (f64, f64), width: f64, y: f64) {
    let n = 12;
    let at = |rad: f64, k: usize| {
        let t = a.0 + (a.1 - a.0) * k as f64 / n as f64;
        [c[0] + rad * t.cos(), c[1] + rad * t.sin()]
    };
    let mut outline: Vec<[f64; 2]> = (0..=n).map(|k| at(r.1, k)).collect();
    outline.extend((0..=n).rev().map(|k| at(r.0, k)));
    b.prism_xz(&outline, width, y);
}

/// A closed polygon rounded by corner cutting (Chaikin), `iters` times.
pub(super) fn smooth(pts: &[[f64; 2]], iters: usize) -> Vec<[f64; 2]> {
    let mut p = pts.to_vec();
    for _ in 0..iters {
        let n = p.len();
        p = (0..n)
            .flat_map(|i| {
                let (a, c) = (p[i], p[(i + 1) % n]);
                [
                    [0.75 * a[0] + 0.25 * c[0], 0.75 * a[1] + 0.25 * c[1]],
                    [0.25 * a[0] + 0.75 * c[0], 0.25 * a[1] + 0.75 * c[1]],
                ]
            })
            .collect();
    }
    p
}

/// The same outline mirrored across the x axis (v to -v), order kept as a loop.
pub(super) fn mirror_v(pts: &[[f64; 2]]) -> Vec<[f64; 2]> {
    pts.iter().rev().map(|p| [p[0], -p[1]]).collect()
}

/// One of the kinds `0..weights.len()`, each as likely as its weight (the weights sum to 1).
pub(super) fn pick(b: &mut Builder, weights: &[f64]) -> usize {
    let u = b.r(0.0, 1.0);
    let mut acc = 0.0;
    for (k, w) in weights.iter().enumerate() {
        acc += w;
        if u < acc {
            return k;
        }
    }
    weights.len() - 1
}
