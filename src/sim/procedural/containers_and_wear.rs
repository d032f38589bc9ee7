//! Containers and things worn: birdhouses, baskets, bags, helmets, caps.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use nalgebra::Point3;

use super::shells::*;
use super::{Builder, Generator};

/// The categories of this file.
pub(super) const CATEGORIES: &[(&str, Generator)] =
    &[("birdhouse", birdhouse), ("basket", basket), ("bag", bag), ("helmet", helmet), ("cap", cap)];

/// A wooden box house: floor, side walls, back wall and a front wall of two
/// halves round the entrance hole, so the hollow inside shows through it;
/// roof, perch. Seeded: gable roof (two overhanging panels, ridge, chimney by
/// chance) or shed roof (one sloped panel over trapezoid sides); round or
/// square hole; standing on its floor, on a post with a foot, or hanging
/// from a ring.
fn birdhouse(b: &mut Builder) {
    let (d, w) = (b.r(0.14, 0.2), b.r(0.14, 0.2));
    let hw = b.r(0.16, 0.24);
    let t = b.r(0.012, 0.018);
    let gable = b.chance(0.65);
    let mount = b.int(0, 2); // on its floor, on a post, hanging
    let z0 = if mount == 1 { b.r(0.25, 0.4) } else { 0.0 };
    if mount == 1 {
        b.cuboid([0.0, 0.0, 0.01], [0.2, 0.2, 0.02]);
        b.cuboid([0.0, 0.0, z0 / 2.0], [0.04, 0.04, z0]);
    }
    let zb = z0 + t;
    b.cuboid([0.02, 0.0, z0 + t / 2.0], [d + 0.04, w, t]);
    let (rise, hf) = if gable { (w * b.r(0.35, 0.6), hw) } else { (0.0, hw + d * b.r(0.25, 0.45)) };
    let (ze, zf) = (zb + hw, zb + hf);
    // side walls: plain boards under a gable, trapezoids under a shed roof
    for s in [1.0, -1.0] {
        let y = s * (w / 2.0 - t / 2.0);
        b.prism_xz(&[[-d / 2.0, zb], [d / 2.0, zb], [d / 2.0, zf], [-d / 2.0, ze]], t, y);
    }
    let wall = |top_edge: f64, peak: f64| {
        [[-w / 2.0, zb], [w / 2.0, zb], [w / 2.0, top_edge], [0.0, top_edge + peak], [-w / 2.0, top_edge]]
    };
    b.prism_yz(&wall(ze, rise), t, -d / 2.0 + t / 2.0);
    let zh = zb + hw * b.r(0.55, 0.7);
    let rh = b.r(0.014, 0.02);
    let round = b.chance(0.7);
    let notch: Vec<[f64; 2]> = if round {
        (1..8).map(|k| (PI * k as f64 / 8.0, rh)).map(|(a, r)| [r * a.sin(), zh + r * a.cos()]).collect()
    } else {
        vec![[rh, zh + rh], [rh, zh - rh]]
    };
    let mut half = vec![[0.0, zb], [w / 2.0, zb], [w / 2.0, zf], [0.0, zf + rise], [0.0, zh + rh]];
    half.extend(notch);
    half.push([0.0, zh - rh]);
    let other: Vec<[f64; 2]> = half.iter().map(|p| [-p[0], p[1]]).collect();
    for outline in [half, other] {
        b.prism_yz(&outline, t, d / 2.0 - t / 2.0);
    }
    let perch = d / 2.0 + b.r(0.04, 0.07);
    b.cylinder([d / 2.0 - t, 0.0, zh - rh - 0.025], [perch, 0.0, zh - rh - 0.025], 0.005);
    let over = b.r(0.02, 0.05);
    let top = if gable {
        let a = (rise / (w / 2.0)).atan();
        let slope = (w / 2.0).hypot(rise);
        for s in [1.0, -1.0] {
            let (sa, ca) = (a.sin(), a.cos());
            let c =
                [0.0, s * (w / 4.0 + ca * over / 2.0 + sa * t / 2.0), ze + rise / 2.0 - sa * over / 2.0 + ca * t / 2.0];
            b.cuboid_rot(c, [d + 2.0 * over, slope + over, t], [-s * a, 0.0, 0.0]);
        }
        b.cylinder([-d / 2.0 - over, 0.0, ze + rise + t * 0.6], [d / 2.0 + over, 0.0, ze + rise + t * 0.6], t * 0.8);
        if b.chance(0.35) {
            let cy = w * 0.22;
            b.cuboid([-d * 0.15, cy, ze + rise * 0.6 + 0.02], [0.03, 0.03, rise * 0.5 + 0.04]);
        }
        ze + rise + t * 1.4
    } else {
        let a = ((hf - hw) / d).atan();
        let c = [0.0, 0.0, zb + (hf + hw) / 2.0 + t / 2.0];
        b.cuboid_rot(c, [d.hypot(hf - hw) + 2.0 * over, w + 2.0 * over, t], [0.0, -a, 0.0]);
        zb + hf + t
    };
    if mount == 2 {
        b.torus([0.0, 0.0, top + 0.02], [0.0, 1.0, 0.0], 0.02, 0.004);
    }
}

