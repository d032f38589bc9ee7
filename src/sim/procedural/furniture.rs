//! Furniture, fixtures and household appliances.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::{Builder, Generator};

/// The categories of this file.
pub(super) const CATEGORIES: &[(&str, Generator)] = &[
    ("bathtub", bathtub),
    ("bed", bed),
    ("bench", bench),
    ("bookshelf", bookshelf),
    ("cabinet", cabinet),
    ("chair", chair),
    ("clock", clock),
    ("dishwasher", dishwasher),
    ("file_cabinet", file_cabinet),
    ("lamp", lamp),
    ("mailbox", mailbox),
    ("microwave", microwave),
    ("piano", piano),
    ("pillow", pillow),
    ("sofa", sofa),
    ("stove", stove),
    ("table", table),
    ("tower", tower),
    ("washer", washer),
];

/// The four corners' signs.
const CORNERS: [(f64, f64); 4] = [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)];

// --- shared parts ------------------------------------------------------------

/// The thinnest a part of an object of about these overall dimensions may be:
/// a little over the library's 1/150 of the diagonal, so that thin real parts
/// (sheet metal, slats, wires, keys) are drawn at least this thick.
fn thin_limit(dims: [f64; 3]) -> f64 {
    Vector3::from(dims).norm() / 130.0
}

/// The pose at `c` turned by roll, pitch, yaw (as [`Builder::cuboid_rot`]).
fn pose(c: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(c[0], c[1], c[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// The frame at x whose local (u, v, w) are world (y, z, x): outlines drawn
/// in the y-z plane (side frames, arches, tunnels), extruded along x.
fn yz_plane(x: f64) -> Isometry3<f64> {
    let rot = Rotation3::from_basis_unchecked(&[Vector3::y(), Vector3::z(), Vector3::x()]);
    Isometry3::from_parts(Translation3::new(x, 0.0, 0.0), UnitQuaternion::from_rotation_matrix(&rot))
}

/// A local frame turned by roll, pitch, yaw about its origin: doors, lids and
/// drawers are drawn closed in it and swung or pulled open by its pose.
#[derive(Clone, Copy)]
struct Frame {
    o: [f64; 3],
    rpy: [f64; 3],
}

/// The world frame (for pulls and knobs on fixed faces).
const WORLD: Frame = Frame { o: [0.0; 3], rpy: [0.0; 3] };

impl Frame {
    fn iso(&self) -> Isometry3<f64> {
        pose(self.o, self.rpy)
    }

    /// A local point in the world.
    fn at(&self, p: [f64; 3]) -> [f64; 3] {
        let q = self.iso() * Point3::from(p);
        [q.x, q.y, q.z]
    }

    /// A local direction in the world.
    fn dir(&self, v: [f64; 3]) -> [f64; 3] {
        let w = self.iso().rotation * Vector3::from(v);
        [w.x, w.y, w.z]
    }

    fn cuboid(&self, b: &mut Builder, c: [f64; 3], size: [f64; 3]) {
        b.cuboid_rot(self.at(c), size, self.rpy);
    }

    fn cylinder(&self, b: &mut Builder, p: [f64; 3], q: [f64; 3], r: f64) {
        b.cylinder(self.at(p), self.at(q), r);
    }
}

/// A carcass open at its front (+x): sides, top, bottom and (when `back`) a
/// back panel of board thickness `t`, filling the box at `c` of `size`.
fn front_open_carcass(b: &mut Builder, c: [f64; 3], size: [f64; 3], t: f64, back: bool) {
    let [x, y, z] = c;
    let [dx, dy, dz] = size;
    if back {
        b.cuboid([x - (dx - t) / 2.0, y, z], [t, dy, dz]);
    }
    for s in [-1.0, 1.0] {
        b.cuboid([x, y + s * (dy - t) / 2.0, z], [dx, t, dz]);
        b.cuboid([x, y, z + s * (dz - t) / 2.0], [dx, dy - 2.0 * t, t]);
    }
}

/// An open-topped box in frame `f` (a drawer's body, a bin): bottom, back
/// (-x) and sides, filling the box at `c` of `size`; its front is drawn apart.
fn tray(b: &mut Builder, f: &Frame, c: [f64; 3], size: [f64; 3], t: f64) {
    let [x, y, z] = c;
    let [dx, dy, dz] = size;
    f.cuboid(b, [x, y, z - (dz - t) / 2.0], [dx, dy, t]);
    f.cuboid(b, [x - (dx - t) / 2.0, y, z], [t, dy, dz]);
    for s in [-1.0, 1.0] {
        f.cuboid(b, [x, y + s * (dy - t) / 2.0, z], [dx, t, dz]);
    }
}

/// A round knob at `p` on a face looking along the frame's local +x: a stem
/// and a cap of radius `r` (at least the object's thin limit).
fn knob(b: &mut Builder, f: &Frame, p: [f64; 3], r: f64) {
    let [x, y, z] = p;
    f.cylinder(b, [x - 0.2 * r, y, z], [x + 0.9 * r, y, z], 0.55 * r);
    f.cylinder(b, [x + 0.6 * r, y, z], [x + 1.7 * r, y, z], r);
}

/// A bar pull from `p` to `q` on a face looking along local +x: two
/// standoffs `out` long and the bar across them, of radius `r`.
fn bar(b: &mut Builder, f: &Frame, p: [f64; 3], q: [f64; 3], r: f64, out: f64) {
    let off = |v: [f64; 3]| [v[0] + out, v[1], v[2]];
    f.cylinder(b, p, off(p), r);
    f.cylinder(b, q, off(q), r);
    f.cylinder(b, off(p), off(q), 1.2 * r);
}

/// A frame of four strips `border` wide in frame `f`: local x from 0 to `t`,
/// across local y `ys` and z `zs` (a door's frame, a glazed trunk's front).
fn frame_strips(b: &mut Builder, f: &Frame, ys: [f64; 2], zs: [f64; 2], t: f64, border: f64) {
    let (yc, zc) = ((ys[0] + ys[1]) / 2.0, (zs[0] + zs[1]) / 2.0);
    let (w, h) = (ys[1] - ys[0], zs[1] - zs[0]);
    for s in [-1.0, 1.0] {
        f.cuboid(b, [t / 2.0, yc + s * (w - border) / 2.0, zc], [t, border, h]);
        f.cuboid(b, [t / 2.0, yc, zc + s * (h - border) / 2.0], [t, w - 2.0 * border, border]);
    }
}

/// A door with a window: [`frame_strips`] round a pane set back to the
/// door's inner face (so the window is a shallow recess).
fn window_door(b: &mut Builder, f: &Frame, ys: [f64; 2], zs: [f64; 2], t: f64, border: f64) {
    frame_strips(b, f, ys, zs, t, border);
    let (yc, zc) = ((ys[0] + ys[1]) / 2.0, (zs[0] + zs[1]) / 2.0);
    f.cuboid(b, [0.2 * t, yc, zc], [0.4 * t, ys[1] - ys[0] - border, zs[1] - zs[0] - border]);
}

/// A box radiating in the plane facing +x from `c` (a clock hand, an hour
/// mark, a fan blade, a sunburst ray): at clock angle `a` (0 up, clockwise
/// seen from +x), from radius `span[0]` to `span[1]`, `size` = [thickness
/// along x, width].
fn radial(b: &mut Builder, c: [f64; 3], a: f64, span: [f64; 2], size: [f64; 2]) {
    let m = (span[0] + span[1]) / 2.0;
    b.cuboid_rot([c[0], c[1] + m * a.sin(), c[2] + m * a.cos()], [size[0], size[1], span[1] - span[0]], [-a, 0.0, 0.0]);
}

/// A fan facing +x at `c`: a ring, a hub and five blades.
fn fan(b: &mut Builder, c: [f64; 3], r: f64, th: f64) {
    let minor = (0.08 * r).max(th / 2.0);
    b.torus(c, [1.0, 0.0, 0.0], r, minor);
    b.cylinder([c[0] - minor, c[1], c[2]], [c[0] + minor.max(th), c[1], c[2]], 0.35 * r);
    for k in 0..5 {
        radial(b, c, TAU * k as f64 / 5.0 + 0.3, [0.3 * r, 0.95 * r], [th, 0.35 * r]);
    }
}

/// Profile of a dome shell open at its mouth (height 0, radius `r`) and
/// closed at its crown (height `h`), wall `t`: a lamp head, a bell.
fn dome_profile(r: f64, h: f64, t: f64) -> Vec<(f64, f64)> {
    let quarter = |k: usize| FRAC_PI_2 * k as f64 / 6.0;
    let mut p: Vec<(f64, f64)> = (0..=6).map(|k| (r * quarter(k).cos(), h * quarter(k).sin())).collect();
    p.extend((0..=6).rev().map(|k| ((r - t) * quarter(k).cos(), (h - t) * quarter(k).sin())));
    p
}

/// A closed solid of stacked horizontal rings about the vertical axis through
/// `c`, each `[half length (x), half width (y), height, squareness]`
/// (squareness 2: an ellipse; larger: a squarer rounded rectangle); a ring of
/// zero size is one point on the axis. The rings run like a lathe profile:
/// outside going up, inside coming down for a vessel.
fn ring_stack(b: &mut Builder, c: [f64; 3], rings: &[[f64; 4]]) {
    const N: usize = 48;
    let mut vertices = Vec::new();
    let mut starts = Vec::new();
    for &[rx, ry, h, e] in rings {
        let point = rx <= 1e-12;
        starts.push((vertices.len() as u32, point));
        if point {
            vertices.push(Point3::new(c[0], c[1], c[2] + h));
            continue;
        }
        let f = |v: f64| v.signum() * v.abs().powf(2.0 / e);
        for i in 0..N {
            let (s, co) = (TAU * i as f64 / N as f64).sin_cos();
            vertices.push(Point3::new(c[0] + rx * f(co), c[1] + ry * f(s), c[2] + h));
        }
    }
    let triangles = super::build::stitch_rings(&starts, N);
    b.mesh(vertices, triangles);
}

/// How far a pillow's face rises at (u, v) in [-1, 1]²: 0 at the seam (and
/// on a flat flange `flange` of the half size wide), 1 in the middle.
fn bulge(u: f64, v: f64, flange: f64) -> f64 {
    let s = 1.0 - flange;
    let (u, v) = ((u / s).clamp(-1.0, 1.0), (v / s).clamp(-1.0, 1.0));
    ((1.0 - u * u) * (1.0 - v * v)).powf(0.4)
}

/// A pillow or cushion of full `size` centred at `pose`'s origin: top and
/// bottom faces bulging from a seam band `edge` (a fraction of the thickness)
/// thick to the full thickness in the middle, the sides pinched in at their
/// middles by `pinch` (a fraction), a flat flange by [`bulge`].
fn pillow_mesh(b: &mut Builder, pose: Isometry3<f64>, size: [f64; 3], edge: f64, pinch: f64, flange: f64) {
    const N: usize = 16;
    let [a, c, h] = [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0];
    let grid = |i: usize| -1.0 + 2.0 * i as f64 / N as f64;
    let mut vertices = Vec::new();
    for side in [1.0, -1.0] {
        for i in 0..=N {
            for j in 0..=N {
                let (u, v) = (grid(i), grid(j));
                let z = side * h * (edge + (1.0 - edge) * bulge(u, v, flange));
                let (x, y) = (a * u * (1.0 - pinch * (1.0 - v * v)), c * v * (1.0 - pinch * (1.0 - u * u)));
                vertices.push(pose * Point3::new(x, y, z));
            }
        }
    }
    let top = |i: usize, j: usize| (i * (N + 1) + j) as u32;
    let bot = |i: usize, j: usize| ((N + 1) * (N + 1) + i * (N + 1) + j) as u32;
    let mut triangles = Vec::new();
    for i in 0..N {
        for j in 0..N {
            triangles.push([top(i, j), top(i + 1, j), top(i + 1, j + 1)]);
            triangles.push([top(i, j), top(i + 1, j + 1), top(i, j + 1)]);
            triangles.push([bot(i, j), bot(i + 1, j + 1), bot(i + 1, j)]);
            triangles.push([bot(i, j), bot(i, j + 1), bot(i + 1, j + 1)]);
        }
    }
    // the seam band, walked counter-clockwise seen from above
    let mut ring: Vec<(usize, usize)> = (0..N).map(|i| (i, 0)).collect();
    ring.extend((0..N).map(|j| (N, j)));
    ring.extend((0..N).map(|i| (N - i, N)));
    ring.extend((0..N).map(|j| (0, N - j)));
    for (k, &p) in ring.iter().enumerate() {
        let q = ring[(k + 1) % ring.len()];
        triangles.push([bot(p.0, p.1), bot(q.0, q.1), top(q.0, q.1)]);
        triangles.push([bot(p.0, p.1), top(q.0, q.1), top(p.0, p.1)]);
    }
    b.mesh(vertices, triangles);
}

/// A plate with a round hole (a washer's front, a top loader's deck): the
/// rectangle of half sizes `half` (local u, v) less the circle `hole` =
/// [u, v, radius], `thickness` along local w, placed by `pose`.
fn holed_plate(b: &mut Builder, pose: Isometry3<f64>, half: [f64; 2], hole: [f64; 3], thickness: f64) {
    const N: usize = 32; // a multiple of 8, so the rectangle's corners are ring points
    let mut vertices = Vec::new();
    for w in [-thickness / 2.0, thickness / 2.0] {
        for k in 0..N {
            let (s, c) = (TAU * k as f64 / N as f64).sin_cos();
            let m = c.abs().max(s.abs());
            vertices.push(pose * Point3::new(half[0] * c / m, half[1] * s / m, w));
        }
        for k in 0..N {
            let (s, c) = (TAU * k as f64 / N as f64).sin_cos();
            vertices.push(pose * Point3::new(hole[0] + hole[2] * c, hole[1] + hole[2] * s, w));
        }
    }
    let n = N as u32;
    let (bo, bi, fo, fi) = (|k: u32| k % n, |k: u32| n + k % n, |k: u32| 2 * n + k % n, |k: u32| 3 * n + k % n);
    let mut triangles = Vec::new();
    for k in 0..n {
        let k1 = k + 1;
        triangles.extend([[fo(k), fo(k1), fi(k1)], [fo(k), fi(k1), fi(k)]]); // front, +w
        triangles.extend([[bo(k), bi(k1), bo(k1)], [bo(k), bi(k), bi(k1)]]); // back
        triangles.extend([[bo(k), bo(k1), fo(k1)], [bo(k), fo(k1), fo(k)]]); // outer edge
        triangles.extend([[bi(k), fi(k1), bi(k1)], [bi(k), fi(k), fi(k1)]]); // the hole's wall
    }
    b.mesh(vertices, triangles);
}

/// A flat wire rack (an oven shelf) centred at `c`: a frame and `n` wires
/// along x, wire radius `r`.
fn grid_rack(b: &mut Builder, c: [f64; 3], size: [f64; 2], r: f64, n: usize) {
    let [x, y, z] = c;
    let (hx, hy) = (size[0] / 2.0, size[1] / 2.0);
    for s in [-1.0, 1.0] {
        b.cylinder([x - hx, y + s * hy, z], [x + hx, y + s * hy, z], r);
        b.cylinder([x + s * hx, y - hy, z], [x + s * hx, y + hy, z], r);
    }
    for k in 1..=n {
        let yk = y - hy + 2.0 * hy * k as f64 / (n + 1) as f64;
        b.cylinder([x - hx, yk, z], [x + hx, yk, z], r);
    }
}

// --- generators --------------------------------------------------------------

/// Bathtub: a hollow basin (rounded-rectangle rings: outside up, a rim,
/// inside down to a floor), built in (square outside, an apron to the floor,
/// a raised inner floor) or freestanding (an oval with flared sides on four
/// claw feet or a plinth); a spout with two taps on the rim or a floor-standing
/// filler arching over it; a drain; grab bars by chance.
fn bathtub(b: &mut Builder) {
    let (a, w) = (b.r(1.5, 1.85) / 2.0, b.r(0.7, 0.85) / 2.0);
    let h = b.r(0.5, 0.62);
    let th = thin_limit([2.0 * a + 0.4, 2.0 * w, h + 0.35]);
    // the rim's inner half sizes, the inner floor's height and half sizes
    let (rim, floor_z, floor) = if b.chance(0.5) {
        let wall = b.r(0.06, 0.1);
        let floor_z = b.r(0.1, 0.16);
        let slope = b.r(0.05, 0.12); // the inside narrows towards the floor
        let (ia, iw) = (a - wall, w - wall);
        let fl = [ia - slope, iw - 0.6 * slope];
        ring_stack(
            b,
            [0.0; 3],
            &[
                [0.0, 0.0, 0.0, 2.0],
                [a, w, 0.0, 12.0],
                [a, w, h, 12.0],
                [ia, iw, h, 4.0],
                [fl[0], fl[1], floor_z, 4.0],
                [0.0, 0.0, floor_z, 4.0],
            ],
        );
        ([ia, iw], floor_z, fl)
    } else {
        let lift = b.r(0.08, 0.15);
        let e = b.r(2.0, 2.6);
        let t = b.r(0.03, 0.05);
        let (ba, bw) = (a * b.r(0.72, 0.85), w * b.r(0.7, 0.85));
        let ft = 1.5 * t;
        ring_stack(
            b,
            [0.0, 0.0, lift],
            &[
                [0.0, 0.0, 0.0, e],
                [ba, bw, 0.0, e],
                [a, w, h - lift, e],
                [a - t, w - t, h - lift, e],
                [ba - t, bw - t, ft, e],
                [0.0, 0.0, ft, e],
            ],
        );
        if b.chance(0.6) {
            // claw feet: a leg splayed out under each corner, a ball on the floor
            for (sx, sy) in CORNERS {
                let (x, y) = (sx * ba * 0.7, sy * bw * 0.6);
                let foot = [x * 1.12, y * 1.15, 0.035];
                b.cylinder([x, y, lift + 0.03], foot, 0.028);
                b.sphere(foot, 0.035);
            }
        } else {
            let (pa, pw) = (ba * 0.85, bw * 0.8);
            ring_stack(
                b,
                [0.0; 3],
                &[[0.0, 0.0, 0.0, e], [pa, pw, 0.0, e], [pa, pw, lift + 0.01, e], [0.0, 0.0, lift + 0.01, e]],
            );
        }
        ([a - t, w - t], lift + ft, [ba - t, bw - t])
    };
    let rim_x = (a + rim[0]) / 2.0; // the rim's middle at the foot end
    let pipe = 0.016_f64.max(th * 0.6);
    let grip = 0.016_f64.max(th);
    if b.chance(0.65) {
        // deck spout and two taps on the rim
        let (sh, reach) = (b.r(0.12, 0.2), b.r(0.12, 0.2));
        b.post(rim_x, 0.0, pipe, h - 0.01, h + sh);
        b.cylinder([rim_x + pipe, 0.0, h + sh], [rim_x - reach, 0.0, h + sh], pipe);
        b.cylinder([rim_x - reach, 0.0, h + sh + pipe], [rim_x - reach, 0.0, h + sh - 0.05], pipe * 0.9);
        let ty = b.r(0.1, 0.16).min(rim[1] * 0.7);
        for s in [-1.0, 1.0] {
            b.post(rim_x, s * ty, pipe, h - 0.01, h + 0.07);
            b.beam([rim_x - 0.035, s * ty, h + 0.075], [rim_x + 0.035, s * ty, h + 0.075], grip, grip);
        }
    } else {
        // floor-standing filler beside the foot end, arching over the rim
        let (x, top) = (a + b.r(0.1, 0.18), h + b.r(0.2, 0.35));
        let out = rim_x - b.r(0.1, 0.2);
        b.post(x, 0.0, 0.06, 0.0, grip);
        b.post(x, 0.0, pipe * 1.3, 0.0, top);
        b.cylinder([x + pipe, 0.0, top], [out, 0.0, top], pipe);
        b.cylinder([out, 0.0, top + pipe], [out, 0.0, top - 0.06], pipe);
        b.beam([x, 0.0, top * 0.6], [x, 0.08, top * 0.6], grip, grip);
    }
    b.post(floor[0] * 0.65, 0.0, 0.035, floor_z - 0.005, floor_z + th.max(0.012));
    if b.chance(0.4) {
        // grab bars on the long sides' rims
        let y = (w + rim[1]) / 2.0;
        for s in [-1.0, 1.0] {
            for x in [-0.15, 0.15] {
                b.post(x, s * y, pipe * 0.8, h - 0.01, h + 0.06);
            }
            b.cylinder([-0.17, s * y, h + 0.06], [0.17, s * y, h + 0.06], pipe);
        }
    }
}

/// Bed: a mattress on a deck of rails and slats, on legs or on a platform
/// base (with drawers by chance); a headboard (a panel, posts and slats, or
/// upholstered), a footboard by chance; one or two pillows and a duvet
/// hanging over the sides by chance. One in four is a bunk bed: two decks on
/// four posts, end boards, guard rails and a ladder.
fn bed(b: &mut Builder) {
    if b.chance(0.25) {
        return bunk_bed(b);
    }
    let len = b.r(1.95, 2.15);
    let wid = [0.95, 1.4, 1.6, 1.8][b.int(0, 3)] + b.r(0.0, 0.1);
    let deck_z = b.r(0.28, 0.42); // top of the rails
    let head_h = deck_z + b.r(0.5, 0.9);
    let th = thin_limit([len + 0.2, wid + 0.1, head_h]);
    let rt = b.r(0.03, 0.05).max(th);
    if b.chance(0.3) {
        // platform base set back from the deck's edges
        let inset = b.r(0.03, 0.08);
        let base_h = deck_z - 0.1;
        b.cuboid([0.0, 0.0, base_h / 2.0], [len - 2.0 * inset, wid - 2.0 * inset, base_h]);
        if b.chance(0.5) {
            let y = -wid / 2.0 + inset;
            for s in [-1.0, 1.0] {
                let x = s * len / 4.0;
                b.cuboid([x, y - 0.01, base_h * 0.5], [len / 2.0 - 0.06, 0.02_f64.max(th), base_h * 0.7]);
                b.cylinder([x, y - 0.02, base_h * 0.55], [x, y - 0.05, base_h * 0.55], 0.015_f64.max(th));
            }
        }
    } else {
        let leg = b.r(0.05, 0.08).max(th);
        let round = b.chance(0.5);
        let mut at: Vec<(f64, f64)> =
            CORNERS.iter().map(|&(sx, sy)| (sx * (len - leg) / 2.0, sy * (wid - leg) / 2.0)).collect();
        if wid > 1.3 {
            // a centre rail and its legs carry a wide deck
            at.extend([(-len / 4.0, 0.0), (len / 4.0, 0.0)]);
            b.cuboid([0.0, 0.0, deck_z - 0.12], [len - 2.0 * rt, rt, 0.08]);
        }
        for (x, y) in at {
            if round {
                b.post(x, y, leg / 2.0, 0.0, deck_z - 0.02);
            } else {
                b.cuboid([x, y, (deck_z - 0.02) / 2.0], [leg, leg, deck_z - 0.02]);
            }
        }
    }
    let top = bed_deck(b, [len, wid], deck_z, rt, th);
    let np = if wid > 1.2 { 2 } else { 1 };
    bed_pillows(b, [len, wid], top, rt, np);
    let footboard = b.chance(0.45);
    if b.chance(0.6) {
        // duvet over the foot part, hanging down the sides (and the foot)
        let (x0, x1) = (-len / 2.0 + len * b.r(0.3, 0.45), len / 2.0 + 0.02);
        let (dt, drop) = (b.r(0.04, 0.07).max(th), b.r(0.15, 0.25));
        let half = wid / 2.0 - rt + 0.03;
        b.cuboid([(x0 + x1) / 2.0, 0.0, top + dt / 2.0], [x1 - x0, 2.0 * half, dt]);
        for s in [-1.0, 1.0] {
            b.cuboid([(x0 + x1) / 2.0, s * (half - dt / 2.0), top - drop / 2.0], [x1 - x0, dt, drop]);
        }
        if !footboard {
            b.cuboid([x1 - dt / 2.0, 0.0, top - drop / 2.0], [dt, 2.0 * half, drop]);
        }
    }
    // headboard at -x
    let ht = b.r(0.04, 0.08).max(th);
    let hx = -len / 2.0 - ht / 2.0;
    match b.int(0, 2) {
        0 => b.cuboid([hx, 0.0, head_h / 2.0], [ht, wid + 0.04, head_h]),
        1 => {
            let p = b.r(0.06, 0.09);
            for s in [-1.0, 1.0] {
                b.cuboid([hx, s * (wid / 2.0 + 0.02 - p / 2.0), (head_h + 0.04) / 2.0], [p, p, head_h + 0.04]);
            }
            let span = wid + 0.04 - 2.0 * p;
            b.cuboid([hx, 0.0, head_h - 0.05], [ht, span, 0.1]);
            b.cuboid([hx, 0.0, deck_z + 0.03], [ht, span, 0.08]);
            let n = b.int(3, 7);
            for k in 0..n {
                let y = -span / 2.0 + span * (k as f64 + 0.5) / n as f64;
                b.cuboid([hx, y, (deck_z + head_h) / 2.0], [ht * 0.6, 0.05, head_h - deck_z - 0.1]);
            }
        }
        _ => {
            // upholstered: a cushion standing on a board on two legs
            b.cuboid([hx - ht / 2.0, 0.0, head_h / 2.0], [ht, wid + 0.04, head_h]);
            let ch = head_h - deck_z + 0.05;
            let pose = pose([hx + 0.04, 0.0, deck_z - 0.05 + ch / 2.0], [0.0, FRAC_PI_2, 0.0]);
            pillow_mesh(b, pose, [ch, wid + 0.02, 0.12], 0.35, 0.02, 0.0);
        }
    }
    if footboard {
        let fh = deck_z + b.r(0.05, 0.35);
        b.cuboid([len / 2.0 + ht / 2.0, 0.0, fh / 2.0], [ht, wid + 0.04, fh]);
    }
}

/// A bed's deck: four rails whose tops are at `z`, slats across them and a
/// mattress on the slats; returns the mattress's top.
fn bed_deck(b: &mut Builder, size: [f64; 2], z: f64, rt: f64, th: f64) -> f64 {
    let [len, wid] = size;
    let rh = (4.0 * rt).max(0.14);
    for s in [-1.0, 1.0] {
        b.cuboid([0.0, s * (wid - rt) / 2.0, z - rh / 2.0], [len, rt, rh]);
        b.cuboid([s * (len - rt) / 2.0, 0.0, z - rh / 2.0], [rt, wid - 2.0 * rt, rh]);
    }
    let slat_z = z - 0.6 * rh; // the slats' tops
    let st = 0.025_f64.max(th);
    let n = 7;
    for k in 0..n {
        let x = -len / 2.0 + rt + (len - 2.0 * rt) * (k as f64 + 0.5) / n as f64;
        b.cuboid([x, 0.0, slat_z - st / 2.0], [0.08, wid - 2.0 * rt, st]);
    }
    let mt = b.r(0.18, 0.28);
    b.cuboid([0.0, 0.0, slat_z + mt / 2.0], [len - 2.0 * rt - 0.01, wid - 2.0 * rt - 0.01, mt]);
    slat_z + mt
}

/// `n` pillows side by side at the head end (-x) of a mattress whose top is `top`.
fn bed_pillows(b: &mut Builder, size: [f64; 2], top: f64, rt: f64, n: usize) {
    let [len, wid] = size;
    let (pl, pt) = (b.r(0.35, 0.45), b.r(0.12, 0.18));
    let pw = ((wid - 2.0 * rt) / n as f64 - 0.05).min(0.75);
    for k in 0..n {
        let y = -wid / 2.0 + rt + (k as f64 + 0.5) * (wid - 2.0 * rt) / n as f64;
        let at = [-len / 2.0 + rt + 0.05 + pl / 2.0, y, top + pt / 2.0 - 0.02];
        pillow_mesh(b, pose(at, [0.0, 0.0, 0.0]), [pl, pw, pt], 0.2, 0.08, 0.0);
    }
}

/// Bunk bed: two decks on four posts, end boards, guard rails round the top
/// deck and a ladder at the front.
fn bunk_bed(b: &mut Builder) {
    let (len, wid) = (b.r(1.95, 2.05), b.r(0.9, 1.0));
    let top = b.r(1.6, 1.8);
    let th = thin_limit([len, wid + 0.3, top]);
    let p = b.r(0.06, 0.08);
    let rt = b.r(0.035, 0.05).max(th);
    let low = b.r(0.3, 0.4);
    let high = low + b.r(0.85, 0.95);
    for (sx, sy) in CORNERS {
        b.cuboid([sx * (len - p) / 2.0, sy * (wid - p) / 2.0, top / 2.0], [p, p, top]);
    }
    for z in [low, high] {
        let mattress = bed_deck(b, [len, wid], z, rt, th);
        bed_pillows(b, [len, wid], mattress, rt, 1);
    }
    // boards between the end posts
    for sx in [-1.0, 1.0] {
        let x = sx * (len - p) / 2.0;
        b.cuboid([x, 0.0, top - 0.15], [rt, wid - p, 0.2]);
        b.cuboid([x, 0.0, low + 0.3], [rt, wid - p, 0.2]);
    }
    // guard rails, the front one stopping at the ladder
    let gz = high + b.r(0.25, 0.32);
    b.cuboid([0.0, (wid - p) / 2.0, gz], [len - p, rt, 0.08]);
    let ladder_x = len / 2.0 - p - b.r(0.25, 0.35);
    let lw = 0.4;
    let x0 = -len / 2.0 + p / 2.0;
    let x1 = ladder_x - lw / 2.0 - 0.02;
    b.cuboid([(x0 + x1) / 2.0, -(wid - p) / 2.0, gz], [x1 - x0, rt, 0.08]);
    // ladder: two stiles leaning on the top deck, rungs between
    let foot_y = -wid / 2.0 - b.r(0.15, 0.3);
    let stile = 0.04_f64.max(th);
    let (zt, yt) = (gz + 0.05, -wid / 2.0);
    for s in [-1.0, 1.0] {
        let x = ladder_x + s * lw / 2.0;
        b.beam([x, foot_y, 0.03], [x, yt, zt], stile, 0.05);
    }
    let n = b.int(4, 5);
    for k in 1..=n {
        let f = k as f64 / (n + 1) as f64;
        let (y, z) = (foot_y + (yt - foot_y) * f, zt * f);
        b.cylinder([ladder_x - lw / 2.0, y, z], [ladder_x + lw / 2.0, y, z], 0.018_f64.max(th * 0.55));
    }
}

/// Bench: a park bench (slatted seat and back on two or three cast side
/// frames, armrests by chance), a backless plank bench (on splayed legs with
/// stretchers, or on two slab trestles with an arched cut-out), or a stone
/// bench (a thick slab on two or three blocks).
fn bench(b: &mut Builder) {
    match b.int(0, 2) {
        0 => park_bench(b),
        1 => plank_bench(b),
        _ => slab_bench(b),
    }
}

fn park_bench(b: &mut Builder) {
    let len = b.r(1.2, 1.9);
    let d = b.r(0.42, 0.55);
    let sh = b.r(0.4, 0.46);
    let bh = b.r(0.35, 0.5);
    let lean = b.r(0.08, 0.2); // the back's top leans this far behind its foot
    let th = thin_limit([len, d + 0.05, sh + bh]);
    let ft = b.r(0.04, 0.07).max(th);
    let lw = b.r(0.045, 0.065);
    // side frame in (y, z), front at -y: front leg, seat rail, rear leg rising to the back
    let (yf, yr) = (-d / 2.0, d / 2.0 - lean);
    let frame = [
        [yf - 0.02, 0.0],
        [yf + lw, 0.0],
        [yf + lw, sh - 2.0 * lw],
        [yr - lw, sh - 2.0 * lw],
        [yr - lw, 0.0],
        [yr + 0.02, 0.0],
        [yr, sh - lw],
        [yr + lean, sh + bh],
        [yr + lean - lw, sh + bh],
        [yr - 1.2 * lw, sh],
        [yf, sh],
    ];
    let n_frames = if len > 1.6 { 3 } else { 2 };
    let fx = len / 2.0 - 0.12;
    for k in 0..n_frames {
        b.prism(&frame, ft, yz_plane(-fx + 2.0 * fx * k as f64 / (n_frames - 1) as f64));
    }
    let st = 0.03_f64.max(th);
    let n = b.int(3, 6);
    let pitch = (yr - yf) / n as f64;
    for k in 0..n {
        b.cuboid([0.0, yf + (k as f64 + 0.5) * pitch, sh + st / 2.0], [len, pitch * 0.78, st]);
    }
    // back slats across the sloping uprights
    let tilt = (lean + 0.2 * lw).atan2(bh);
    let (y0, z0) = (yr - 1.2 * lw, sh);
    let nb = b.int(2, 4);
    let bw = b.r(0.06, 0.1).min(bh / nb as f64 * 0.8);
    for k in 0..nb {
        let f = 0.3 + 0.6 * k as f64 / (nb - 1).max(1) as f64;
        let (y, z) = (y0 + f * bh * tilt.tan() - st / 2.0 * tilt.cos(), z0 + f * bh + st / 2.0 * tilt.sin());
        b.cuboid_rot([0.0, y, z], [len, st, bw], [-tilt, 0.0, 0.0]);
    }
    if b.chance(0.6) {
        let az = sh + b.r(0.2, 0.26);
        for s in [-1.0, 1.0] {
            b.beam([s * fx, yr + lean * (az - sh) / bh, az], [s * fx, yf - 0.03, az], ft, 0.04);
            b.cuboid([s * fx, yf + lw / 2.0, (sh + az) / 2.0], [ft, lw * 0.8, az - sh]);
        }
    }
}

fn plank_bench(b: &mut Builder) {
    let (len, d, h) = (b.r(0.9, 1.8), b.r(0.28, 0.4), b.r(0.42, 0.48));
    let t = b.r(0.04, 0.07);
    let th = thin_limit([len, d + 0.15, h]);
    b.cuboid([0.0, 0.0, h - t / 2.0], [len, d, t]);
    let under = h - t;
    if b.chance(0.5) {
        // four splayed legs, a stretcher across each end and one along
        let (lx, ly) = (len / 2.0 - b.r(0.08, 0.18), d / 2.0 - 0.05);
        let splay = b.r(0.03, 0.08);
        let lg = b.r(0.04, 0.06).max(th);
        for (sx, sy) in CORNERS {
            b.beam([sx * (lx + splay), sy * (ly + 0.7 * splay), lg / 2.0], [sx * lx, sy * ly, under + 0.01], lg, lg);
        }
        let sz = b.r(0.12, 0.2);
        let f = 1.0 - sz / under; // how far out the legs are at the stretchers
        for sx in [-1.0, 1.0] {
            b.cuboid([sx * (lx + splay * f), 0.0, sz], [lg * 0.8, 2.0 * (ly + 0.7 * splay * f), lg * 0.7]);
        }
        b.cuboid([0.0, 0.0, sz], [2.0 * lx, lg * 0.7, lg * 0.7]);
    } else {
        // two slab trestles with an arched cut-out, a stretcher under the seat
        let st = b.r(0.04, 0.07).max(th);
        let x = len / 2.0 - b.r(0.1, 0.2);
        let half = d / 2.0 - 0.02;
        let (inner, arch_h) = (half * b.r(0.4, 0.65), under * b.r(0.3, 0.55));
        let mut outline = vec![[-half, 0.0], [-inner, 0.0]];
        outline.extend((1..8).map(|k| {
            let a = PI * k as f64 / 8.0;
            [-inner * a.cos(), arch_h * a.sin()]
        }));
        outline.extend([[inner, 0.0], [half, 0.0], [half, under], [-half, under]]);
        for sx in [-1.0, 1.0] {
            b.prism(&outline, st, yz_plane(sx * x));
        }
        b.cuboid([0.0, 0.0, under - 0.06], [2.0 * x, 0.05_f64.max(th), 0.08]);
    }
}

fn slab_bench(b: &mut Builder) {
    let (len, d, h) = (b.r(1.2, 2.2), b.r(0.35, 0.5), b.r(0.4, 0.48));
    let t = b.r(0.08, 0.12);
    b.cuboid([0.0, 0.0, h - t / 2.0], [len, d, t]);
    let n = if len > 1.8 { 3 } else { 2 };
    let (bw, inset) = (b.r(0.1, 0.2), b.r(0.1, 0.25));
    let bd = d * b.r(0.7, 0.95);
    for k in 0..n {
        let x = -(len / 2.0 - inset) + (len - 2.0 * inset) * k as f64 / (n - 1) as f64;
        b.cuboid([x, 0.0, (h - t) / 2.0], [bw, bd, h - t]);
    }
    if b.chance(0.4) {
        // a backrest slab on two blocks behind the seat
        let (bt, bh) = (b.r(0.06, 0.1), b.r(0.3, 0.45));
        b.cuboid([0.0, d / 2.0 + bt / 2.0, h + bh / 2.0 - 0.05], [len, bt, bh + 0.1]);
        for s in [-1.0, 1.0] {
            b.cuboid([s * (len / 2.0 - inset), d / 2.0 + bt / 2.0, (h - 0.05) / 2.0], [bw, bt, h - 0.05]);
        }
    }
}

/// A shelf space for books: its back face x, its y span, its floor z, its
/// clear height and depth.
struct Space {
    x: f64,
    y: [f64; 2],
    z: f64,
    h: f64,
    d: f64,
}

/// Books on a shelf space: runs of similar books (one block each), then a
/// book leaning on the last run or a lying stack by chance.
fn books(b: &mut Builder, s: &Space, th: f64) {
    let mut y = s.y[0] + b.r(0.0, 0.05);
    let end = s.y[0] + (s.y[1] - s.y[0]) * b.r(0.5, 1.0);
    let (mut count, mut last_h) = (0, 0.0);
    let bd = (s.d * b.r(0.6, 0.9)).max(th);
    while count < 5 {
        let bw = b.r(0.05, 0.16).max(th);
        if y + bw > end {
            break;
        }
        let bh = (s.h * b.r(0.55, 0.88)).max(th);
        b.cuboid([s.x + bd / 2.0, y + bw / 2.0, s.z + bh / 2.0], [bd, bw, bh]);
        y += bw + if b.chance(0.3) { b.r(0.005, 0.03) } else { 0.0 };
        last_h = bh;
        count += 1;
    }
    if count == 0 {
        return;
    }
    if b.chance(0.5) {
        // leaning on the last run, its top against that run's side
        let (bh, bw, a) = ((s.h * b.r(0.6, 0.85)).min(last_h), b.r(0.025, 0.04).max(th), b.r(0.2, 0.45));
        let cy = y + bh / 2.0 * a.sin() + bw / 2.0 * a.cos();
        if cy + bh / 2.0 * a.sin() + bw / 2.0 * a.cos() < s.y[1] {
            let cz = s.z + bh / 2.0 * a.cos() + bw / 2.0 * a.sin();
            b.cuboid_rot([s.x + bd / 2.0, cy, cz], [bd, bw, bh], [a, 0.0, 0.0]);
        }
    } else if s.y[1] - y > 0.3 && b.chance(0.6) {
        let (bl, sh) = (b.r(0.18, 0.24), b.r(0.04, 0.1).min(s.h * 0.5).max(th));
        b.cuboid([s.x + bd / 2.0, y + 0.03 + bl / 2.0, s.z + sh / 2.0], [bd, bl, sh]);
    }
}

/// Bookshelf: an open-fronted carcass of sides, top, bottom and a back (or an
/// open back) on a plinth or short legs; two to six shelf spaces in one or two
/// bays; rows of books on most shelves (upright runs, a leaning book, a lying
/// stack).
fn bookshelf(b: &mut Builder) {
    let (h, w, d) = (b.r(0.8, 2.0), b.r(0.6, 1.2), b.r(0.25, 0.4));
    let th = thin_limit([d, w, h]);
    let t = b.r(0.018, 0.03).max(th);
    let base = b.r(0.05, 0.1);
    if b.chance(0.5) {
        b.cuboid([0.02, 0.0, base / 2.0], [d - 0.04, w - 2.0 * t, base]);
    } else {
        for (sx, sy) in CORNERS {
            b.post(sx * (d / 2.0 - 0.04), sy * (w / 2.0 - 0.04), 0.02_f64.max(th), 0.0, base + 0.01);
        }
    }
    let back = b.chance(0.75);
    let body_h = h - base;
    front_open_carcass(b, [0.0, 0.0, base + body_h / 2.0], [d, w, body_h], t, back);
    let x_back = -d / 2.0 + if back { t } else { 0.0 };
    let bays = if w > 0.8 && b.chance(0.5) { 2 } else { 1 };
    if bays == 2 {
        b.cuboid([(x_back + d / 2.0) / 2.0, 0.0, base + body_h / 2.0], [d / 2.0 - x_back, t, body_h - 2.0 * t]);
    }
    let inner = body_h - 2.0 * t;
    let gaps = (inner / b.r(0.28, 0.4)).round().clamp(2.0, 6.0) as usize;
    let sp = inner / gaps as f64;
    for k in 1..gaps {
        b.cuboid([(x_back + d / 2.0) / 2.0, 0.0, base + t + k as f64 * sp], [d / 2.0 - x_back, w - 2.0 * t, t]);
    }
    let bay_w = (w - 2.0 * t - (bays - 1) as f64 * t) / bays as f64;
    for k in 0..gaps {
        for j in 0..bays {
            if !b.chance(0.7) {
                continue;
            }
            let floor = base + t + k as f64 * sp + if k > 0 { t / 2.0 } else { 0.0 };
            let y0 = -w / 2.0 + t + j as f64 * (bay_w + t);
            let space = Space { x: x_back, y: [y0, y0 + bay_w], z: floor, h: sp - t, d: d / 2.0 - x_back };
            books(b, &space, th);
        }
    }
}

/// Cabinet: a carcass with one to three shelves (jars on one by chance)
/// behind one or two hinged doors (one swung open by a drawn angle, or all
/// closed), knobs or bar pulls, a row of one or two drawers at the top by
/// chance, on legs or a plinth, under a top that overhangs by chance.
fn cabinet(b: &mut Builder) {
    let (h, w, d) = (b.r(0.7, 1.9), b.r(0.5, 1.2), b.r(0.35, 0.6));
    let th = thin_limit([d + w, w, h]);
    let t = b.r(0.018, 0.025).max(th);
    let legs = b.chance(0.5);
    let z0 = if legs { b.r(0.1, 0.18) } else { b.r(0.06, 0.1) };
    if legs {
        let lr = b.r(0.015, 0.025).max(th / 2.0);
        for (sx, sy) in CORNERS {
            b.frustum(
                [sx * (d / 2.0 - 0.04), sy * (w / 2.0 - 0.04), 0.0],
                [sx * (d / 2.0 - 0.04), sy * (w / 2.0 - 0.04), z0 + 0.01],
                lr * 0.7,
                lr,
            );
        }
    } else {
        b.cuboid([-0.02, 0.0, z0 / 2.0], [d - 0.04, w - 0.02, z0]);
    }
    let body_h = h - z0;
    front_open_carcass(b, [0.0, 0.0, z0 + body_h / 2.0], [d, w, body_h], t, true);
    if b.chance(0.4) {
        let tt = 0.025_f64.max(th);
        b.cuboid([0.015, 0.0, h + tt / 2.0], [d + 0.03, w + 0.04, tt]);
    }
    let knobs = b.chance(0.5);
    let pr = 0.012_f64.max(th);
    let bar_r = 0.006_f64.max(th * 0.55);
    let mut door_top = h - t;
    if h > 0.8 && b.chance(0.4) {
        // a row of drawers over a divider
        let dh = b.r(0.12, 0.2);
        let zd = h - t - dh;
        b.cuboid([0.0, 0.0, zd], [d - t, w - 2.0 * t, t]);
        let n = if w > 0.8 { 2 } else { 1 };
        for k in 0..n {
            let yc = -w / 2.0 + (k as f64 + 0.5) * w / n as f64;
            let zc = zd + (dh + t / 2.0) / 2.0;
            b.cuboid([d / 2.0 + 0.01, yc, zc], [0.02_f64.max(th), w / n as f64 - 0.006, dh - 0.006]);
            if knobs {
                knob(b, &WORLD, [d / 2.0 + 0.02, yc, zc], pr);
            } else {
                bar(b, &WORLD, [d / 2.0 + 0.02, yc - 0.06, zc], [d / 2.0 + 0.02, yc + 0.06, zc], bar_r, 0.03);
            }
        }
        door_top = zd - t / 2.0;
    }
    let shelves = b.int(1, 3);
    let span = door_top - z0 - t;
    for k in 1..=shelves {
        b.cuboid([t / 2.0, 0.0, z0 + t + span * k as f64 / (shelves + 1) as f64], [d - t, w - 2.0 * t, t]);
    }
    if b.chance(0.5) {
        // jars on the lowest shelf
        let z = z0 + t + span / (shelves + 1) as f64 + t / 2.0;
        let jh = (span / (shelves + 1) as f64 * 0.6).min(0.2);
        for k in 0..b.int(1, 3) {
            let (r, top) = (b.r(0.03, 0.05), z + jh * b.r(0.6, 1.0));
            b.post(-d / 4.0 + 0.08 * k as f64, -w / 2.0 + t + 0.08 + 0.14 * k as f64, r, z, top);
        }
    }
    // doors hinged at their outer edges; one open by chance
    let n_doors = if w > 0.7 { 2 } else { 1 };
    let dw = w / n_doors as f64 - 0.004;
    let dh = door_top - z0 - 0.006;
    let dt = 0.02_f64.max(th);
    let open = if b.chance(0.75) { b.int(0, n_doors - 1) } else { n_doors };
    let angle = b.r(0.5, 1.9);
    let pz = if h < 1.0 { dh * 0.3 } else { 0.0 };
    for k in 0..n_doors {
        let side = if k == 0 { 1.0 } else { -1.0 };
        let yaw = if k == open { side * angle } else { 0.0 };
        let f = Frame { o: [d / 2.0, side * w / 2.0, z0 + 0.003 + dh / 2.0], rpy: [0.0, 0.0, yaw] };
        f.cuboid(b, [dt / 2.0, -side * dw / 2.0, 0.0], [dt, dw, dh]);
        let py = -side * (dw - 0.05);
        if knobs {
            knob(b, &f, [dt, py, pz], pr);
        } else {
            bar(b, &f, [dt, py, pz - 0.08], [dt, py, pz + 0.08], bar_r, 0.03);
        }
    }
}

/// Dishwasher: a tub open at the front in a box body over a toe kick, a door
/// hinged at the bottom (closed, or dropped open flat with the lower basket
/// rolled out over it); two or three wire baskets (rails, tines), a spray
/// arm, buttons along the door's top, a bar pull or a pocket lip, a
/// detergent cup inside the door.
fn dishwasher(b: &mut Builder) {
    let (w, d, h) = (b.r(0.58, 0.61), b.r(0.56, 0.62), b.r(0.82, 0.87));
    let open = b.chance(0.6);
    let th = thin_limit([if open { 2.0 * d } else { d }, w, h]);
    let t = b.r(0.012, 0.02).max(th);
    let kick = b.r(0.08, 0.12);
    let dt = b.r(0.05, 0.07);
    let body_d = d - dt;
    let bx = -dt / 2.0; // the body's centre x
    front_open_carcass(b, [bx, 0.0, (kick + h) / 2.0], [body_d, w, h - kick], t, true);
    for s in [-1.0, 1.0] {
        b.cuboid([bx, s * (w - t) / 2.0, kick / 2.0], [body_d, t, kick]);
    }
    b.cuboid([body_d / 2.0 + bx - 0.04, 0.0, kick / 2.0], [t, w - 2.0 * t, kick]);
    // baskets: the lower one rolls out onto the open door
    let r = 0.004_f64.max(th * 0.6);
    let (bd, bw) = (body_d - 2.0 * t - 0.03, w - 2.0 * t - 0.03);
    let slide = if open { body_d * 0.6 } else { 0.0 };
    let z_low = kick + t + 0.05;
    let low_h = b.r(0.15, 0.2);
    basket(b, [bx + slide, 0.0, z_low], [bd, bw, low_h], r, 4);
    basket(b, [bx, 0.0, kick + (h - kick) * 0.52], [bd, bw, 0.12], r, 0);
    if b.chance(0.5) {
        basket(b, [bx, 0.0, h - t - 0.06], [bd, bw, 0.04], r, 0);
    }
    // spray arm under the lower basket
    b.post(bx, 0.0, 0.015, kick + t, kick + t + 0.03);
    b.beam([bx, -bw * 0.4, kick + t + 0.03], [bx, bw * 0.4, kick + t + 0.03], 0.03, 0.015_f64.max(th));
    // door: hinged at the bottom front edge; local z up the closed door
    let door_h = h - kick;
    // (open it stops a little short of flat, so that its handle clears the floor)
    let f = Frame { o: [d / 2.0 - dt, 0.0, kick], rpy: [0.0, if open { 1.4 } else { 0.0 }, 0.0] };
    f.cuboid(b, [dt / 2.0, 0.0, door_h / 2.0], [dt, w, door_h]);
    f.cuboid(b, [-0.01, w * 0.15, door_h * 0.55], [0.02_f64.max(th), 0.1, 0.08]);
    let n = b.int(3, 5);
    for k in 0..n {
        let y = -w * 0.35 + w * 0.2 * k as f64 / (n - 1) as f64;
        f.cuboid(b, [dt + 0.004, y, door_h - 0.03], [0.008_f64.max(th), 0.03, 0.015_f64.max(th)]);
    }
    if b.chance(0.5) {
        bar(b, &f, [dt, -w * 0.3, door_h - 0.08], [dt, w * 0.3, door_h - 0.08], 0.008_f64.max(th * 0.55), 0.03);
    } else {
        f.cuboid(b, [dt + 0.01, 0.0, door_h - 0.07], [0.02_f64.max(th), w * 0.4, 0.02_f64.max(th)]);
    }
}

/// A wire basket whose bottom is centred at `c`: a bottom frame, two cross
/// wires, corner posts and a top frame of wire radius `r`, and `tines` rows of
/// four tines across.
fn basket(b: &mut Builder, c: [f64; 3], size: [f64; 3], r: f64, tines: usize) {
    let [x, y, z] = c;
    let (hx, hy, h) = (size[0] / 2.0, size[1] / 2.0, size[2]);
    for zz in [z, z + h] {
        for s in [-1.0, 1.0] {
            b.cylinder([x - hx, y + s * hy, zz], [x + hx, y + s * hy, zz], r);
            b.cylinder([x + s * hx, y - hy, zz], [x + s * hx, y + hy, zz], r);
        }
    }
    for (sx, sy) in CORNERS {
        b.cylinder([x + sx * hx, y + sy * hy, z], [x + sx * hx, y + sy * hy, z + h], r);
    }
    for s in [-1.0, 1.0] {
        b.cylinder([x + s * hx / 3.0, y - hy, z], [x + s * hx / 3.0, y + hy, z], r);
    }
    for k in 0..tines {
        let xk = x - hx + 2.0 * hx * (k as f64 + 0.5) / tines as f64;
        for j in 0..4 {
            let yj = y - hy + 2.0 * hy * (j as f64 + 0.5) / 4.0;
            b.cylinder([xk, yj, z], [xk, yj, z + h * 0.7], r);
        }
    }
}

/// Filing cabinet: a steel carcass of two to five stacked drawers (vertical)
/// or two or three wide ones (lateral), each front with a bar or cup pull and
/// a label holder; one drawer pulled out by chance (an open-topped box with
/// bundles of hanging folders); a lock at the top; on a plinth or castors.
fn file_cabinet(b: &mut Builder) {
    let lateral = b.chance(0.3);
    let n = if lateral { b.int(2, 3) } else { b.int(2, 5) };
    let (w, d, dh) = if lateral {
        (b.r(0.76, 1.07), b.r(0.45, 0.5), b.r(0.33, 0.4))
    } else {
        (b.r(0.38, 0.47), b.r(0.6, 0.72), b.r(0.28, 0.33))
    };
    let castors = b.chance(0.35);
    let base = if castors { b.r(0.06, 0.09) } else { b.r(0.03, 0.06) };
    let h = base + n as f64 * dh + 0.02;
    let pulled = if b.chance(0.7) { b.int(0, n - 1) } else { n };
    let out = d * b.r(0.5, 0.8);
    let th = thin_limit([d + if pulled < n { out } else { 0.0 }, w, h]);
    let t = 0.012_f64.max(th);
    front_open_carcass(b, [0.0, 0.0, (base + h) / 2.0], [d, w, h - base], t, true);
    if castors {
        for (sx, sy) in CORNERS {
            let (x, y) = (sx * (d / 2.0 - 0.06), sy * (w / 2.0 - 0.05));
            b.post(x, y, 0.008_f64.max(th / 2.0), base - 0.02, base + 0.005);
            b.cylinder([x, y - 0.012, 0.025], [x, y + 0.012, 0.025], 0.025);
        }
    } else {
        b.cuboid([0.0, 0.0, base / 2.0 + 0.002], [d - 0.04, w - 0.03, base + 0.004]);
    }
    let bar_pull = b.chance(0.6);
    let slot = (h - base - 2.0 * t) / n as f64;
    let fh = slot - 0.006;
    let ft = 0.02_f64.max(th);
    for k in 0..n {
        let zc = base + t + (k as f64 + 0.5) * slot;
        let dx = if k == pulled { out } else { 0.0 };
        let f = Frame { o: [d / 2.0 + dx, 0.0, zc], rpy: [0.0; 3] };
        f.cuboid(b, [ft / 2.0, 0.0, 0.0], [ft, w - 0.008, fh]);
        let pw = if lateral { 0.2 } else { 0.12 };
        if bar_pull {
            bar(b, &f, [ft, -pw / 2.0, fh * 0.1], [ft, pw / 2.0, fh * 0.1], 0.006_f64.max(th * 0.55), 0.03);
        } else {
            f.cuboid(b, [ft + 0.012, 0.0, fh * 0.1], [0.024_f64.max(th), pw, 0.02_f64.max(th)]);
        }
        f.cuboid(b, [ft + 0.003, 0.0, fh * 0.3], [0.006_f64.max(th), 0.08, 0.03_f64.max(th)]);
        if dx > 0.0 {
            // the drawer's body and bundles of hanging folders in it
            let (bd, bw, bh) = (d - 0.05, w - 2.0 * t - 0.01, fh - 0.04);
            tray(b, &f, [-bd / 2.0, 0.0, -0.02], [bd, bw, bh], t);
            let folders = b.int(3, 6);
            for j in 0..folders {
                let x = -bd + 0.04 + (bd - 0.08) * (j as f64 + 0.5) / folders as f64;
                let (ht, ft) = (bh * b.r(0.7, 0.9), b.r(0.02, 0.05).max(th));
                f.cuboid(b, [x, 0.0, -0.02 - bh / 2.0 + t + ht / 2.0], [ft, bw - 0.04, ht]);
            }
        }
    }
    b.cylinder(
        [d / 2.0, w * 0.35, h - 0.025],
        [d / 2.0 + 0.012_f64.max(th), w * 0.35, h - 0.025],
        0.01_f64.max(th / 2.0),
    );
}

/// Lamp: a floor or table lamp (a round, square or tripod base; a straight
/// stem, or a turned body; a hollow cone, drum or bowl shade over a bulb, on
/// spokes) or a desk lamp (a base, a jointed arm of two segments of one or
/// two rods with a spring, a dome or cone head aimed down); a pull chain by
/// chance.
fn lamp(b: &mut Builder) {
    if b.chance(0.35) {
        desk_lamp(b)
    } else {
        standing_lamp(b)
    }
}

fn standing_lamp(b: &mut Builder) {
    let floor = b.chance(0.5);
    let h = if floor { b.r(1.3, 1.7) } else { b.r(0.35, 0.6) }; // top of the stem
    let sr = if floor { b.r(0.18, 0.28) } else { b.r(0.1, 0.2) }; // shade radius
    let sh = sr * b.r(0.7, 1.1);
    let th = thin_limit([2.0 * sr, 2.0 * sr, h + sh]);
    let base_r = if floor { b.r(0.14, 0.22) } else { b.r(0.07, 0.12) };
    let rod = if floor { 0.012 } else { 0.01_f64 }.max(th * 0.55);
    let base_top = match b.int(0, 2) {
        0 => {
            let bt = b.r(0.02, 0.05).max(th);
            b.post(0.0, 0.0, base_r, 0.0, bt);
            bt
        }
        1 => {
            let bt = b.r(0.02, 0.05).max(th);
            b.cuboid([0.0, 0.0, bt / 2.0], [1.8 * base_r, 1.8 * base_r, bt]);
            bt
        }
        _ => {
            // tripod: three legs splayed from a hub on the stem
            let hub = h * b.r(0.2, 0.35);
            let lg = (rod * 1.6).max(th);
            for k in 0..3 {
                let a = TAU * k as f64 / 3.0 + 0.3;
                b.beam([0.0, 0.0, hub], [1.5 * base_r * a.cos(), 1.5 * base_r * a.sin(), lg / 2.0], lg, lg);
            }
            hub
        }
    };
    if !floor && b.chance(0.5) {
        // a turned vase body with a short neck
        let (vr, vh) = (b.r(0.05, 0.1), (h - base_top) * b.r(0.5, 0.75));
        let profile = [
            (0.0, 0.0),
            (vr * 0.6, 0.0),
            (vr, vh * 0.35),
            (vr * 0.85, vh * 0.7),
            (vr * 0.35, vh * 0.92),
            (vr * 0.3, vh),
            (0.0, vh),
        ];
        b.lathe([0.0, 0.0, base_top - 0.005], &profile);
        b.post(0.0, 0.0, rod, base_top + vh - 0.01, h);
    } else {
        b.post(0.0, 0.0, rod, base_top - 0.005, h);
        if floor && b.chance(0.5) {
            b.sphere([0.0, 0.0, h * 0.55], rod * 2.5);
        }
    }
    // socket and bulb
    b.post(0.0, 0.0, 0.018_f64.max(th / 2.0), h - 0.05, h + 0.02);
    let bulb_r = b.r(0.03, 0.045);
    b.sphere([0.0, 0.0, h + 0.02 + bulb_r * 0.9], bulb_r);
    let st = 0.008;
    let spoke = 0.008_f64.max(th);
    match b.int(0, 2) {
        2 => {
            // bowl (torchiere): open at the top, sitting on the socket
            let rb = sr * 0.35;
            b.lathe([0.0, 0.0, h - 0.03], &[(0.0, 0.0), (rb, 0.0), (sr, sh), (sr - st, sh), (rb - st, st), (0.0, st)]);
        }
        k => {
            // cone or drum, open at both ends, hung on spokes from the top
            let rt = if k == 0 { sr * b.r(0.45, 0.7) } else { sr };
            let z0 = h + 0.06 - sh * 0.55;
            b.lathe([0.0, 0.0, z0], &[(sr, 0.0), (rt, sh), (rt - st, sh), (sr - st, 0.0)]);
            let zt = z0 + sh - spoke / 2.0;
            b.post(0.0, 0.0, 0.012_f64.max(th / 2.0), h + 0.02, zt + 0.015);
            for j in 0..3 {
                let a = TAU * j as f64 / 3.0;
                b.beam([0.0, 0.0, zt], [(rt - st / 2.0) * a.cos(), (rt - st / 2.0) * a.sin(), zt], spoke, spoke);
            }
        }
    }
    if b.chance(0.4) {
        // pull chain with a bead
        let r = (th * 0.55).max(0.002);
        b.cylinder([0.03, 0.0, h - 0.02], [0.03, 0.0, h - 0.14], r);
        b.sphere([0.03, 0.0, h - 0.15], (2.5 * r).max(0.008));
    }
}

fn desk_lamp(b: &mut Builder) {
    let (l1, l2) = (b.r(0.28, 0.42), b.r(0.28, 0.42));
    let a1 = b.r(0.15, 0.6); // lower arm's lean from the vertical
    let a2 = b.r(-0.3, 0.5); // upper arm's rise above the horizontal
    let (hr, hh) = (b.r(0.06, 0.1), b.r(0.08, 0.14));
    let th = thin_limit([l1 * a1.sin() + l2 + 0.2, 0.25, l1 + 0.3]);
    let bt = b.r(0.025, 0.045);
    if b.chance(0.5) {
        let r = b.r(0.08, 0.12);
        b.post(0.0, 0.0, r, 0.0, bt);
    } else {
        let s = b.r(0.15, 0.22);
        b.cuboid([0.0, 0.0, bt / 2.0], [s, s * 0.8, bt]);
    }
    let p0 = [-0.02, 0.0, bt + 0.03];
    b.post(p0[0], 0.0, 0.02, bt - 0.005, p0[2]);
    let p1 = [p0[0] + l1 * a1.sin(), 0.0, p0[2] + l1 * a1.cos()];
    let p2 = [p1[0] + l2 * a2.cos(), 0.0, p1[2] + l2 * a2.sin()];
    let rod = 0.007_f64.max(th * 0.55);
    let offsets: &[f64] = if b.chance(0.5) { &[-0.015, 0.015] } else { &[0.0] };
    for &dy in offsets {
        let r = if offsets.len() == 1 { rod * 1.5 } else { rod };
        b.cylinder([p0[0], dy, p0[2]], [p1[0], dy, p1[2]], r);
        b.cylinder([p1[0], dy, p1[2]], [p2[0], dy, p2[2]], r);
    }
    // a spring beside the lower arm, joints
    let sp = (rod * 0.8).max(th * 0.55);
    b.cylinder([p0[0] + 0.02, 0.03, p0[2] + 0.03], [p1[0] - 0.02, 0.03, p1[2] - 0.05], sp);
    b.sphere(p0, 0.02);
    b.sphere(p1, 0.018);
    b.sphere(p2, 0.02);
    // head: mouth aimed down and forward, crown at the arm's end
    let g = b.r(0.15, 0.6);
    let mouth = [p2[0] + hh * g.sin(), 0.0, p2[2] - hh * g.cos()];
    let wall = 0.006;
    if b.chance(0.5) {
        b.lathe_along(mouth, p2, &dome_profile(hr, hh, wall));
    } else {
        let top = hr * 0.35;
        b.lathe_along(
            mouth,
            p2,
            &[(hr, 0.0), (top, hh), (0.0, hh), (0.0, hh - wall), (top - wall, hh - wall), (hr - wall, 0.0)],
        );
    }
    let f = 0.45;
    b.sphere([p2[0] + (mouth[0] - p2[0]) * f, 0.0, p2[2] + (mouth[2] - p2[2]) * f], hr * 0.35);
}

/// Mailbox: a rural tunnel box (an arched shell with a floor and a back, a
/// door hinged at the bottom, closed or dropped open, a signal flag raised or
/// lowered) on a wooden post with a support board and a brace; a pillar box
/// (a round column on a plinth, a domed cap, a letter slot under a hood, a
/// door panel, bands); or a box on a pole with a sloped lid, closed or
/// propped open.
fn mailbox(b: &mut Builder) {
    match b.int(0, 2) {
        0 => rural_mailbox(b),
        1 => pillar_box(b),
        _ => pole_box(b),
    }
}

fn rural_mailbox(b: &mut Builder) {
    let (len, w, hs) = (b.r(0.45, 0.58), b.r(0.16, 0.26), b.r(0.1, 0.17));
    let z0 = b.r(0.95, 1.1); // the box's floor
    let open = if b.chance(0.5) { b.r(1.6, 2.0) } else { 0.0 };
    let r = w / 2.0;
    let th = thin_limit([len + 0.05 + if open > 0.0 { hs + r } else { 0.0 }, w + 0.1, z0 + hs + r]);
    let t = 0.01_f64.max(th);
    let arch = |r: f64| -> Vec<[f64; 2]> {
        (0..=12)
            .map(|k| {
                let a = PI * k as f64 / 12.0;
                [r * a.cos(), hs + r * a.sin()]
            })
            .collect()
    };
    // the full tunnel outline (back, door) and the shell band
    let mut outline = vec![[r, 0.0]];
    outline.extend(arch(r));
    outline.push([-r, 0.0]);
    let mut shell = outline.clone();
    shell.push([-r + t, 0.0]);
    shell.extend(arch(r - t).into_iter().rev());
    shell.push([r - t, 0.0]);
    let lift = Isometry3::translation(0.0, 0.0, z0);
    b.prism(&shell, len, lift * yz_plane(0.0));
    b.prism(&outline, t, lift * yz_plane(-len / 2.0 + t / 2.0));
    b.cuboid([0.0, 0.0, z0 + t / 2.0], [len - t, w - 2.0 * t + 0.002, t]);
    // the door, hinged at its bottom edge
    let door: Vec<[f64; 2]> = outline.iter().map(|p| [p[0] * 1.04, p[1] * 1.02]).collect();
    let dt = 0.012_f64.max(th);
    let hinge = Frame { o: [len / 2.0, 0.0, z0], rpy: [0.0, open, 0.0] };
    b.prism(&door, dt, hinge.iso() * yz_plane(dt / 2.0));
    hinge.cuboid(b, [dt + 0.01, 0.0, hs + r * 0.85], [0.02, 0.04, 0.03_f64.max(th)]);
    // signal flag on the +y side, raised or lowered along the box
    let (fx, fz) = (-len / 2.0 + b.r(0.1, 0.15), z0 + hs * 0.6);
    b.cylinder([fx, r - 0.01, fz], [fx, r + 0.02, fz], 0.012_f64.max(th / 2.0));
    let flag = Frame { o: [fx, r + 0.02, fz], rpy: [0.0, if b.chance(0.5) { 0.0 } else { FRAC_PI_2 }, 0.0] };
    let fl = b.r(0.18, 0.25);
    flag.cuboid(b, [0.0, 0.0, fl / 2.0], [0.02_f64.max(th), t, fl]);
    flag.cuboid(b, [0.04, 0.0, fl - 0.035], [0.1, t, 0.07]);
    // post, support board and brace
    let pw = b.r(0.08, 0.11);
    let px = -len * 0.15;
    b.cuboid([px, 0.0, (z0 - 0.02) / 2.0], [pw, pw, z0 - 0.02]);
    b.cuboid([0.0, 0.0, z0 - 0.0125], [len * 0.9, w * 0.8, 0.025_f64.max(th)]);
    b.beam([px + pw / 2.0, 0.0, z0 - 0.3], [len * 0.35, 0.0, z0 - 0.03], 0.04, 0.04);
}

fn pillar_box(b: &mut Builder) {
    let (r, h) = (b.r(0.2, 0.3), b.r(1.2, 1.5));
    let th = thin_limit([2.0 * r + 0.1, 2.0 * r + 0.1, h + 0.1 + 0.35 * r]);
    b.lathe([0.0; 3], &[(0.0, 0.0), (r * 1.15, 0.0), (r * 1.15, 0.08), (r, 0.12), (r, h), (0.0, h)]);
    // the cap: a lip overhanging the column, then the dome
    let cap = [
        (0.0, 0.0),
        (r * 1.12, 0.0),
        (r * 1.12, 0.06),
        (r * 0.95, 0.1),
        (r * 0.6, 0.1 + 0.25 * r),
        (0.0, 0.1 + 0.35 * r),
    ];
    b.lathe([0.0, 0.0, h - 0.02], &cap);
    for z in [0.25, h - 0.08] {
        b.torus([0.0, 0.0, z], [0.0, 0.0, 1.0], r, 0.012_f64.max(th / 2.0));
    }
    // letter slot under a hood, a door panel below, a collection plate
    let zs = h - b.r(0.18, 0.25);
    let sw = r * b.r(0.9, 1.1);
    let chord = |half: f64| (r * r - half * half).max(0.0).sqrt() - 0.01;
    let xh = chord(sw / 2.0);
    b.cuboid([(xh + r + 0.06) / 2.0, 0.0, zs + 0.035], [r + 0.06 - xh, sw, 0.025_f64.max(th)]);
    b.cuboid([(xh + r + 0.02) / 2.0, 0.0, zs - 0.02], [r + 0.02 - xh, sw * 0.9, 0.02_f64.max(th)]);
    let (dw, dh) = (r * 0.9, b.r(0.4, 0.55));
    let xd = chord(dw / 2.0);
    let zd = zs - 0.1 - dh / 2.0;
    b.cuboid([(xd + r + 0.012) / 2.0, 0.0, zd], [r + 0.012 - xd, dw, dh]);
    b.cuboid([r + 0.015, 0.0, zd + dh * 0.25], [0.012_f64.max(th), dw * 0.6, 0.08]);
    b.cylinder([r + 0.01, dw * 0.3, zd], [r + 0.03, dw * 0.3, zd], 0.012_f64.max(th / 2.0));
}

fn pole_box(b: &mut Builder) {
    let (bl, bw, bh) = (b.r(0.3, 0.4), b.r(0.3, 0.4), b.r(0.25, 0.4));
    let z0 = b.r(0.9, 1.1);
    let open = if b.chance(0.5) { b.r(0.6, 1.3) } else { 0.0 };
    let th = thin_limit([bl + 0.1, bw, z0 + bh + 0.3]);
    let t = 0.012_f64.max(th);
    b.post(0.0, 0.0, 0.12, 0.0, 0.02_f64.max(th));
    b.post(0.0, 0.0, 0.03_f64.max(th), 0.0, z0 + 0.01);
    for s in [-1.0, 1.0] {
        b.beam([0.0, 0.0, z0 - 0.2], [s * bl * 0.4, 0.0, z0], 0.03, 0.03);
    }
    // box: bottom, back, a lower front and sloped sides
    let fh = bh * 0.8;
    b.cuboid([0.0, 0.0, z0 + t / 2.0], [bl, bw, t]);
    b.cuboid([-(bl - t) / 2.0, 0.0, z0 + bh / 2.0], [t, bw, bh]);
    b.cuboid([(bl - t) / 2.0, 0.0, z0 + fh / 2.0], [t, bw, fh]);
    let side = [[-bl / 2.0, z0], [bl / 2.0, z0], [bl / 2.0, z0 + fh], [-bl / 2.0, z0 + bh]];
    for s in [-1.0, 1.0] {
        b.prism_xz(&side, t, s * (bw - t) / 2.0);
    }
    // lid hinged at the back top edge, following the slope when closed
    let slope = (bh - fh).atan2(bl);
    let lid = Frame { o: [-bl / 2.0 - 0.01, 0.0, z0 + bh], rpy: [0.0, slope - open, 0.0] };
    let ll = bl / slope.cos() + 0.03;
    lid.cuboid(b, [ll / 2.0, 0.0, t / 2.0], [ll, bw + 0.03, t]);
    lid.cuboid(b, [ll - 0.01, 0.0, -0.015], [0.02_f64.max(th), 0.1, 0.03]);
    // a number plate on the side
    b.cuboid([0.0, bw / 2.0 + 0.004, z0 + bh * 0.45], [bl * 0.5, 0.008_f64.max(th), 0.06]);
}

/// Microwave oven: a box with a cooking cavity open at the front, a door
/// hinged at its left edge (a window in a frame, closed or swung open, a bar
/// or a pull lip), a glass turntable on a roller ring inside, a control
/// column on the right with a display over a keypad or two dials, and feet.
fn microwave(b: &mut Builder) {
    let (w, d, h) = (b.r(0.45, 0.6), b.r(0.33, 0.45), b.r(0.26, 0.34));
    let open = if b.chance(0.55) { b.r(0.8, 1.9) } else { 0.0 };
    let panel = b.r(0.1, 0.14);
    let dw = w - panel;
    let th = thin_limit([d + dw, w, h]);
    let t = 0.01_f64.max(th);
    let foot = b.r(0.008, 0.018);
    let zc = foot + h / 2.0;
    front_open_carcass(b, [0.0, 0.0, zc], [d, w, h], t, true);
    // the control column (+y, the viewer's right) is solid behind its panel
    b.cuboid([0.0, w / 2.0 - panel / 2.0, zc], [d, panel, h]);
    // turntable on a roller ring and hub
    let yc = -panel / 2.0 + t / 2.0;
    let tr = (dw - t).min(d - 2.0 * t) / 2.0 - 0.02;
    let floor = foot + t;
    let disc = 0.006_f64.max(th);
    b.torus([0.0, yc, floor + 0.008], [0.0, 0.0, 1.0], tr * 0.55, 0.006_f64.max(th / 2.0));
    b.post(0.0, yc, 0.015, floor, floor + 0.016);
    b.post(0.0, yc, tr, floor + 0.016, floor + 0.016 + disc);
    // door hinged at the left (-y) edge, local y across it
    let f = Frame { o: [d / 2.0, -w / 2.0, zc], rpy: [0.0, 0.0, -open] };
    let dt = b.r(0.025, 0.04);
    let border = b.r(0.04, 0.06);
    window_door(b, &f, [0.0, dw], [-h / 2.0 + 0.005, h / 2.0 - 0.005], dt, border);
    if b.chance(0.5) {
        bar(b, &f, [dt, dw - 0.03, -h * 0.3], [dt, dw - 0.03, h * 0.3], 0.007_f64.max(th * 0.55), 0.025);
    } else {
        f.cuboid(b, [dt + 0.006, dw - 0.02, 0.0], [0.012_f64.max(th), 0.02, h * 0.5]);
    }
    // control panel: display, then a keypad or two dials, a door button
    let (px, py) = (d / 2.0, w / 2.0 - panel / 2.0);
    b.cuboid([px + 0.003, py, zc + h * 0.32], [0.006_f64.max(th), panel * 0.7, h * 0.12]);
    if b.chance(0.55) {
        for i in 0..4 {
            for j in 0..3 {
                let (y, z) = (py + (j as f64 - 1.0) * panel * 0.25, zc + h * 0.15 - i as f64 * h * 0.1);
                b.cuboid([px + 0.004, y, z], [0.008_f64.max(th), panel * 0.18, h * 0.06]);
            }
        }
    } else {
        let kr = (panel * 0.2).max(th);
        knob(b, &WORLD, [px, py, zc + h * 0.1], kr);
        knob(b, &WORLD, [px, py, zc - h * 0.15], kr);
    }
    b.cuboid([px + 0.005, py, foot + h * 0.12], [0.01_f64.max(th), panel * 0.6, h * 0.08]);
    for (sx, sy) in CORNERS {
        b.post(sx * (d / 2.0 - 0.04), sy * (w / 2.0 - 0.04), 0.015, 0.0, foot + 0.002);
    }
}

/// Piano: an upright (a case between two cheeks, a keybed on two legs and
/// toe blocks, the keyboard, the fallboard folded open or closed, a music
/// desk, a lid, two or three pedals) or a grand (a curved case on three legs,
/// the rim as segments round a soundboard and an iron plate with struts, the
/// lid closed or propped open on its stick, the keyboard in front between
/// key blocks, a music desk, a pedal lyre).
fn piano(b: &mut Builder) {
    if b.chance(0.4) {
        grand_piano(b)
    } else {
        upright_piano(b)
    }
}

/// A piano keyboard in frame `f` (local x across the keys, centred; the keys
/// reach from local y = -0.15 (their front) to 0; local z 0 the white keys'
/// top): the white keys as one block, the 36 black keys on it (88 keys from A0).
fn keyboard(b: &mut Builder, f: &Frame, th: f64) {
    const WHITE: f64 = 0.0235;
    let span = 52.0 * WHITE;
    let (depth, black_depth) = (0.15, 0.095);
    f.cuboid(b, [0.0, -depth / 2.0, -0.0125], [span, depth, 0.025]);
    let (bw, bh) = (0.0135_f64.max(th), 0.012_f64.max(th));
    for i in 0..51 {
        // a black key follows the white keys A, C, D, F and G (A is 0)
        if matches!(i % 7, 0 | 2 | 3 | 5 | 6) {
            let x = -span / 2.0 + (i + 1) as f64 * WHITE;
            f.cuboid(b, [x, -black_depth / 2.0, bh / 2.0], [bw, black_depth, bh]);
        }
    }
}

fn upright_piano(b: &mut Builder) {
    let (w, d, h) = (b.r(1.42, 1.55), b.r(0.55, 0.65), b.r(1.05, 1.35));
    let th = thin_limit([w, d, h]);
    let kz = b.r(0.7, 0.75); // the white keys' top
    let case_d = d - b.r(0.22, 0.28); // the case's depth behind the keys
    let ct = b.r(0.04, 0.06);
    let yb = d / 2.0 - case_d; // the case's front face
    let inner = w - 2.0 * ct;
    let round_legs = b.chance(0.4);
    for s in [-1.0, 1.0] {
        let x = s * (w - ct) / 2.0;
        b.cuboid([x, d / 2.0 - case_d / 2.0, h / 2.0], [ct, case_d, h]);
        b.cuboid([x, (yb - d / 2.0) / 2.0, kz - 0.03], [ct, d - case_d, 0.13]);
        let lz = kz - 0.095;
        if round_legs {
            b.post(x, -d / 2.0 + 0.04, 0.025, 0.04, lz);
        } else {
            b.cuboid([x, -d / 2.0 + 0.04, lz / 2.0], [ct * 0.8, 0.05, lz]);
        }
        b.cuboid([x, (yb - d / 2.0) / 2.0, 0.025], [ct, d - case_d, 0.05]);
    }
    // the upper case over the keys, the lower (kick) board set back under them
    b.cuboid([0.0, d / 2.0 - case_d / 2.0, (kz + 0.08 + h) / 2.0], [inner, case_d, h - kz - 0.08]);
    let low_front = d / 2.0 - 0.9 * case_d;
    b.cuboid([0.0, d / 2.0 - 0.015, h / 2.0], [inner, 0.03, h]); // back board
    b.cuboid([0.0, d / 2.0 - 0.45 * case_d, (kz - 0.1) / 2.0], [inner, 0.9 * case_d, kz - 0.1]);
    b.cuboid([0.0, (yb - d / 2.0) / 2.0, kz - 0.06], [inner, d - case_d, 0.05]);
    let f = Frame { o: [0.0, -d / 2.0 + 0.17, kz], rpy: [0.0; 3] };
    keyboard(b, &f, th);
    b.cuboid([0.0, (-d / 2.0 + 0.17 + yb) / 2.0, kz + 0.03], [inner, yb + d / 2.0 - 0.17, 0.06]);
    let board = 0.02_f64.max(th);
    if b.chance(0.6) {
        // fallboard folded back against the case front, a music desk above it
        b.cuboid([0.0, yb - board / 2.0, kz + 0.14], [inner, board, 0.12]);
        b.cuboid_rot([0.0, yb - 0.04, kz + 0.36], [inner * 0.6, board, 0.25], [-0.15, 0.0, 0.0]);
    } else {
        b.cuboid([0.0, -d / 2.0 + 0.095, kz + 0.025], [inner, 0.17, board]);
    }
    b.cuboid([0.0, d / 2.0 - case_d / 2.0, h + 0.0125], [w + 0.02, case_d + 0.02, 0.025_f64.max(th)]);
    let np = b.int(2, 3);
    for k in 0..np {
        let x = (k as f64 - (np - 1) as f64 / 2.0) * 0.1;
        b.beam([x, low_front + 0.02, 0.06], [x, low_front - 0.1, 0.06], 0.025_f64.max(th), 0.015_f64.max(th));
    }
}

/// A grand piano's case outline: the keyboard side at x = 0, the straight
/// spine at y = +w/2, the bent side curving in to the rounded tail.
fn grand_outline(len: f64, w: f64) -> Vec<[f64; 2]> {
    let mut pts = vec![[0.0, w / 2.0], [0.0, -w / 2.0], [0.28 * len, -w / 2.0]];
    pts.extend((1..=6).map(|k| {
        let t = k as f64 / 6.0;
        let s = t * t * (3.0 - 2.0 * t);
        [0.28 * len + 0.62 * len * t, -w / 2.0 + 0.62 * w * s]
    }));
    pts.extend((1..=4).map(|k| {
        let a = FRAC_PI_2 * k as f64 / 4.0;
        [0.9 * len + 0.1 * len * a.sin(), w / 2.0 - 0.38 * w * a.cos()]
    }));
    pts
}

fn grand_piano(b: &mut Builder) {
    let (len, w) = (b.r(1.5, 1.9), b.r(1.42, 1.55));
    let zb = b.r(0.6, 0.66); // the case's bottom
    let zt = zb + b.r(0.28, 0.33); // the rim's top
    let lid = [0.0, b.r(0.15, 0.25), b.r(0.35, 0.45)][b.int(0, 2)];
    let th = thin_limit([len + 0.25, w, zt + w * lid.sin() + 0.1]);
    let outline = grand_outline(len, w);
    b.prism_xy(&outline, zb, zb + 0.05);
    let rim_t = b.r(0.04, 0.06);
    let zm = (zb + zt) / 2.0;
    for (k, p) in outline.iter().enumerate() {
        let q = outline[(k + 1) % outline.len()];
        b.beam([p[0], p[1], zm], [q[0], q[1], zm], rim_t, zt - zb);
    }
    // the iron plate inside the rim, with struts towards the tail
    let c = [0.5 * len, 0.1 * w];
    let plate: Vec<[f64; 2]> =
        outline.iter().map(|p| [c[0] + 0.85 * (p[0] - c[0]), c[1] + 0.85 * (p[1] - c[1])]).collect();
    b.prism_xy(&plate, zb + 0.04, zb + 0.09);
    for y in [-0.25 * w, 0.0, 0.25 * w] {
        b.beam([0.12 * len, y, zb + 0.11], [0.75 * len, y * 0.3 + 0.2 * w, zb + 0.11], 0.03, 0.04);
    }
    // lid hinged along the spine
    let lt = 0.025_f64.max(th);
    let local: Vec<[f64; 2]> = outline.iter().map(|p| [p[0], p[1] - w / 2.0]).collect();
    let hinge = pose([0.0, w / 2.0, zt], [-lid, 0.0, 0.0]);
    b.prism(&local, lt, hinge * Isometry3::translation(0.0, 0.0, lt / 2.0));
    if lid > 0.0 {
        let xs = 0.2 * len;
        let end = hinge * Point3::new(xs, -(w - 0.08), 0.0);
        b.cylinder([xs, -w / 2.0 + 0.04, zt], [end.x, end.y, end.z], 0.012_f64.max(th / 2.0));
    }
    // keyboard in front, between key blocks, over a keybed
    let kz = zb + b.r(0.08, 0.12);
    let f = Frame { o: [-0.02, 0.0, kz], rpy: [0.0, 0.0, -FRAC_PI_2] };
    keyboard(b, &f, th);
    b.cuboid([-0.1, 0.0, kz - 0.045], [0.22, 1.25, 0.04]);
    for s in [-1.0, 1.0] {
        b.cuboid([-0.09, s * 0.64, kz], [0.2, 0.05, 0.1]);
    }
    if lid > 0.0 {
        // the music desk stands up through the lid's folded front flap
        b.cuboid_rot([0.08, 0.0, zt + 0.14], [0.02_f64.max(th), 0.7, 0.26], [0.0, 0.25, 0.0]);
    }
    // three legs, tapered or with castors
    let tapered = b.chance(0.5);
    for (x, y) in [(0.08, w / 2.0 - 0.12), (0.08, -w / 2.0 + 0.12), (0.78 * len, 0.3 * w)] {
        if tapered {
            b.frustum([x, y, 0.0], [x, y, zb + 0.01], 0.035, 0.06);
        } else {
            b.post(x, y, 0.045, 0.05, zb + 0.01);
            b.sphere([x, y, 0.025], 0.025);
        }
    }
    // pedal lyre
    let lx = b.r(0.22, 0.32);
    for s in [-1.0, 1.0] {
        b.cuboid([lx, s * 0.06, (zb + 0.1) / 2.0], [0.03, 0.025_f64.max(th), zb - 0.1]);
    }
    b.cuboid([lx, 0.0, 0.08], [0.12, 0.3, 0.06]);
    let np = b.int(2, 3);
    for k in 0..np {
        let y = (k as f64 - (np - 1) as f64 / 2.0) * 0.08;
        b.beam([lx - 0.05, y, 0.08], [lx - 0.17, y, 0.08], 0.025_f64.max(th), 0.015_f64.max(th));
    }
}

/// Pillow: a bed pillow with pinched sides, a square cushion (tufted with
/// buttons by chance, tassels at its corners by chance), a flanged (Oxford)
/// pillow with a flat border, or a bolster (a round roll with gathered,
/// buttoned ends and piping).
fn pillow(b: &mut Builder) {
    let kind = b.int(0, 3);
    if kind == 3 {
        let (len, r) = (b.r(0.4, 0.6), b.r(0.07, 0.11));
        let th = thin_limit([len + 0.03, 2.0 * r, 2.0 * r]);
        let profile = [(0.0, 0.0), (r * 0.75, 0.0), (r, r * 0.4), (r, len - r * 0.4), (r * 0.75, len), (0.0, len)];
        b.lathe_along([-len / 2.0, 0.0, r], [len / 2.0, 0.0, r], &profile);
        for s in [-1.0, 1.0] {
            b.cylinder([s * (len / 2.0 - 0.005), 0.0, r], [s * (len / 2.0 + 0.012), 0.0, r], 0.02);
            let minor = 0.008_f64.max(th / 2.0);
            b.torus([s * (len / 2.0 - r * 0.4), 0.0, r], [1.0, 0.0, 0.0], r - minor, minor);
        }
        return;
    }
    let (a, c) = if kind == 0 {
        (b.r(0.5, 0.75), b.r(0.35, 0.5))
    } else {
        let s = b.r(0.4, 0.55);
        (s, s * b.r(0.95, 1.05))
    };
    let t = b.r(0.1, 0.2);
    let th = thin_limit([a, c, t]);
    let pinch = b.r(0.02, 0.08);
    let (edge, flange) = if kind == 2 { (b.r(0.08, 0.12), b.r(0.08, 0.14)) } else { (b.r(0.12, 0.3), 0.0) };
    pillow_mesh(b, pose([0.0, 0.0, t / 2.0], [0.0; 3]), [a, c, t], edge, pinch, flange);
    if kind == 1 && b.chance(0.6) {
        // tufting: buttons on both faces
        let n = b.int(2, 3);
        for i in 0..n {
            for j in 0..n {
                let (u, v) = (-0.5 + i as f64 / (n - 1) as f64, -0.5 + j as f64 / (n - 1) as f64);
                let (x, y) = (a / 2.0 * u * (1.0 - pinch * (1.0 - v * v)), c / 2.0 * v * (1.0 - pinch * (1.0 - u * u)));
                let z = t / 2.0 * (edge + (1.0 - edge) * bulge(u, v, 0.0));
                for z0 in [t / 2.0 + z - 0.005, (t / 2.0 - z - 0.01).max(0.0)] {
                    b.post(x, y, 0.015_f64.max(th), z0, z0 + 0.015_f64.max(th));
                }
            }
        }
    }
    if kind == 1 && b.chance(0.4) {
        for (sx, sy) in CORNERS {
            b.sphere([sx * a / 2.0, sy * c / 2.0, t / 2.0], 0.02_f64.max(th));
        }
    }
}

/// Sofa: a base frame on short legs or a plinth, two or three seat cushions
/// and as many back cushions (pillowy meshes) against a back frame, box or
/// rolled arms, a chaise reaching forward at one end by chance, up to two
/// throw pillows.
fn sofa(b: &mut Builder) {
    let seats = b.int(2, 3);
    let (sw, aw) = (b.r(0.55, 0.7), b.r(0.1, 0.25));
    let len = seats as f64 * sw + 2.0 * aw;
    let d = b.r(0.85, 1.0);
    let plinth = b.chance(0.25);
    let leg_h = if plinth { 0.0 } else { b.r(0.06, 0.18) };
    let (seat_h, back_h, arm_h) = (b.r(0.42, 0.48), b.r(0.75, 0.95), b.r(0.55, 0.68));
    let chaise = if b.chance(0.3) { b.r(0.5, 0.75) } else { 0.0 }; // how far the chaise reaches out in front
    let th = thin_limit([len, d + chaise, back_h]);
    let ct = b.r(0.12, 0.18);
    let base_top = seat_h - ct;
    let bt = b.r(0.15, 0.25);
    let back_frame = back_h - b.r(0.1, 0.2);
    b.cuboid([0.0, 0.0, (leg_h + base_top) / 2.0], [len, d, base_top - leg_h]);
    b.cuboid([0.0, (d - bt) / 2.0, (base_top + back_frame) / 2.0], [len, bt, back_frame - base_top]);
    let cw = aw + sw; // the chaise's width, with its arm
    if chaise > 0.0 {
        b.cuboid(
            [(len - cw) / 2.0, -(d + chaise) / 2.0 + 0.01, (leg_h + base_top) / 2.0],
            [cw, chaise + 0.02, base_top - leg_h],
        );
    }
    let rolled = b.chance(0.4);
    for s in [-1.0, 1.0] {
        let x = s * (len - aw) / 2.0;
        let y0 = -d / 2.0 - if s > 0.0 { chaise } else { 0.0 };
        let (yc, ad) = ((y0 + d / 2.0) / 2.0, d / 2.0 - y0);
        if rolled {
            let r = aw * 0.6;
            b.cuboid([x, yc, (leg_h + arm_h - r) / 2.0], [aw, ad, arm_h - r - leg_h]);
            b.cylinder([x, y0 - 0.02, arm_h - r], [x, d / 2.0, arm_h - r], r);
        } else {
            b.cuboid([x, yc, (leg_h + arm_h) / 2.0], [aw, ad, arm_h - leg_h]);
        }
    }
    // seat cushions (the last one runs out over the chaise)
    let cd = d - bt - 0.02;
    let (bc_t, lean) = (b.r(0.15, 0.22), b.r(0.1, 0.25));
    let bc_h = back_h - seat_h + 0.05;
    for k in 0..seats {
        let x = -len / 2.0 + aw + (k as f64 + 0.5) * sw;
        let extra = if k == seats - 1 { chaise } else { 0.0 };
        let at = [x, -d / 2.0 + (cd - extra) / 2.0, base_top + ct / 2.0];
        pillow_mesh(b, pose(at, [0.0; 3]), [sw - 0.01, cd + extra, ct + 0.02], 0.7, 0.02, 0.0);
        let z = seat_h - 0.02 + bc_h / 2.0 * lean.cos() + bc_t / 2.0 * lean.sin();
        let at = [x, d / 2.0 - bt - bc_t / 2.0 + 0.03, z];
        pillow_mesh(b, pose(at, [FRAC_PI_2 - lean, 0.0, 0.0]), [sw - 0.02, bc_h, bc_t], 0.5, 0.04, 0.0);
    }
    for k in 0..b.int(0, 2) {
        let s = if k == 0 { -1.0 } else { 1.0 };
        let (ps, pt) = (b.r(0.4, 0.5), b.r(0.12, 0.16));
        let at = [s * (len / 2.0 - aw - ps / 2.0 - 0.03), d / 2.0 - bt - bc_t - pt / 2.0, seat_h + ps * 0.42];
        pillow_mesh(b, pose(at, [FRAC_PI_2 - 0.35, 0.0, s * 0.3]), [ps, ps, pt], 0.15, 0.08, 0.0);
    }
    if !plinth {
        let lr = b.r(0.02, 0.03).max(th / 2.0);
        let square = b.chance(0.4);
        let (lx, ly) = (len / 2.0 - 0.06, d / 2.0 - 0.06);
        let mut at: Vec<(f64, f64)> = CORNERS.iter().map(|&(sx, sy)| (sx * lx, sy * ly)).collect();
        if chaise > 0.0 {
            at.extend([(lx, -ly - chaise), (lx - cw + 0.12, -ly - chaise)]);
        }
        if seats == 3 {
            at.extend([(0.0, ly), (0.0, -ly)]);
        }
        for (x, y) in at {
            if square {
                b.cuboid([x, y, leg_h / 2.0 + 0.005], [2.0 * lr, 2.0 * lr, leg_h + 0.01]);
            } else {
                b.frustum([x, y, 0.0], [x, y, leg_h + 0.01], lr * 0.7, lr);
            }
        }
    }
}

/// Stove (kitchen range): a body with an oven (two wire racks inside) behind a
/// door hinged at the bottom (a window in a frame, a bar handle), closed or
/// dropped open; a storage drawer below; a cooktop of four or six gas burners
/// under a grate or electric coils on drip pans; knobs on a front panel or on
/// a backguard (with a clock display); feet.
fn stove(b: &mut Builder) {
    let (w, d, h) = (b.r(0.6, 0.9), b.r(0.6, 0.7), b.r(0.88, 0.95));
    let backguard = if b.chance(0.6) { b.r(0.1, 0.22) } else { 0.0 };
    let open = if b.chance(0.55) { b.r(1.0, FRAC_PI_2) } else { 0.0 };
    let th = thin_limit([d + 0.8, w, h + backguard]);
    let t = b.r(0.015, 0.025).max(th);
    let foot = b.r(0.015, 0.04);
    front_open_carcass(b, [0.0, 0.0, (foot + h) / 2.0], [d, w, h - foot], t, true);
    for (sx, sy) in CORNERS {
        b.post(sx * (d / 2.0 - 0.05), sy * (w / 2.0 - 0.05), 0.02_f64.max(th / 2.0), 0.0, foot + 0.005);
    }
    let knobs_front = backguard == 0.0 || b.chance(0.4);
    let panel_h = if knobs_front { b.r(0.08, 0.12) } else { 0.0 };
    let drawer_h = b.r(0.1, 0.16);
    let zdiv = foot + drawer_h + t / 2.0;
    b.cuboid([t / 2.0, 0.0, zdiv], [d - t, w - 2.0 * t, t]);
    if panel_h > 0.0 {
        b.cuboid([d / 2.0 - 0.015, 0.0, h - panel_h / 2.0], [0.03, w, panel_h]);
    }
    // oven racks
    let door_z0 = foot + drawer_h + 0.005;
    let door_h = h - panel_h - door_z0 - 0.005;
    let r = 0.004_f64.max(th * 0.55);
    for k in 1..=2 {
        let z = zdiv + (h - panel_h - zdiv) * k as f64 / 3.0;
        grid_rack(b, [0.0, 0.0, z], [d - 2.0 * t - 0.06, w - 2.0 * t - 0.01], r, 5);
    }
    // oven door, hinged at its bottom edge
    let dt = b.r(0.04, 0.06);
    let f = Frame { o: [d / 2.0, 0.0, door_z0], rpy: [0.0, open, 0.0] };
    let border = b.r(0.06, 0.1);
    window_door(b, &f, [-w / 2.0 + 0.005, w / 2.0 - 0.005], [0.0, door_h], dt, border);
    let hr = 0.01_f64.max(th * 0.55);
    bar(b, &f, [dt, -w * 0.38, door_h - 0.05], [dt, w * 0.38, door_h - 0.05], hr, 0.04);
    // storage drawer
    b.cuboid([d / 2.0 + 0.01, 0.0, foot + drawer_h / 2.0], [0.02_f64.max(th), w - 0.01, drawer_h - 0.01]);
    bar(
        b,
        &WORLD,
        [d / 2.0 + 0.02, -w * 0.3, foot + drawer_h * 0.6],
        [d / 2.0 + 0.02, w * 0.3, foot + drawer_h * 0.6],
        hr,
        0.03,
    );
    // cooktop
    let cols: Vec<f64> = if w > 0.76 && b.chance(0.6) { vec![-w / 3.0, 0.0, w / 3.0] } else { vec![-w / 4.0, w / 4.0] };
    let rows = [-d * 0.2, d * 0.17];
    let gas = b.chance(0.55);
    for &y in &cols {
        for x in rows {
            if gas {
                let br = b.r(0.035, 0.05);
                b.post(x, y, br, h - 0.002, h + 0.015);
                b.post(x, y, br * 0.75, h + 0.015, h + 0.028);
            } else {
                let cr = b.r(0.06, 0.085);
                let minor = 0.006_f64.max(th / 2.0);
                b.post(x, y, cr + 0.02, h - 0.002, h + 0.01_f64.max(th));
                for k in [0.75, 0.4] {
                    b.torus([x, y, h + 0.01 + minor], [0.0, 0.0, 1.0], cr * k, minor);
                }
            }
        }
    }
    if gas {
        // grate: a frame on the cooktop and bars over the burners' rows and columns
        let (gx, gy) = (d / 2.0 - 0.06, w / 2.0 - 0.03);
        let gb = 0.015_f64.max(th);
        let gz = h + 0.045 / 2.0;
        for s in [-1.0, 1.0] {
            b.cuboid([0.0, s * gy, gz], [2.0 * gx, gb, 0.045]);
            b.cuboid([s * gx, 0.0, gz], [gb, 2.0 * gy, 0.045]);
        }
        for &y in &cols {
            b.cuboid([0.0, y, h + 0.038], [2.0 * gx, gb, gb]);
        }
        for x in rows {
            b.cuboid([x, 0.0, h + 0.038], [gb, 2.0 * gy, gb]);
        }
    }
    // knobs, one per burner and one for the oven
    let n = cols.len() * 2 + 1;
    let kr = 0.018_f64.max(th);
    let (kx, kz) = if knobs_front { (d / 2.0, h - panel_h / 2.0) } else { (-d / 2.0 + 0.05, h + backguard / 2.0) };
    if backguard > 0.0 {
        b.cuboid([-d / 2.0 + 0.025, 0.0, h + backguard / 2.0], [0.05, w, backguard]);
        if !knobs_front {
            b.cuboid([kx + 0.004, 0.0, kz], [0.008_f64.max(th), 0.12, backguard * 0.4]);
        }
    }
    for k in 0..n {
        let mut y = -w / 2.0 + w * (k as f64 + 0.5) / n as f64;
        if !knobs_front && k == n / 2 {
            continue; // the clock display's place
        }
        if knobs_front {
            y *= 0.9;
        }
        knob(b, &WORLD, [kx, y, kz], kr);
    }
}

/// Table: a rectangular, round or rounded (superelliptic) top over open space
/// on four legs (square, round, tapered or splayed) with an apron and a lower
/// shelf or stretchers by chance; on one or two pedestals (a turned or plain
/// column on a disc or four feet); or on two trestles with a stretcher.
/// Heights of a dining, coffee or side table.
fn table(b: &mut Builder) {
    let (h, mut len, wid) = match b.int(0, 2) {
        0 => (b.r(0.72, 0.78), b.r(1.2, 2.2), b.r(0.75, 1.0)),
        1 => (b.r(0.38, 0.48), b.r(0.8, 1.3), b.r(0.45, 0.7)),
        _ => (b.r(0.5, 0.65), b.r(0.4, 0.6), b.r(0.4, 0.6)),
    };
    let shape = b.int(0, 2); // rectangle, round, rounded
    if shape == 1 {
        len = wid;
    }
    let th = thin_limit([len, wid, h]);
    let tt = b.r(0.025, 0.05).max(th);
    let under = h - tt;
    match shape {
        0 => b.cuboid([0.0, 0.0, h - tt / 2.0], [len, wid, tt]),
        1 => b.post(0.0, 0.0, len / 2.0, under, h),
        _ => {
            let e = b.r(2.0, 5.0);
            let (a, c) = (len / 2.0, wid / 2.0);
            ring_stack(b, [0.0, 0.0, under], &[[0.0, 0.0, 0.0, e], [a, c, 0.0, e], [a, c, tt, e], [0.0, 0.0, tt, e]]);
        }
    }
    let support = if shape == 1 { b.int(0, 1) } else { b.int(0, 2) };
    match support {
        0 => table_legs(b, [len, wid, under], shape == 0, th),
        1 => {
            let n = if len > 1.3 { 2 } else { 1 };
            let turned = b.chance(0.5);
            let cr = b.r(0.04, 0.08).max(th);
            let base_r = (wid * b.r(0.3, 0.4)).max(0.15);
            let disc = b.chance(0.5);
            for k in 0..n {
                let x = if n == 2 { (2.0 * k as f64 - 1.0) * len / 4.0 } else { 0.0 };
                if turned {
                    let profile = [
                        (0.0, 0.0),
                        (cr * 1.4, 0.0),
                        (cr * 1.4, 0.04),
                        (cr, 0.1),
                        (cr * 0.8, under * 0.4),
                        (cr * 1.25, under * 0.55),
                        (cr * 0.75, under * 0.8),
                        (cr * 1.3, under),
                        (0.0, under),
                    ];
                    b.lathe([x, 0.0, 0.0], &profile);
                } else {
                    b.post(x, 0.0, cr, 0.0, under);
                }
                if disc {
                    b.post(x, 0.0, base_r, 0.0, 0.03_f64.max(th));
                } else {
                    let ft = 0.05_f64.max(th);
                    for j in 0..4 {
                        let a = TAU * (j as f64 + 0.5) / 4.0;
                        let (fx, fy) = (x + base_r * a.cos(), base_r * a.sin());
                        b.beam([x, 0.0, 0.05], [fx, fy, 0.025], ft, 0.05);
                        b.post(fx, fy, 0.03, 0.0, 0.02_f64.max(th));
                    }
                }
                b.cuboid([x, 0.0, under - 0.02], [0.08, wid * 0.6, 0.04]);
            }
            if n == 2 {
                b.cuboid([0.0, 0.0, under * 0.3], [len / 2.0, 0.05, 0.06]);
            }
        }
        _ => {
            // trestles: an upright on a foot, a cleat under the top, a stretcher
            let x = (len / 2.0 - b.r(0.15, 0.3)).max(len * 0.3);
            let ut = b.r(0.06, 0.1);
            for s in [-1.0, 1.0] {
                b.cuboid([s * x, 0.0, under / 2.0], [ut, ut * 1.3, under]);
                b.cuboid([s * x, 0.0, 0.03], [0.1, wid * 0.8, 0.06]);
                b.cuboid([s * x, 0.0, under - 0.025], [0.08, wid * 0.8, 0.05]);
            }
            b.cuboid([0.0, 0.0, under * 0.35], [2.0 * x, 0.05, 0.08]);
        }
    }
}

/// Four legs (square, round, tapered or splayed) under a top of `size` (with
/// the height of its underside), an apron, and a lower shelf or stretchers
/// by chance; `rect` for a rectangular top (legs near its corners).
fn table_legs(b: &mut Builder, size: [f64; 3], rect: bool, th: f64) {
    let [len, wid, under] = size;
    let lr = b.r(0.02, 0.04).max(th / 2.0);
    let (lx, ly) = if rect {
        let inset = b.r(0.04, 0.1);
        (len / 2.0 - inset - lr, wid / 2.0 - inset - lr)
    } else {
        (len * 0.31, wid * 0.31)
    };
    let style = b.int(0, 3);
    let splay = b.r(0.04, 0.1);
    for (sx, sy) in CORNERS {
        let (x, y) = (sx * lx, sy * ly);
        match style {
            0 => b.cuboid([x, y, under / 2.0], [2.0 * lr, 2.0 * lr, under]),
            1 => b.post(x, y, lr, 0.0, under),
            2 => b.frustum([x, y, 0.0], [x, y, under], lr * 0.55, lr),
            _ => b.beam([x + sx * splay, y + sy * splay, lr], [x, y, under], 2.0 * lr, 2.0 * lr),
        }
    }
    let at = 0.02_f64.max(th);
    if b.chance(0.7) {
        let ah = b.r(0.05, 0.1);
        for s in [-1.0, 1.0] {
            b.cuboid([0.0, s * ly, under - ah / 2.0], [2.0 * lx, at, ah]);
            b.cuboid([s * lx, 0.0, under - ah / 2.0], [at, 2.0 * ly, ah]);
        }
    }
    if style < 3 {
        let z = b.r(0.1, 0.2).min(under * 0.4);
        if b.chance(0.3) {
            b.cuboid([0.0, 0.0, z], [2.0 * lx + lr, 2.0 * ly + lr, 0.02_f64.max(th)]);
        } else if b.chance(0.4) {
            for s in [-1.0, 1.0] {
                b.cuboid([s * lx, 0.0, z], [at * 1.5, 2.0 * ly, at * 1.5]);
            }
            b.cuboid([0.0, 0.0, z], [2.0 * lx, at * 1.5, at * 1.5]);
        }
    }
}

/// Computer tower case: side, top, bottom and back panels behind a front
/// bezel (drive-bay covers, a power button, ports, a fan by chance), on four
/// feet or two rails; the left side panel off by chance, showing the
/// motherboard with a CPU cooler, memory sticks and a graphics card, the power
/// supply and a drive cage; expansion-slot covers, the I/O shield and fans at
/// the back.
fn tower(b: &mut Builder) {
    let h = [0.36, 0.45, 0.56][b.int(0, 2)] + b.r(-0.02, 0.06);
    let (d, w) = (h * b.r(0.9, 1.1), b.r(0.18, 0.23));
    let th = thin_limit([d, w, h]);
    let t = 0.006_f64.max(th);
    let foot = b.r(0.012, 0.025);
    let (hc, zc) = (h - foot, (h + foot) / 2.0);
    let bez = b.r(0.015, 0.03);
    let open_side = b.chance(0.45);
    b.cuboid([0.0, -(w - t) / 2.0, zc], [d, t, hc]);
    if !open_side {
        b.cuboid([0.0, (w - t) / 2.0, zc], [d, t, hc]);
    }
    for z in [foot + t / 2.0, h - t / 2.0] {
        b.cuboid([0.0, 0.0, z], [d, w, t]);
    }
    b.cuboid([-(d - t) / 2.0, 0.0, zc], [t, w, hc]);
    b.cuboid([(d - bez) / 2.0, 0.0, zc], [bez, w, hc]);
    // front: bays, power button, ports, a fan
    let bays = b.int(0, 2);
    let thin = 0.006_f64.max(th);
    for k in 0..bays {
        b.cuboid([d / 2.0 + thin / 2.0, 0.0, h - 0.05 - k as f64 * 0.046], [thin, w - 0.04, 0.04]);
    }
    let zb = h - 0.04 - bays as f64 * 0.046;
    b.cylinder([d / 2.0, 0.0, zb], [d / 2.0 + 0.008_f64.max(th), 0.0, zb], 0.012_f64.max(th / 2.0));
    for s in [-1.0, 1.0] {
        b.cuboid([d / 2.0 + thin / 2.0, s * 0.025, zb - 0.04], [thin, 0.014_f64.max(th), 0.008_f64.max(th)]);
    }
    if b.chance(0.5) {
        let fr = (w * 0.38).min(0.07);
        for k in 0..b.int(1, 2) {
            fan(b, [d / 2.0 + 0.006, 0.0, foot + 0.1 + k as f64 * 2.2 * fr], fr, th);
        }
    }
    // feet
    if b.chance(0.5) {
        for (sx, sy) in CORNERS {
            b.post(sx * (d / 2.0 - 0.04), sy * (w / 2.0 - 0.03), 0.015_f64.max(th / 2.0), 0.0, foot + 0.002);
        }
    } else {
        for s in [-1.0, 1.0] {
            b.cuboid([0.0, s * (w / 2.0 - 0.02), (foot + 0.002) / 2.0], [d, 0.025_f64.max(th), foot + 0.002]);
        }
    }
    // back: slot covers, the I/O shield, an exhaust fan
    let bx = -d / 2.0 - thin / 2.0;
    for k in 0..b.int(2, 7) {
        b.cuboid([bx, 0.0, foot + 0.16 + k as f64 * 0.02], [thin, w * 0.55, 0.014_f64.max(th)]);
    }
    b.cuboid([bx, -w * 0.15, h - 0.12], [thin, 0.045, 0.16]);
    fan_back(b, [-d / 2.0 - 0.006, w * 0.12, h - 0.13], (w * 0.3).min(0.06), th);
    fan_back(b, [-d / 2.0 - 0.006, 0.0, foot + 0.06], 0.04, th);
    if open_side {
        // motherboard on the right panel, upper back
        let (mb_d, mb_h) = ((d - 0.1).min(0.3), (hc - 0.15).min(0.3));
        let mx = -d / 2.0 + t + mb_d / 2.0 + 0.01;
        let mz = h - t - 0.02 - mb_h / 2.0;
        let my = -w / 2.0 + t + 0.012;
        b.cuboid([mx, my, mz], [mb_d, thin, mb_h]);
        let reach = (w - 2.0 * t - 0.05).min(0.13); // how far parts stand off the board
        b.cuboid([mx, my + reach / 2.0, mz + mb_h * 0.15], [0.05, reach, 0.12]);
        b.cuboid([mx + 0.04, my + reach / 2.0, mz + mb_h * 0.15], [0.025, reach, 0.12]);
        for k in 0..b.int(2, 4) {
            b.cuboid([mx + 0.08 + k as f64 * 0.014, my + 0.02, mz + mb_h * 0.1], [0.008_f64.max(th), 0.035, 0.13]);
        }
        let gl = (d - 2.0 * t - bez - 0.02).min(0.28);
        let gz = mz - mb_h * 0.25;
        b.cuboid([-d / 2.0 + t + gl / 2.0, my + 0.06, gz], [gl, 0.11_f64.min(w - 0.05), 0.04]);
        for k in [0.3, 0.7] {
            b.post(-d / 2.0 + t + gl * k, my + 0.06, 0.035, gz - 0.026, gz - 0.02 + thin);
        }
        b.cuboid([-d / 2.0 + t + 0.075, 0.0, foot + t + 0.043], [0.15, (w - 2.0 * t).min(0.14), 0.086]);
        b.cuboid([d / 2.0 - bez - 0.06, 0.0, foot + t + 0.07], [0.1, w * 0.7, 0.12]);
    }
}

/// A fan facing -x at `c` (the back of a case): [`fan`] mirrored.
fn fan_back(b: &mut Builder, c: [f64; 3], r: f64, th: f64) {
    let minor = (0.08 * r).max(th / 2.0);
    b.torus(c, [1.0, 0.0, 0.0], r, minor);
    b.cylinder([c[0] - minor.max(th), c[1], c[2]], [c[0] + minor, c[1], c[2]], 0.3 * r);
}

/// Washing machine: a front loader (a shell, a front plate with a porthole,
/// a drum with lifters inside, a round door of a ring and a bulging glass,
/// closed or swung open, a control panel with a dial, buttons, a display and a
/// detergent drawer) or a top loader (a deck with a round opening over a tub
/// with an agitator or an impeller, a lid closed or raised, a console at the
/// back with dials); on feet.
fn washer(b: &mut Builder) {
    if b.chance(0.35) {
        top_loader(b)
    } else {
        front_loader(b)
    }
}

fn front_loader(b: &mut Builder) {
    let (w, d, h) = (b.r(0.58, 0.62), b.r(0.52, 0.65), b.r(0.82, 0.88));
    let open = if b.chance(0.55) { b.r(1.2, 1.9) } else { 0.0 };
    let th = thin_limit([d + 0.5, w, h]);
    let t = b.r(0.015, 0.025).max(th);
    let foot = b.r(0.015, 0.03);
    let panel_h = b.r(0.1, 0.14);
    front_open_carcass(b, [0.0, 0.0, (foot + h) / 2.0], [d, w, h - foot], t, true);
    for (sx, sy) in CORNERS {
        b.post(sx * (d / 2.0 - 0.05), sy * (w / 2.0 - 0.05), 0.02, 0.0, foot + 0.005);
    }
    // front plate with the porthole, under the control panel
    let (fz0, fz1) = (foot, h - panel_h);
    let zc = (fz0 + fz1) / 2.0;
    let dr = ((fz1 - fz0) / 2.0 - t - 0.01).min(w / 2.0 - t - 0.01);
    let hole_r = (dr - 0.03).min(b.r(0.15, 0.2));
    holed_plate(
        b,
        yz_plane(d / 2.0 - t / 2.0) * Isometry3::translation(0.0, zc, 0.0),
        [w / 2.0, (fz1 - fz0) / 2.0],
        [0.0, 0.0, hole_r],
        t,
    );
    // drum, open to the front, with three lifters
    let (x0, x1) = (-d / 2.0 + t + 0.02, d / 2.0 - t - 0.005);
    let wall = 0.012;
    b.lathe_along(
        [x0, 0.0, zc],
        [x1, 0.0, zc],
        &[(0.0, 0.0), (dr, 0.0), (dr, x1 - x0), (dr - wall, x1 - x0), (dr - wall, wall), (0.0, wall)],
    );
    for k in 0..3 {
        let a = TAU * k as f64 / 3.0;
        let rr = dr - wall - 0.012;
        b.cuboid_rot(
            [(x0 + x1) / 2.0, rr * a.sin(), zc + rr * a.cos()],
            [(x1 - x0) * 0.8, 0.035, 0.03],
            [-a, 0.0, 0.0],
        );
    }
    // door: a ring and a glass bowl, hinged at its left (-y) edge
    let big = hole_r + b.r(0.03, 0.06);
    let m = b.r(0.025, 0.035);
    let f = Frame { o: [d / 2.0, -big, zc], rpy: [0.0, 0.0, -open] };
    b.torus(f.at([m, big, 0.0]), f.dir([1.0, 0.0, 0.0]), big - m, m);
    let glass = [(0.0, 0.0), (big - m, 0.0), (hole_r - 0.01, m), (hole_r * 0.6, m + 0.04), (0.0, m + 0.05)];
    b.lathe_along(f.at([m + 0.01, big, 0.0]), f.at([-1.0, big, 0.0]), &glass);
    f.cuboid(b, [m, 2.0 * big - 0.01, 0.0], [0.03, 0.03, 0.06]);
    f.cuboid(b, [0.0, 0.0, 0.0], [0.03, 0.03, 0.08]);
    // control panel
    let pz = h - panel_h / 2.0;
    b.cuboid([d / 2.0 - t / 2.0, 0.0, pz], [t, w, panel_h]);
    b.cuboid([d / 2.0 + 0.005, -w / 2.0 + 0.12, pz], [0.012_f64.max(th), 0.18, panel_h * 0.6]);
    knob(b, &WORLD, [d / 2.0, w * 0.12, pz], (panel_h * 0.3).max(th));
    b.cuboid([d / 2.0 + 0.003, w * 0.3, pz + panel_h * 0.15], [0.006_f64.max(th), 0.08, panel_h * 0.3]);
    for k in 0..b.int(2, 4) {
        let y = w * 0.26 + k as f64 * 0.03;
        b.cuboid([d / 2.0 + 0.004, y, pz - panel_h * 0.22], [0.008_f64.max(th), 0.02, 0.015_f64.max(th)]);
    }
}

fn top_loader(b: &mut Builder) {
    let (w, d, h) = (b.r(0.6, 0.7), b.r(0.6, 0.7), b.r(0.88, 0.95));
    let open = if b.chance(0.6) { b.r(1.2, 1.7) } else { 0.0 };
    let ch = b.r(0.12, 0.2); // console height
    let th = thin_limit([d, w, h + ch.max(if open > 0.0 { d * 0.7 } else { 0.0 })]);
    let t = b.r(0.015, 0.025).max(th);
    let foot = b.r(0.015, 0.03);
    let zc = (foot + h - t) / 2.0;
    front_open_carcass(b, [0.0, 0.0, zc], [d, w, h - t - foot], t, true);
    b.cuboid([(d - t) / 2.0, 0.0, zc], [t, w - 2.0 * t, h - t - foot]);
    for (sx, sy) in CORNERS {
        b.post(sx * (d / 2.0 - 0.05), sy * (w / 2.0 - 0.05), 0.02, 0.0, foot + 0.005);
    }
    // the deck with the opening, the console behind it
    let cd = b.r(0.08, 0.12);
    let hole_r = ((d - cd) / 2.0 - 0.06).min(w / 2.0 - 0.06);
    let hx = cd / 2.0;
    holed_plate(b, Isometry3::translation(0.0, 0.0, h - t / 2.0), [d / 2.0, w / 2.0], [hx, 0.0, hole_r], t);
    b.cuboid([-d / 2.0 + cd / 2.0, 0.0, h + ch / 2.0], [cd, w, ch]);
    knob(b, &WORLD, [-d / 2.0 + cd, -w * 0.3, h + ch / 2.0], (ch * 0.25).max(th));
    knob(b, &WORLD, [-d / 2.0 + cd, w * 0.3, h + ch / 2.0], (ch * 0.2).max(th));
    b.cuboid([-d / 2.0 + cd + 0.003, 0.0, h + ch / 2.0], [0.006_f64.max(th), 0.12, ch * 0.35]);
    // tub and agitator or impeller
    let tr = hole_r + 0.02;
    let (tz, depth) = (foot + t + 0.1, h - t - foot - t - 0.12);
    let wall = 0.012;
    b.lathe([hx, 0.0, tz], &[(0.0, 0.0), (tr, 0.0), (tr, depth), (tr - wall, depth), (tr - wall, wall), (0.0, wall)]);
    if b.chance(0.5) {
        let ar = b.r(0.05, 0.08);
        let ah = depth * b.r(0.6, 0.8);
        b.lathe(
            [hx, 0.0, tz + wall - 0.005],
            &[(0.0, 0.0), (ar * 1.6, 0.0), (ar * 1.4, 0.06), (ar, 0.1), (ar * 0.7, ah), (0.0, ah)],
        );
        for k in 0..4 {
            let a = TAU * k as f64 / 4.0;
            b.beam(
                [hx, 0.0, tz + 0.05],
                [hx + ar * 2.2 * a.cos(), ar * 2.2 * a.sin(), tz + 0.05],
                0.015_f64.max(th),
                0.06,
            );
        }
    } else {
        b.post(hx, 0.0, tr * 0.6, tz + wall - 0.005, tz + wall + 0.03);
    }
    // lid, hinged at the opening's back edge
    let (lx0, lx1) = (-d / 2.0 + cd + 0.01, d / 2.0 - 0.03);
    let lid = Frame { o: [lx0, 0.0, h], rpy: [0.0, -open, 0.0] };
    lid.cuboid(b, [(lx1 - lx0) / 2.0, 0.0, t / 2.0], [lx1 - lx0, w - 0.06, t]);
    lid.cuboid(b, [lx1 - lx0 - 0.02, 0.0, t + 0.008], [0.03, 0.12, 0.016_f64.max(th)]);
}

/// Clock: a wall clock standing on its rim (a bezel round a recessed dial,
/// sunburst rays by chance), a mantel clock (a camel-back case on a plinth
/// and bun feet, a ringed dial), a grandfather clock (a plinth, a trunk with
/// a glazed door's frame round a pendulum and weights, a hood with the dial
/// between columns under an arched or flat crest) or an alarm clock (a drum
/// on four legs, two bells with a hammer, a winding key). Each dial has hour
/// marks and hands at a drawn time.
fn clock(b: &mut Builder) {
    match b.int(0, 3) {
        0 => wall_clock(b),
        1 => mantel_clock(b),
        2 => grandfather_clock(b),
        _ => alarm_clock(b),
    }
}

/// A dial's marks and hands at `c`, in the plane facing +x, dial radius `r`:
/// twelve hour marks (longer at the quarters), hour and minute hands at a
/// drawn time, a second hand by chance, the centre boss.
fn clock_face(b: &mut Builder, c: [f64; 3], r: f64, th: f64) {
    let mt = (r * 0.02).max(th * 1.05); // how far each layer stands off the dial
    let at = |layer: f64| [c[0] + mt * layer, c[1], c[2]];
    for k in 0..12 {
        let quarter = k % 3 == 0;
        let long = r * if quarter { 0.18 } else { 0.1 };
        let wd = (r * 0.035).max(th) * if quarter { 1.5 } else { 1.0 };
        radial(b, at(0.5), TAU * k as f64 / 12.0, [r * 0.86 - long.max(th), r * 0.86], [mt, wd]);
    }
    let hour = b.r(0.0, TAU);
    let minute = b.r(0.0, TAU);
    radial(b, at(1.5), hour, [-0.1 * r, 0.5 * r], [mt, (r * 0.07).max(th)]);
    radial(b, at(2.5), minute, [-0.12 * r, 0.8 * r], [mt, (r * 0.045).max(th)]);
    if b.chance(0.5) {
        let second = b.r(0.0, TAU);
        radial(b, at(3.5), second, [-0.2 * r, 0.85 * r], [mt, th]);
    }
    b.cylinder(at(0.0), at(4.0), (r * 0.05).max(th));
}

fn wall_clock(b: &mut Builder) {
    let (r, dep) = (b.r(0.12, 0.2), b.r(0.035, 0.06));
    let sunburst = b.chance(0.35);
    let reach = if sunburst { r * b.r(1.5, 1.9) } else { r };
    let th = thin_limit([dep + 0.03, 2.0 * reach, 2.0 * reach]);
    let zc = reach;
    let rim = (r * b.r(0.06, 0.12)).max(th);
    let face = dep * 0.35;
    // the bezel: a shallow tray opening to the front, its floor the dial
    b.lathe_along(
        [0.0, 0.0, zc],
        [dep, 0.0, zc],
        &[(0.0, 0.0), (r, 0.0), (r, dep), (r - rim, dep), (r - rim, face), (0.0, face)],
    );
    clock_face(b, [face, 0.0, zc], r - rim, th);
    if sunburst {
        let n = 2 * b.int(6, 8);
        for k in 0..n {
            let a = TAU * k as f64 / n as f64;
            let tip = if k % 2 == 0 { reach - 0.015 } else { r + (reach - r) * 0.6 };
            radial(b, [dep / 2.0, 0.0, zc], a, [r * 0.95, tip], [(dep * 0.4).max(th), (r * 0.05).max(th)]);
            if k % 2 == 0 {
                b.sphere([dep / 2.0, tip * a.sin(), zc + tip * a.cos()], 0.015_f64.max(th));
            }
        }
    } else if b.chance(0.5) {
        // hanging loop at the back
        b.torus([-0.004, 0.0, zc + r - 0.03], [1.0, 0.0, 0.0], 0.015, 0.004_f64.max(th / 2.0));
    }
}

fn mantel_clock(b: &mut Builder) {
    let (w, d) = (b.r(0.3, 0.45), b.r(0.09, 0.14));
    let he = b.r(0.1, 0.15); // height at the ends
    let hm = he + b.r(0.08, 0.15); // height at the hump
    let base_h = b.r(0.025, 0.04);
    let th = thin_limit([d + 0.04, w + 0.04, hm + base_h + 0.04]);
    let rf = 0.012_f64.max(th);
    for (sx, sy) in CORNERS {
        b.sphere([sx * (d / 2.0), sy * (w / 2.0 - 0.01), rf], rf);
    }
    b.cuboid([0.0, 0.0, 2.0 * rf + base_h / 2.0 - 0.002], [d + 0.03, w + 0.03, base_h]);
    let z0 = 2.0 * rf + base_h - 0.002;
    let mut case = vec![[-w / 2.0, 0.0], [w / 2.0, 0.0]];
    case.extend((0..=16).map(|k| {
        let y = w / 2.0 - w * k as f64 / 16.0;
        [y, he + (hm - he) * (0.5 + 0.5 * (PI * y / (w / 2.0)).cos())]
    }));
    b.prism(&case, d, Isometry3::translation(0.0, 0.0, z0) * yz_plane(0.0));
    let r = (hm * 0.38).min(w * 0.3);
    let zc = z0 + (hm * 0.5).max(r + 0.02);
    let dial = 0.004_f64.max(th);
    b.cylinder([d / 2.0 - 0.002, 0.0, zc], [d / 2.0 + dial, 0.0, zc], r);
    b.torus([d / 2.0 + dial, 0.0, zc], [1.0, 0.0, 0.0], r, (r * 0.08).max(th / 2.0));
    clock_face(b, [d / 2.0 + dial, 0.0, zc], r * 0.9, th);
    if b.chance(0.5) {
        b.sphere([0.0, 0.0, z0 + hm + 0.015], 0.02);
    }
}

fn grandfather_clock(b: &mut Builder) {
    let (h, w, d) = (b.r(1.8, 2.2), b.r(0.42, 0.55), b.r(0.25, 0.32));
    let th = thin_limit([d + 0.05, w + 0.05, h + 0.1]);
    let (base_h, hood_h) = (b.r(0.3, 0.45), b.r(0.42, 0.55));
    let (tw, td) = (w * b.r(0.72, 0.85), d * 0.85);
    let t = 0.02_f64.max(th);
    let feet = 0.04;
    for (sx, sy) in CORNERS {
        b.cuboid([sx * (d / 2.0 - 0.03), sy * (w / 2.0 - 0.03), feet / 2.0], [0.06, 0.06, feet]);
    }
    b.cuboid([0.0, 0.0, feet + base_h / 2.0], [d, w, base_h]);
    // trunk: an open-fronted box with a door frame, the pendulum and weights inside
    let (z1, z2) = (feet + base_h, h - hood_h);
    front_open_carcass(b, [-(d - td) / 2.0, 0.0, (z1 + z2) / 2.0], [td, tw, z2 - z1], t, true);
    let front = td / 2.0 - (d - td) / 2.0;
    let door = Frame { o: [front, 0.0, 0.0], rpy: [0.0; 3] };
    frame_strips(b, &door, [-tw / 2.0, tw / 2.0], [z1 + 0.03, z2 - 0.03], t, 0.05);
    let rod = (th * 0.6).max(0.004);
    let zb = z1 + b.r(0.2, 0.35);
    b.cylinder([0.0, 0.0, z2 + 0.05], [0.0, 0.0, zb], rod);
    b.cylinder([-th, 0.0, zb], [th, 0.0, zb], (tw * 0.18).min(0.09));
    let nw = b.int(2, 3);
    for k in 0..nw {
        let y = (k as f64 - (nw - 1) as f64 / 2.0) * tw * 0.25;
        let zw = z2 - b.r(0.25, 0.5);
        b.cylinder([-0.04, y, z2], [-0.04, y, zw + 0.2], rod);
        b.post(-0.04, y, 0.03, zw, zw + 0.2);
    }
    // hood with the dial between two columns, under a crest
    b.cuboid([0.0, 0.0, z2 + hood_h / 2.0], [d + 0.02, w + 0.02, hood_h]);
    let r = (w * 0.36).min(hood_h * 0.4);
    let zc = z2 + hood_h * 0.5;
    let dial = 0.006_f64.max(th);
    b.cylinder([d / 2.0, 0.0, zc], [d / 2.0 + 0.01 + dial, 0.0, zc], r);
    clock_face(b, [d / 2.0 + 0.01 + dial, 0.0, zc], r * 0.92, th);
    for s in [-1.0, 1.0] {
        b.post(d / 2.0 + 0.03, s * (w / 2.0 - 0.015), 0.02_f64.max(th / 2.0), z2, h);
    }
    if b.chance(0.5) {
        let mut crest = vec![[-w / 2.0 - 0.01, 0.0], [w / 2.0 + 0.01, 0.0]];
        crest.extend((0..=10).map(|k| {
            let a = PI * k as f64 / 10.0;
            [(w / 2.0) * a.cos(), 0.02 + 0.12 * a.sin()]
        }));
        b.prism(&crest, d * 0.6, Isometry3::translation(0.0, 0.0, h) * yz_plane(0.05));
    } else {
        b.cuboid([0.0, 0.0, h + 0.02], [d + 0.06, w + 0.06, 0.04]);
    }
    if b.chance(0.6) {
        for y in [-w / 2.0 + 0.03, 0.0, w / 2.0 - 0.03] {
            b.sphere([0.05, y, h + 0.06 + if y == 0.0 { 0.1 } else { 0.0 }], 0.03);
        }
    }
}

fn alarm_clock(b: &mut Builder) {
    let (r, dep, leg) = (b.r(0.05, 0.075), b.r(0.035, 0.055), b.r(0.015, 0.03));
    let th = thin_limit([dep + 0.04, 2.0 * r + 0.06, 2.0 * r + leg + r]);
    let zc = leg + r;
    b.cylinder([-dep / 2.0, 0.0, zc], [dep / 2.0, 0.0, zc], r);
    b.torus([dep / 2.0, 0.0, zc], [1.0, 0.0, 0.0], r * 0.95, (r * 0.08).max(th / 2.0));
    clock_face(b, [dep / 2.0, 0.0, zc], r * 0.82, th);
    // two bells, mouths towards the body, on posts; a hammer between them
    let br = r * b.r(0.45, 0.6);
    let lean = b.r(0.45, 0.7);
    let post = 0.004_f64.max(th / 2.0);
    for s in [-1.0, 1.0] {
        let (dy, dz) = ((s * lean).sin(), lean.cos());
        let at = |k: f64| [0.0, k * dy, zc + k * dz];
        b.cylinder(at(r - 0.01), at(r + 0.015), post);
        b.lathe_along(at(r + 0.012), at(r + 0.012 + br * 0.8), &dome_profile(br, br * 0.8, 0.004));
    }
    b.post(0.0, 0.0, post, zc + r - 0.005, zc + r + 0.03);
    b.sphere([0.0, 0.0, zc + r + 0.03], 0.008_f64.max(th));
    for (sx, sy) in CORNERS {
        let top = [sx * dep * 0.3, sy * r * 0.5, zc - r * 0.8];
        b.cylinder(top, [sx * dep * 0.45, sy * r * 0.75, post], post * 1.2);
    }
    // winding key at the back
    b.cylinder([-dep / 2.0, 0.0, zc], [-dep / 2.0 - 0.015, 0.0, zc], 0.005_f64.max(th / 2.0));
    b.cuboid([-dep / 2.0 - 0.018, 0.0, zc], [0.006_f64.max(th), 0.03, 0.015]);
}

/// Seat on four legs (or a pedestal), a backrest of slats or a panel, arms
/// and stretchers by chance.
fn chair(b: &mut Builder) {
    let (w, d) = (b.r(0.42, 0.58), b.r(0.42, 0.55));
    let seat_h = b.r(0.42, 0.50);
    let seat_t = b.r(0.03, 0.06);
    let leg = b.r(0.025, 0.045);
    b.cuboid([0.0, 0.0, seat_h - seat_t / 2.0], [d, w, seat_t]);
    let back_h = b.r(0.35, 0.55);
    let back_x = -d / 2.0 + leg / 2.0;
    if b.chance(0.2) {
        // office chair: pedestal and five feet
        b.post(0.0, 0.0, 0.03, 0.06, seat_h - seat_t);
        for k in 0..5 {
            let a = std::f64::consts::TAU * k as f64 / 5.0;
            b.beam([0.0, 0.0, 0.04], [0.3 * a.cos(), 0.3 * a.sin(), 0.04], 0.04, 0.04);
            b.post(0.3 * a.cos(), 0.3 * a.sin(), 0.025, 0.0, 0.05);
        }
    } else {
        for (x, y) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            let (px, py) = (x * (d / 2.0 - leg), y * (w / 2.0 - leg));
            if b.chance(0.5) {
                b.post(px, py, leg / 2.0, 0.0, seat_h - seat_t);
            } else {
                b.cuboid([px, py, (seat_h - seat_t) / 2.0], [leg, leg, seat_h - seat_t]);
            }
        }
        if b.chance(0.6) {
            let z = b.r(0.12, 0.2);
            for y in [1.0, -1.0] {
                b.cuboid([0.0, y * (w / 2.0 - leg), z], [d - 2.0 * leg, leg * 0.6, leg * 0.6]);
            }
        }
    }
    // back posts and a panel or slats
    for y in [1.0, -1.0] {
        b.cuboid([back_x, y * (w / 2.0 - leg / 2.0), seat_h + back_h / 2.0], [leg, leg, back_h]);
    }
    if b.chance(0.5) {
        b.cuboid([back_x, 0.0, seat_h + back_h * 0.6], [leg * 0.8, w - 2.0 * leg, back_h * 0.7]);
    } else {
        let n = b.int(2, 4);
        for k in 0..n {
            let z = seat_h + back_h * (0.3 + 0.65 * k as f64 / (n - 1).max(1) as f64);
            b.cuboid([back_x, 0.0, z], [leg * 0.8, w - 2.0 * leg, 0.04]);
        }
    }
    if b.chance(0.35) {
        let arm_h = seat_h + b.r(0.18, 0.25);
        for y in [1.0, -1.0] {
            b.cuboid([0.0, y * (w / 2.0 + 0.02), arm_h], [d, 0.05, 0.03]);
            b.cuboid([d / 2.0 - 0.04, y * (w / 2.0 + 0.02), (seat_h + arm_h) / 2.0], [0.03, 0.03, arm_h - seat_h]);
        }
    }
}