/// A woven basket. Seeded: round or oval (a hollow lathed bowl, flaring,
/// with a rolled rim and weave bands), or a slatted box (floor, corner posts,
/// boards with gaps between, rim; a picnic lid with one flap open by
/// chance); an arched handle over the top or two ear handles at the ends.
fn basket(b: &mut Builder) {
    let slatted = b.chance(0.4);
    let h = b.r(0.12, 0.3);
    let (hx, hy);
    if slatted {
        let (lx, ly) = (b.r(0.3, 0.45), b.r(0.2, 0.3));
        let t = 0.008;
        b.cuboid([0.0, 0.0, t / 2.0], [lx, ly, t]);
        for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            b.post(sx * (lx / 2.0 - 0.01), sy * (ly / 2.0 - 0.01), 0.012, 0.0, h);
        }
        let boards = b.int(3, 5);
        let bh = h / (boards as f64 * 1.6);
        for k in 0..boards {
            // boards spaced up the wall, the top one under the rim
            let z = h - bh * (0.5 + 1.6 * (boards - 1 - k) as f64);
            for s in [1.0, -1.0] {
                b.cuboid([0.0, s * (ly / 2.0 - t / 2.0), z], [lx, t, bh]);
                b.cuboid([s * (lx / 2.0 - t / 2.0), 0.0, z], [t, ly, bh]);
            }
        }
        for s in [1.0, -1.0] {
            b.cuboid([0.0, s * (ly / 2.0 - t / 2.0), h - 0.01], [lx + 0.01, 0.015, 0.02]);
            b.cuboid([s * (lx / 2.0 - t / 2.0), 0.0, h - 0.01], [0.015, ly + 0.01, 0.02]);
        }
        if b.chance(0.4) {
            // picnic lid: one flap shut, the other swung open on the middle hinge
            b.cuboid([lx / 4.0, 0.0, h + 0.005], [lx / 2.0, ly + 0.01, 0.01]);
            let a = b.r(1.2, 1.9);
            b.cuboid_rot(
                [-lx / 4.0 * a.cos(), 0.0, h + lx / 4.0 * a.sin()],
                [lx / 2.0, ly + 0.01, 0.01],
                [0.0, a, 0.0],
            );
        }
        (hx, hy) = (lx / 2.0, ly / 2.0);
    } else {
        let rb = b.r(0.09, 0.15);
        let rt = rb * b.r(1.1, 1.45);
        let sy = if b.chance(0.4) { b.r(0.65, 0.85) } else { 1.0 };
        let t = 0.01;
        lathe_oval(b, [0.0; 3], &[(0.0, 0.0), (rb, 0.0), (rt, h), (rt - t, h), (rb - t, t), (0.0, t)], [1.0, sy]);
        lathe_oval(
            b,
            [0.0; 3],
            &[(rt - 1.5 * t, h - 0.012), (rt + 0.008, h - 0.012), (rt + 0.008, h + 0.008), (rt - 1.5 * t, h + 0.008)],
            [1.0, sy],
        );
        let bands = b.int(1, 3);
        for k in 0..bands {
            let z = h * (k as f64 + 1.0) / (bands as f64 + 1.0);
            let r = rb + (rt - rb) * z / h;
            lathe_oval(
                b,
                [0.0; 3],
                &[(r - 0.003, z - 0.006), (r + 0.005, z - 0.006), (r + 0.005, z + 0.006), (r - 0.003, z + 0.006)],
                [1.0, sy],
            );
        }
        (hx, hy) = (rt, rt * sy);
    }
    if b.chance(0.55) {
        // one arched handle from side to side over the top
        let hh = b.r(0.1, 0.25);
        let path: Vec<V3> = (0..=16)
            .map(|k| {
                let a = PI * k as f64 / 16.0;
                [0.0, hy * 0.98 * a.cos(), h - 0.01 + hh * a.sin()]
            })
            .collect();
        let tr = b.r(0.008, 0.013);
        tube(b, &path, tr);
    } else {
        for s in [1.0, -1.0] {
            let ear = arc([s * hx, 0.0, h - 0.03], [s, 0.0, 0.0], [0.0, 0.0, 1.0], 0.035, (-FRAC_PI_2, FRAC_PI_2), 10);
            let ear: Vec<V3> = ear.iter().map(|p| [p[0] - s * 0.01, p[1], p[2]]).collect();
            tube(b, &ear, 0.007);
        }
    }
}

/// A lofted closed soft body along z from `c` (its bottom centre): rounded
/// rectangular sections of half-sizes `half` (x, y) easing into a domed top
/// over the upper `round` of the height `half[2] * 2`.
fn pod(b: &mut Builder, c: V3, half: V3, round: f64) {
    let n = 24;
    let h = 2.0 * half[2];
    let z_r = h * (1.0 - round);
    let ring = |z: f64, f: f64| -> Vec<Point3<f64>> {
        (0..n)
            .map(|i| {
                let a = TAU * i as f64 / n as f64;
                let (cs, sn) = (a.cos(), a.sin());
                Point3::new(
                    c[0] + f * half[0] * cs.signum() * cs.abs().sqrt(),
                    c[1] + f * half[1] * sn.signum() * sn.abs().sqrt(),
                    c[2] + z,
                )
            })
            .collect()
    };
    let mut rings = vec![ring(0.0, 0.9), ring(h * 0.04, 1.0), ring(z_r, 1.0)];
    for k in 1..=5 {
        let f = k as f64 / 5.0;
        rings.push(ring(z_r + (h - z_r) * f, (1.0 - f * f).max(0.0).sqrt().max(0.15)));
    }
    loft(b, &rings, &fan(n));
}

/// A bag. Seeded: open tote (floor and four walls, two arched handles,
/// an outer pocket by chance), backpack (padded body, front pocket, two
/// shoulder straps, top loop, side bottle pocket by chance), duffel (a
/// lofted roll lying along x, two handles, shoulder strap by chance, end
/// pockets) or handbag (trapezoid body with a flap and clasp, handle, feet).
fn bag(b: &mut Builder) {
    match b.int(0, 3) {
        0 => {
            let (lx, ly, h) = (b.r(0.35, 0.45), b.r(0.12, 0.18), b.r(0.3, 0.4));
            let t = 0.006;
            b.cuboid([0.0, 0.0, t / 2.0], [lx, ly, t]);
            for s in [1.0, -1.0] {
                b.cuboid([0.0, s * (ly / 2.0 - t / 2.0), h / 2.0], [lx, t, h]);
                b.cuboid([s * (lx / 2.0 - t / 2.0), 0.0, h / 2.0], [t, ly, h]);
            }
            let (a, hh) = (lx * b.r(0.2, 0.3), b.r(0.15, 0.25));
            for s in [1.0, -1.0] {
                let path: Vec<V3> = (0..=14)
                    .map(|k| {
                        let th = PI * k as f64 / 14.0;
                        [a * th.cos(), s * (ly / 2.0 - t / 2.0), h - 0.04 + (hh + 0.04) * th.sin()]
                    })
                    .collect();
                tube(b, &path, 0.008);
            }
            if b.chance(0.5) {
                b.cuboid([0.0, ly / 2.0 + 0.005, h * 0.4], [lx * 0.5, 0.01, h * 0.35]);
            }
        }
        1 => {
            let (d, w, h) = (b.r(0.15, 0.22), b.r(0.28, 0.34), b.r(0.42, 0.5));
            let round = b.r(0.15, 0.3);
            pod(b, [0.0; 3], [d / 2.0, w / 2.0, h / 2.0], round);
            let ph = h * b.r(0.35, 0.5);
            pod(b, [d / 2.0 - 0.01, 0.0, h * 0.08], [0.04, w * 0.38, ph / 2.0], 0.3);
            for s in [1.0, -1.0] {
                let path = [
                    [-d / 2.0 + 0.01, s * 0.06, h - 0.06],
                    [-d / 2.0 - 0.03, s * 0.09, h * 0.75],
                    [-d / 2.0 - 0.05, s * 0.11, h * 0.45],
                    [-d / 2.0 - 0.03, s * 0.13, h * 0.15],
                    [-d / 2.0 + 0.01, s * 0.13, 0.05],
                ];
                tube(b, &path, 0.012);
            }
            let top = arc([-0.02, 0.0, h - 0.03], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], 0.04, (0.0, PI), 8);
            tube(b, &top, 0.007);
            if b.chance(0.5) {
                b.lathe(
                    [0.0, w / 2.0 + 0.025, 0.04],
                    &[(0.0, 0.0), (0.035, 0.0), (0.035, 0.12), (0.03, 0.12), (0.03, 0.005), (0.0, 0.005)],
                );
            }
        }
        2 => {
            let (lx, r) = (b.r(0.5, 0.7), b.r(0.14, 0.2));
            let n = 20;
            let ring = |x: f64, f: f64| -> Vec<Point3<f64>> {
                (0..n)
                    .map(|i| {
                        let a = TAU * i as f64 / n as f64;
                        let (cs, sn) = (a.cos(), a.sin());
                        let p = 0.6;
                        Point3::new(
                            x,
                            f * r * cs.signum() * cs.abs().powf(p),
                            r + f * r * sn.signum() * sn.abs().powf(p) - (1.0 - f) * r * 0.6,
                        )
                    })
                    .collect()
            };
            let xs = [(-1.0, 0.6), (-0.96, 0.9), (-0.9, 1.0), (0.9, 1.0), (0.96, 0.9), (1.0, 0.6)];
            let rings: Vec<Vec<Point3<f64>>> = xs.iter().map(|&(x, f)| ring(x * lx / 2.0, f)).collect();
            loft(b, &rings, &fan(n));
            for s in [1.0, -1.0] {
                let path: Vec<V3> = (0..=12)
                    .map(|k| {
                        let th = PI * k as f64 / 12.0;
                        [0.13 * th.cos(), s * 0.05, 2.0 * r - 0.01 + 0.11 * th.sin()]
                    })
                    .collect();
                tube(b, &path, 0.01);
                b.cuboid([s * lx / 2.0, 0.0, r * 0.9], [0.02, r * 0.9, r * 0.8]);
            }
            b.cuboid([0.0, 0.0, 2.0 * r], [lx * 0.85, 0.02, 0.012]);
            if b.chance(0.5) {
                let path: Vec<V3> = (0..=16)
                    .map(|k| {
                        let th = PI * k as f64 / 16.0;
                        [lx * 0.45 * th.cos(), -r * 0.6, r + (r + 0.3) * th.sin()]
                    })
                    .collect();
                tube(b, &path, 0.01);
            }
        }
        _ => {
            let (lx, ly, h) = (b.r(0.25, 0.35), b.r(0.1, 0.15), b.r(0.18, 0.26));
            let top = lx * b.r(0.7, 0.9) / 2.0;
            let z0 = 0.01;
            b.prism_xz(&[[-lx / 2.0, z0], [lx / 2.0, z0], [top, z0 + h], [-top, z0 + h]], ly, 0.0);
            let fz = z0 + h * b.r(0.4, 0.6);
            let fw = |z: f64| lx / 2.0 + (top - lx / 2.0) * (z - z0) / h + 0.003;
            b.prism_xz(
                &[[-fw(fz), fz], [fw(fz), fz], [fw(z0 + h), z0 + h + 0.003], [-fw(z0 + h), z0 + h + 0.003]],
                0.006,
                ly / 2.0 + 0.003,
            );
            b.cuboid([0.0, ly / 2.0 + 0.008, fz + 0.015], [0.03, 0.01, 0.03]);
            let path: Vec<V3> = (0..=14)
                .map(|k| {
                    let th = PI * k as f64 / 14.0;
                    [top * 0.7 * th.cos(), 0.0, z0 + h - 0.01 + h * 0.6 * th.sin()]
                })
                .collect();
            tube(b, &path, 0.008);
            for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                b.post(sx * (lx / 2.0 - 0.03), sy * (ly / 2.0 - 0.02), 0.008, 0.0, z0 + 0.005);
            }
        }
    }
}

/// Points along the outside of an ellipsoid (semi-axes `radii` about `c`),
/// `off` proud of it, in the vertical plane at azimuth `az`, from elevation
/// `el.0` to `el.1` (past pi/2 it runs down the far side).
fn meridian(c: V3, radii: V3, off: f64, az: f64, el: (f64, f64)) -> Vec<V3> {
    (0..=16)
        .map(|k| {
            let ph = el.0 + (el.1 - el.0) * k as f64 / 16.0;
            [
                c[0] + (radii[0] + off) * ph.cos() * az.cos(),
                c[1] + (radii[1] + off) * ph.cos() * az.sin(),
                c[2] + (radii[2] + off) * ph.sin(),
            ]
        })
        .collect()
}

/// A flat ring round the z axis at `c`: inner and outer edges given as
/// (x, y) radii at each azimuth by `edge(azimuth, outer)`, from `z.0` to `z.1`
/// above `c` at the inner edge, the outer edge lowered by `droop`.
fn brim_plate(b: &mut Builder, c: V3, edge: impl Fn(f64, bool) -> [f64; 2], z: (f64, f64), droop: f64) {
    let row = |outer: bool, dz: f64| -> Vec<Point3<f64>> {
        (0..RING_SEGMENTS)
            .map(|i| {
                let a = TAU * i as f64 / RING_SEGMENTS as f64;
                let [rx, ry] = edge(a, outer);
                Point3::new(c[0] + rx * a.cos(), c[1] + ry * a.sin(), c[2] + dz - if outer { droop } else { 0.0 })
            })
            .collect()
    };
    grid(b, &[row(false, z.0), row(true, z.0), row(true, z.1), row(false, z.1)], true);
}

/// A hollow shell open below, with its fittings. Seeded: hard hat (round
/// shell, a brim all round or a front peak, ridges, a headband and crossed
/// suspension straps inside), bicycle helmet (long thick shell low at the
/// back, lengthwise ribs with channels between, visor, pads) or motorcycle
/// full-face (deep shell with a face opening, chin bar, visor shut or raised
/// on its pivots, rear spoiler).
fn helmet(b: &mut Builder) {
    match pick(b, &[0.2, 0.4, 0.4]) {
        0 => {
            let r = [b.r(0.14, 0.155), b.r(0.115, 0.13), b.r(0.12, 0.14)];
            let (t, zr) = (0.006, 0.03);
            let c = [0.0, 0.0, zr];
            dome(b, c, r, t, |_| 0.0);
            let full = b.chance(0.4);
            let (bw, peak) = (b.r(0.03, 0.05), b.r(0.04, 0.06));
            let brim = move |a: f64| if full { bw } else { 0.012 + peak * a.cos().max(0.0).powi(2) };
            brim_plate(
                b,
                c,
                |a, outer| if outer { [r[0] + brim(a), r[1] + brim(a)] } else { [r[0] - t / 2.0, r[1] - t / 2.0] },
                (0.0, 0.006),
                0.012,
            );
            tube(b, &meridian(c, r, 0.004, 0.0, (0.25, PI - 0.5)), 0.008);
            for s in [1.0, -1.0] {
                tube(b, &meridian(c, r, 0.002, s * 0.35, (0.3, PI - 0.6)), 0.005);
            }
            brim_plate(
                b,
                [0.0, 0.0, zr + 0.01],
                |_, outer| if outer { [r[0] - 0.02, r[1] - 0.02] } else { [r[0] - 0.026, r[1] - 0.026] },
                (0.0, 0.025),
                0.0,
            );
            for az in [0.0, FRAC_PI_2] {
                tube(b, &meridian(c, [r[0] - 0.03, r[1] - 0.03, r[2] - 0.04], 0.0, az, (0.2, PI - 0.2)), 0.006);
            }
        }
        1 => {
            let r = [b.r(0.15, 0.17), b.r(0.11, 0.12), b.r(0.11, 0.125)];
            let t = 0.02;
            let back = b.r(0.2, 0.35);
            let z0 = r[2] * back.sin();
            let c = [0.0, 0.0, z0];
            dome(b, c, r, t, move |a: f64| -back * (-a.cos()).max(0.0) + 0.05 * a.cos().max(0.0));
            let ribs = b.int(2, 3);
            for k in 0..ribs {
                let y = r[1] * 0.55 * k as f64 / (ribs - 1) as f64;
                for s in [1.0, -1.0] {
                    if k == 0 && s < 0.0 {
                        continue;
                    }
                    let q = (1.0 - (y / r[1]).powi(2)).sqrt() * 1.02;
                    let path: Vec<V3> = (0..=16)
                        .map(|j| {
                            let ph = 0.15 + (PI - 0.15 - 0.15 - back * 0.6) * j as f64 / 16.0;
                            [r[0] * q * ph.cos(), s * y, z0 + r[2] * q * ph.sin()]
                        })
                        .collect();
                    tube(b, &path, 0.012);
                }
            }
            b.cuboid_rot([r[0] * 0.95, 0.0, z0 + r[2] * 0.3], [0.06, r[1] * 1.3, 0.006], [0.0, 0.25, 0.0]);
            for a in [0.0, 1.2, -1.2, PI] {
                let d = [r[0] - t - 0.008, r[1] - t - 0.008];
                b.cuboid([d[0] * a.cos() * 0.9, d[1] * a.sin() * 0.9, z0 + r[2] * 0.4], [0.03, 0.03, 0.05]);
            }
        }
        _ => {
            let r = [b.r(0.15, 0.16), b.r(0.13, 0.14), b.r(0.14, 0.155)];
            let t = 0.02;
            let low: f64 = 0.6;
            let z0 = r[2] * low.sin();
            let c = [0.0, 0.0, z0];
            dome(b, c, r, t, move |a: f64| -low + (low - 0.05) * ((a.cos() - 0.45) / 0.4).clamp(0.0, 1.0));
            shell_patch(b, c, r, t, (-1.1, 1.1), (-low, -0.3));
            let vr = [r[0] + 0.008, r[1] + 0.008, r[2] + 0.008];
            if b.chance(0.5) {
                shell_patch(b, c, vr, 0.006, (-1.05, 1.05), (-0.32, 0.3));
            } else {
                shell_patch(b, c, vr, 0.006, (-1.05, 1.05), (0.3, 0.85));
            }
            for s in [1.0, -1.0] {
                b.cylinder([0.0, s * (r[1] - 0.005), z0 + 0.01], [0.0, s * (r[1] + 0.012), z0 + 0.01], 0.02);
            }
            b.cuboid_rot([-r[0] * 0.8, 0.0, z0 + r[2] * 0.6], [0.05, 0.12, 0.015], [0.0, 0.7, 0.0]);
        }
    }
}

/// A baseball cap: six-panel crown (a thin dome with seams and a button),
/// sweatband inside, the bill. Seeded: snapback (an opening at the back over
/// a strap) or fitted; curved or flat bill, its length; low or high crown;
/// a front patch by chance.
fn cap(b: &mut Builder) {
    let snap = b.chance(0.6);
    let r = [b.r(0.095, 0.105), b.r(0.085, 0.095), b.r(0.085, 0.12)];
    let t = 0.004;
    let curve = if b.chance(0.6) { b.r(0.015, 0.03) } else { 0.003 };
    let (bl, slope) = (b.r(0.065, 0.085), b.r(0.1, 0.25));
    let z0 = curve + slope * bl + 0.006;
    let c = [0.0, 0.0, z0];
    let opening = move |a: f64| {
        let d = (a - PI).abs();
        if snap && d < 0.45 {
            0.4 * (1.0 - (d / 0.45).powi(2))
        } else {
            0.0
        }
    };
    dome(b, c, r, t, opening);
    b.ellipsoid([0.0, 0.0, z0 + r[2]], [0.009, 0.009, 0.005]);
    for k in 0..6 {
        let az = PI * k as f64 / 3.0;
        let from = if snap && k == 3 { 0.45 } else { 0.03 };
        tube(b, &meridian(c, r, 0.0, az, (from, FRAC_PI_2 - 0.08)), 0.0016);
    }
    brim_plate(
        b,
        c,
        |_, outer| if outer { [r[0] - t, r[1] - t] } else { [r[0] - t - 0.004, r[1] - t - 0.004] },
        (0.0, 0.02),
        0.0,
    );
    // the bill, lofted across y: inner edge tucked under the crown's front
    let bw = r[1] * b.r(0.95, 1.05);
    let rings: Vec<Vec<Point3<f64>>> = (0..=16)
        .map(|k| {
            let y = bw * 0.96 * (-1.0 + 2.0 * k as f64 / 16.0);
            let x_in = r[0] * (1.0 - (y / r[1]).powi(2)).max(0.0).sqrt() * 0.9;
            let x_out = x_in + (bl * (1.0 - (y / bw).powi(2)).max(0.0).sqrt()).max(0.01);
            // the inner edge follows the rim; the curve grows towards the tip
            let z = |x: f64| z0 - (x - x_in) / (x_out - x_in) * curve * (y / bw).powi(2) - slope * (x - x_in);
            vec![
                Point3::new(x_in, y, z(x_in)),
                Point3::new(x_out, y, z(x_out)),
                Point3::new(x_out, y, z(x_out) + 0.005),
                Point3::new(x_in, y, z(x_in) + 0.005),
            ]
        })
        .collect();
    loft(b, &rings, &fan(4));
    if snap {
        let path: Vec<V3> = (0..=8)
            .map(|k| {
                let a = PI - 0.45 + 0.9 * k as f64 / 8.0;
                [(r[0] - t / 2.0) * a.cos(), (r[1] - t / 2.0) * a.sin(), z0 + 0.008]
            })
            .collect();
        tube(b, &path, 0.005);
        b.cuboid([-(r[0] - 0.002), 0.0, z0 + 0.01], [0.008, 0.03, 0.012]);
    }
    if b.chance(0.4) {
        shell_patch(b, c, [r[0] + 0.0015, r[1] + 0.0015, r[2] + 0.0015], 0.003, (-0.35, 0.35), (0.2, 0.6));
    }
}
