//! Containers, tableware and electronics.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::shells::{centre_capped_tube, ellipse_arc, push_outward};
use super::{Builder, Generator};

/// The categories of this file.
pub(super) const CATEGORIES: &[(&str, Generator)] = &[
    ("trash_bin", trash_bin),
    ("bottle", bottle),
    ("bowl", bowl),
    ("can", can),
    ("jar", jar),
    ("mug", mug),
    ("flowerpot", flowerpot),
    ("camera", camera),
    ("cellphone", cellphone),
    ("display", display),
    ("earphone", earphone),
    ("faucet", faucet),
    ("keyboard", keyboard),
    ("laptop", laptop),
    ("loudspeaker", loudspeaker),
    ("microphone", microphone),
    ("printer", printer),
    ("remote_control", remote_control),
    ("telephone", telephone),
];

// --- containers ------------------------------------------------------------

/// Waste bin, one of four kinds: a tapered round pail with a rolled rim and by
/// chance two side grips; a straight round pedal bin whose domed lid stands
/// open on its back hinge over a foot pedal; a square bin of four walls and a
/// floor with a lip, by chance a swing flap in a top frame; a wheelie bin with
/// its lid shut or open, handle bar, axle and two wheels.
fn trash_bin(b: &mut Builder) {
    match b.int(0, 3) {
        0 => round_bin(b, false),
        1 => round_bin(b, true),
        2 => square_bin(b),
        _ => wheelie_bin(b),
    }
}

fn round_bin(b: &mut Builder, pedal: bool) {
    let h = b.r(0.3, 0.65);
    let rt = b.r(0.12, 0.19);
    let rb = rt * if pedal { b.r(0.92, 0.98) } else { b.r(0.7, 0.88) };
    let outer = [(rb, 0.0), (rt, h)];
    vessel(b, [0.0; 3], &outer, 0.006, 0.012);
    b.torus([0.0, 0.0, h], [0.0, 0.0, 1.0], rt, 0.008);
    if pedal {
        // domed lid turned up about the hinge behind the rim
        let theta = b.r(0.3, 1.3);
        let (s, c) = theta.sin_cos();
        let reach = rt + 0.012;
        let hinge = [-reach, 0.0, h + 0.012];
        let centre = [hinge[0] + reach * c, 0.0, hinge[2] + reach * s];
        let tip = [centre[0] - s, 0.0, centre[2] + c];
        b.lathe_along(centre, tip, &[(0.0, 0.0), (reach, 0.0), (reach, 0.012), (rt * 0.7, 0.035), (0.0, 0.04)]);
        b.cylinder([hinge[0], -0.05, hinge[2]], [hinge[0], 0.05, hinge[2]], 0.008);
        b.cuboid([-rt - 0.006, 0.0, h - 0.015], [0.02, 0.07, 0.05]);
        // foot band, pedal and its linkage
        ring(b, [0.0; 3], [0.0, 0.0, 1.0], [rb - 0.003, rb + 0.008], 0.035);
        b.cuboid([rb + 0.035, 0.0, 0.03], [0.07, 0.08, 0.015]);
        b.cuboid([rb, 0.0, 0.04], [0.03, 0.06, 0.06]);
    } else if b.chance(0.6) {
        let z = h - 0.07;
        let r = radius_at(&outer, z) - 0.004;
        for s in [-1.0, 1.0] {
            let grip =
                ellipse_arc([0.0, s * r, z], [0.0, s, 0.0], [0.0, 0.0, 1.0], [0.03, 0.03], [-FRAC_PI_2, FRAC_PI_2], 10);
            centre_capped_tube(b, &grip, 0.007);
        }
    }
}

fn square_bin(b: &mut Builder) {
    let (l, w, h) = (b.r(0.25, 0.4), b.r(0.2, 0.3), b.r(0.3, 0.65));
    open_top_box(b, [0.0, 0.0], 0.0, [l, w, h], 0.01);
    for s in [-1.0, 1.0] {
        b.cuboid([s * (l / 2.0 + 0.004), 0.0, h - 0.01], [0.018, w + 0.026, 0.02]);
        b.cuboid([0.0, s * (w / 2.0 + 0.004), h - 0.01], [l + 0.026, 0.018, 0.02]);
    }
    if b.chance(0.5) {
        // swing top: a frame round an opening, the flap turned on its pivot rod
        let z = h + 0.015;
        for s in [-1.0, 1.0] {
            b.cuboid([s * l * 0.375, 0.0, z], [l * 0.25 + 0.02, w + 0.02, 0.03]);
            b.cuboid([0.0, s * (w / 2.0 - 0.005), z], [l * 0.5, 0.03, 0.03]);
        }
        let tilt = b.r(0.15, 0.5);
        b.cuboid_rot([0.0, 0.0, z], [l * 0.48, w - 0.045, 0.008], [0.0, tilt, 0.0]);
        b.cylinder([0.0, -w / 2.0, z], [0.0, w / 2.0, z], 0.006);
    }
}

fn wheelie_bin(b: &mut Builder) {
    let (l, w, h) = (b.r(0.55, 0.75), b.r(0.48, 0.6), b.r(0.85, 1.05));
    let (wr, z0) = (b.r(0.09, 0.11), 0.06);
    open_top_box(b, [0.0, 0.0], z0, [l, w, h - z0], 0.015);
    b.cuboid([l / 2.0 - 0.05, 0.0, z0 / 2.0 + 0.005], [0.06, w * 0.8, z0 + 0.01]);
    let ax = -l / 2.0 - 0.02;
    b.cylinder([ax, -w / 2.0 - 0.06, wr], [ax, w / 2.0 + 0.06, wr], 0.015);
    for s in [-1.0, 1.0] {
        b.cylinder([ax, s * (w / 2.0 + 0.015), wr], [ax, s * (w / 2.0 + 0.07), wr], wr);
        b.cylinder([ax, s * (w / 2.0 + 0.065), wr], [ax, s * (w / 2.0 + 0.08), wr], wr * 0.4);
        b.beam([-l / 2.0 + 0.02, s * (w / 2.0 - 0.05), z0 + 0.12], [ax, s * (w / 2.0 - 0.05), wr], 0.04, 0.03);
        b.beam(
            [-l / 2.0 + 0.01, s * (w / 2.0 - 0.08), h - 0.07],
            [-l / 2.0 - 0.06, s * (w / 2.0 - 0.08), h - 0.04],
            0.03,
            0.03,
        );
        b.cuboid([0.0, s * (w / 2.0 + 0.006), h - 0.015], [l + 0.03, 0.02, 0.03]);
    }
    b.cylinder([-l / 2.0 - 0.06, -w / 2.0 + 0.03, h - 0.04], [-l / 2.0 - 0.06, w / 2.0 - 0.03, h - 0.04], 0.016);
    b.cuboid([l / 2.0 + 0.006, 0.0, h - 0.015], [0.02, w, 0.03]);
    let theta = if b.chance(0.5) { 0.0 } else { b.r(0.3, 1.6) };
    hinged_lid(b, [-l / 2.0 - 0.03, 0.0, h + 0.002], [l + 0.06, w + 0.04, 0.025], theta);
}

/// Bottle, hollow, one of four kinds: a wine bottle with a punt under its
/// base, a beer bottle with a long neck and crown cap, a water bottle with
/// grooved ribs and by chance a screw cap, a squat jug with a loop handle.
/// The shoulder is a quarter ellipse into the neck, which ends in a lip.
fn bottle(b: &mut Builder) {
    let capped = b.chance(0.6);
    let kind = b.int(0, 3);
    let (r, h) = match kind {
        0 => (b.r(0.036, 0.042), b.r(0.28, 0.33)),
        1 => (b.r(0.028, 0.033), b.r(0.22, 0.26)),
        2 => (b.r(0.032, 0.04), b.r(0.2, 0.28)),
        _ => (b.r(0.06, 0.08), b.r(0.22, 0.3)),
    };
    let neck = match kind {
        0 => b.r(0.0125, 0.015),
        1 => b.r(0.011, 0.013),
        2 => b.r(0.013, 0.016),
        _ => b.r(0.018, 0.024),
    };
    let body_h = h * match kind {
        0 => b.r(0.55, 0.62),
        1 => b.r(0.45, 0.52),
        2 => b.r(0.6, 0.7),
        _ => b.r(0.6, 0.68),
    };
    let shoulder_h = body_h + h * b.r(0.1, 0.16);
    let mut outer = Vec::new();
    if kind == 0 {
        outer.extend([(r * 0.45, 0.03), (r * 0.8, 0.0)]);
    } else {
        outer.push((r * 0.85, 0.0));
    }
    outer.push((r, 0.008));
    if kind == 2 {
        let n = b.int(3, 6);
        let step = (body_h - 0.04) / n as f64;
        for k in 0..n {
            let z = 0.03 + step * (k as f64 + 0.5);
            outer.extend([(r, z - 0.005), (r - 0.003, z), (r, z + 0.005)]);
        }
    }
    outer.push((r, body_h));
    for i in 1..=5 {
        let t = i as f64 / 5.0 * FRAC_PI_2;
        outer.push((neck + (r - neck) * t.cos(), body_h + (shoulder_h - body_h) * t.sin()));
    }
    let lip = 0.003;
    outer.extend([(neck, h - 0.012), (neck + lip, h - 0.01), (neck + lip, h)]);
    vessel(b, [0.0; 3], &outer, 0.0025, if kind == 0 { 0.036 } else { 0.005 });
    let cap = neck + lip + 0.0015;
    match kind {
        0 if capped => b.post(0.0, 0.0, cap, h - 0.045, h + 0.001), // foil capsule
        1 => b.post(0.0, 0.0, cap, h - 0.008, h + 0.002),
        2 if capped => b.post(0.0, 0.0, cap + 0.001, h - 0.016, h + 0.005),
        3 => {
            let reach = b.r(0.035, 0.05);
            handle_loop(b, [r - 0.002, body_h - 0.01], [r - 0.002, body_h * 0.4], reach, 0.6, 0.008);
            if capped {
                b.post(0.0, 0.0, cap + 0.001, h - 0.02, h + 0.006);
            }
        }
        _ => {}
    }
}

/// Bowl, hollow, one of four kinds: round (quarter-ellipse wall) on a foot
/// ring with a recess under it; conical, straight flared wall; a pasta bowl
/// with a wide flat rim; a mixing bowl with a rolled rim and a handle tab.
fn bowl(b: &mut Builder) {
    let kind = b.int(0, 3);
    let rim = b.r(0.07, 0.14);
    let depth = rim * if kind == 2 { b.r(0.3, 0.4) } else { b.r(0.4, 0.65) };
    let rb = rim * b.r(0.35, 0.5);
    let wall = rim * b.r(0.04, 0.06);
    let foot = kind == 0 || (kind == 2 && b.chance(0.7));
    let mut outer = Vec::new();
    let base = if foot {
        let fh = b.r(0.006, 0.012);
        outer.extend([(rb * 0.8, fh * 0.6), (rb * 0.85, 0.0), (rb, 0.0), (rb * 1.02, fh)]);
        fh
    } else {
        outer.push((rb, 0.0));
        0.0
    };
    for i in 1..=8 {
        let s = i as f64 / 8.0;
        outer.push(if kind == 1 {
            (rb + (rim - rb) * s, base + (depth - base) * s)
        } else {
            let t = s * FRAC_PI_2;
            (rb * 1.02 + (rim - rb * 1.02) * t.sin(), base + (depth - base) * (1.0 - t.cos()))
        });
    }
    vessel(b, [0.0; 3], &outer, wall, base + wall);
    match kind {
        2 => {
            // flat rim round the mouth
            let flange = rim * b.r(0.2, 0.35);
            b.lathe(
                [0.0; 3],
                &[
                    (rim - wall * 0.5, depth - 0.007),
                    (rim + flange, depth - 0.004),
                    (rim + flange, depth),
                    (rim - wall * 0.5, depth),
                ],
            );
        }
        3 => {
            b.torus([0.0, 0.0, depth], [0.0, 0.0, 1.0], rim - wall * 0.3, wall * 0.8);
            b.cuboid([rim + 0.015, 0.0, depth - 0.004], [0.045, 0.05, 0.006]);
            if b.chance(0.5) {
                ring(b, [0.0; 3], [0.0, 0.0, 1.0], [rb * 0.7, rb * 0.9], 0.006);
            }
        }
        _ => {}
    }
}

/// Can, one of three kinds: a drinks can (domed base recess, necked top with
/// a recessed lid, ring pull, by chance pulled up); a ribbed food tin, open
/// with its lid bent up on the seam or shut, rolled rims; a paint tin with a
/// grooved lid, two ears and a wire bail with a grip, tipped to one side.
fn can(b: &mut Builder) {
    match b.int(0, 2) {
        0 => {
            let r = b.r(0.026, 0.034);
            let h = b.r(0.1, 0.17);
            let top = h - 0.004;
            b.lathe(
                [0.0; 3],
                &[
                    (0.0, 0.01),
                    (r * 0.78, 0.0),
                    (r * 0.9, 0.0),
                    (r, 0.012),
                    (r, h - 0.015),
                    (r * 0.82, h - 0.003),
                    (r * 0.82, h),
                    (r * 0.76, h),
                    (r * 0.76, top),
                    (0.0, top),
                ],
            );
            let lift = if b.chance(0.3) { b.r(0.5, 1.2) } else { 0.0 };
            let (s, c) = lift.sin_cos();
            let (pivot, half) = (r * 0.25, r * 0.35);
            b.cuboid_rot(
                [pivot - half * c, 0.0, top + 0.001 + half * s],
                [half * 2.0, r * 0.4, 0.0015],
                [0.0, lift, 0.0],
            );
            b.post(pivot, 0.0, 0.002, top - 0.001, top + 0.002);
        }
        1 => {
            let r = b.r(0.035, 0.055);
            let h = b.r(0.06, 0.12);
            let mut outer = vec![(r, 0.0)];
            let n = b.int(2, 5);
            for k in 0..n {
                let z = 0.012 + (h - 0.024) * (k as f64 + 0.5) / n as f64;
                outer.extend([(r, z - 0.004), (r + 0.0015, z), (r, z + 0.004)]);
            }
            outer.push((r, h));
            b.torus([0.0, 0.0, 0.002], [0.0, 0.0, 1.0], r, 0.002);
            b.torus([0.0, 0.0, h], [0.0, 0.0, 1.0], r, 0.002);
            if b.chance(0.7) {
                vessel(b, [0.0; 3], &outer, 0.0012, 0.002);
                // lid still held on the seam at +x, bent up
                let theta = b.r(0.8, 2.0);
                let (s, c) = theta.sin_cos();
                let centre = [r - r * c, 0.0, h + r * s];
                let n = [s, 0.0, c];
                b.cylinder(
                    [centre[0] - n[0] * 0.0008, 0.0, centre[2] - n[2] * 0.0008],
                    [centre[0] + n[0] * 0.0008, 0.0, centre[2] + n[2] * 0.0008],
                    r * 0.97,
                );
            } else {
                outer.extend([(r * 0.94, h), (r * 0.94, h - 0.003), (0.0, h - 0.003)]);
                b.lathe([0.0; 3], &outer);
            }
        }
        _ => {
            let r = b.r(0.07, 0.09);
            let h = b.r(0.12, 0.19);
            b.lathe(
                [0.0; 3],
                &[
                    (0.0, 0.003),
                    (r * 0.95, 0.0),
                    (r, 0.004),
                    (r, h),
                    (r * 0.96, h),
                    (r * 0.96, h - 0.004),
                    (r * 0.9, h - 0.004),
                    (r * 0.9, h - 0.001),
                    (0.0, h - 0.001),
                ],
            );
            let tip = b.r(-0.9, 0.9);
            let (s, c) = tip.sin_cos();
            let ez = h * 0.8;
            for side in [-1.0, 1.0] {
                b.cuboid([0.0, side * (r + 0.003), ez], [0.02, 0.008, 0.025]);
            }
            let wire = ellipse_arc([0.0, 0.0, ez], [0.0, 1.0, 0.0], [s, 0.0, c], [r + 0.008, r * 0.9], [0.0, PI], 16);
            centre_capped_tube(b, &wire, 0.0022);
            let g = [r * 0.9 * s, 0.0, ez + r * 0.9 * c];
            b.cylinder([g[0], -0.03, g[2]], [g[0], 0.03, g[2]], 0.008);
        }
    }
}

/// Jar, hollow, one of three kinds: a mason jar (shoulder, threaded neck,
/// band lid); an apothecary jar (wide body, narrow neck, domed lid with a ball
/// knob); a bulbous ginger jar with a domed lid and knob. By chance the lid
/// lies on the table beside the open jar (a mason lid upside down).
fn jar(b: &mut Builder) {
    let lid_off = b.chance(0.35);
    let kind = b.int(0, 2);
    let (r, h) = match kind {
        0 => (b.r(0.035, 0.05), b.r(0.1, 0.17)),
        1 => (b.r(0.06, 0.085), b.r(0.15, 0.25)),
        _ => (b.r(0.06, 0.085), b.r(0.14, 0.2)),
    };
    let neck = r * match kind {
        0 => b.r(0.78, 0.88),
        1 => b.r(0.55, 0.65),
        _ => b.r(0.5, 0.6),
    };
    let wall = 0.003;
    let mut outer = Vec::new();
    if kind == 2 {
        // ellipse bulging at 45 % of the height, narrowing into the neck
        let (hc, a) = (0.45 * h, 0.5 * h);
        for i in 0..=8 {
            let z = 0.85 * h * i as f64 / 8.0;
            outer.push(((r * (1.0 - ((z - hc) / a).powi(2)).sqrt()).max(neck), z));
        }
        outer.push((neck, h));
    } else {
        let body = h * if kind == 0 { 0.75 } else { 0.72 };
        let top = if kind == 0 { h - 0.018 } else { body + 0.03 };
        outer.extend([(r * 0.92, 0.0), (r, 0.006), (r, body)]);
        for i in 1..=4 {
            let t = i as f64 / 4.0 * FRAC_PI_2;
            outer.push((neck + (r - neck) * t.cos(), body + (top - body) * t.sin()));
        }
        outer.push((neck, h));
    }
    vessel(b, [0.0; 3], &outer, wall, 0.006);
    let lid_r = neck + 0.005;
    if kind == 0 {
        for k in 0..3 {
            b.torus([0.0, 0.0, h - 0.004 - 0.005 * k as f64], [0.0, 0.0, 1.0], neck, 0.0015);
        }
    }
    // the lid on the jar, or on the table beside the open jar
    let (x, z) = if lid_off { (r + lid_r + b.r(0.015, 0.04), 0.0) } else { (0.0, h) };
    match kind {
        0 if lid_off => vessel(b, [x, 0.0, 0.0], &[(lid_r * 0.97, 0.0), (lid_r, 0.014)], 0.0018, 0.003),
        0 => {
            ring(b, [0.0, 0.0, h - 0.016], [0.0, 0.0, 1.0], [neck + 0.0005, lid_r], 0.018);
            b.post(0.0, 0.0, lid_r - 0.001, h - 0.001, h + 0.003);
        }
        _ => {
            let dome = if kind == 1 { 0.025 } else { 0.035 };
            b.lathe(
                [x, 0.0, z],
                &[(0.0, 0.0), (lid_r + 0.004, 0.0), (lid_r + 0.004, 0.01), (lid_r * 0.6, dome * 0.8), (0.0, dome)],
            );
            if !lid_off {
                b.post(0.0, 0.0, neck - wall - 0.0005, h - 0.015, h);
            }
            if kind == 1 {
                b.sphere([x, 0.0, z + dome + 0.008], 0.012);
            } else {
                b.post(x, 0.0, 0.008, z + dome - 0.004, z + dome + 0.012);
                b.ellipsoid([x, 0.0, z + dome + 0.014], [0.012, 0.012, 0.007]);
            }
        }
    }
}

/// Mug, hollow, one of four kinds: straight, tapered (wider at the rim),
/// barrel (bulging), or an espresso cup standing in its saucer. The handle
/// is a C (round) or D (squared) loop, or a small ring on the espresso cup.
fn mug(b: &mut Builder) {
    let squared = b.chance(0.5);
    let kind = b.int(0, 3);
    let (r, h) = if kind == 3 { (b.r(0.026, 0.032), b.r(0.05, 0.065)) } else { (b.r(0.038, 0.048), b.r(0.085, 0.115)) };
    let z0 = if kind == 3 {
        let rs = b.r(0.06, 0.075);
        vessel(b, [0.0; 3], &[(rs * 0.55, 0.0), (rs * 0.9, 0.008), (rs, 0.013)], 0.003, 0.004);
        0.004
    } else {
        0.0
    };
    let outer: Vec<(f64, f64)> = match kind {
        0 => vec![(r * 0.95, 0.0), (r, 0.005), (r, h)],
        1 => vec![(r * 0.9, 0.0), (r, 0.006), (r * b.r(1.12, 1.3), h)],
        2 => (0..=6)
            .map(|i| {
                let s = i as f64 / 6.0;
                (r * (0.9 + 0.14 * (PI * s).sin()), h * s)
            })
            .collect(),
        _ => vec![(r * 0.6, 0.0), (r * 0.75, 0.006), (r * 0.95, h * 0.4), (r * 1.15, h)],
    };
    vessel(b, [0.0, 0.0, z0], &outer, 0.004, 0.007);
    let (zt, zb) = if kind == 3 { (h * 0.8, h * 0.35) } else { (h * b.r(0.75, 0.85), h * b.r(0.15, 0.25)) };
    let top = [radius_at(&outer, zt) - 0.0015, z0 + zt];
    let bottom = [radius_at(&outer, zb) - 0.0015, z0 + zb];
    let (reach, square, thick) = match kind {
        3 => (0.018, 1.0, 0.004),
        _ if squared || kind == 1 => (b.r(0.025, 0.035), 0.4, b.r(0.005, 0.007)),
        _ => (b.r(0.025, 0.035), 1.0, b.r(0.005, 0.007)),
    };
    handle_loop(b, top, bottom, reach, square, thick);
}

/// Flower pot: a tapered round pot with a thickened rim band (hollow lathe)
/// or a square planter of four walls and a floor with a lip; by chance a
/// drainage saucer under it; soil; and a plant: none, a succulent rosette of
/// spindle leaves, a cactus with arms, or leafy stems.
fn flowerpot(b: &mut Builder) {
    let square = b.chance(0.3);
    let h = b.r(0.12, 0.3);
    let rt = h * b.r(0.5, 0.7);
    let saucer = b.chance(0.5);
    let z0 = if saucer { 0.004 } else { 0.0 };
    let wall = 0.009;
    let (soil_z, soil_r) = if square {
        let s = 2.0 * rt;
        if saucer {
            open_top_box(b, [0.0, 0.0], 0.0, [s + 0.04, s + 0.04, 0.025], 0.005);
        }
        open_top_box(b, [0.0, 0.0], z0, [s, s, h], 0.012);
        for k in [-1.0, 1.0] {
            b.cuboid([k * (s / 2.0 + 0.004), 0.0, z0 + h - 0.012], [0.02, s + 0.028, 0.024]);
            b.cuboid([0.0, k * (s / 2.0 + 0.004), z0 + h - 0.012], [s + 0.028, 0.02, 0.024]);
        }
        let z = z0 + h * 0.85;
        b.cuboid([0.0, 0.0, z - 0.01], [s - 0.024, s - 0.024, 0.02]);
        (z, rt - 0.012)
    } else {
        let rb = rt * b.r(0.65, 0.8);
        let band = h * b.r(0.15, 0.22);
        let outer = [(rb, 0.0), (rt, h - band), (rt + 0.008, h - band + 0.004), (rt + 0.008, h)];
        if saucer {
            vessel(b, [0.0; 3], &[(rb * 0.95, 0.0), (rb * 1.4, 0.022)], 0.005, 0.004);
        }
        vessel(b, [0.0, 0.0, z0], &outer, wall, 0.012);
        let z = h * 0.85;
        let sr = radius_at(&outer, z) - wall - 0.001;
        b.post(0.0, 0.0, sr, z0 + z - 0.02, z0 + z);
        (z0 + z, sr)
    };
    plant(b, soil_z, soil_r, h);
}

fn plant(b: &mut Builder, z: f64, room: f64, pot_h: f64) {
    match b.int(0, 3) {
        0 => {}
        1 => {
            // succulent: spindle leaves radiating from the centre
            let n = b.int(8, 13);
            for k in 0..n {
                let a = TAU * k as f64 / n as f64 + b.r(-0.2, 0.2);
                let up = b.r(0.35, 1.1);
                let len = room * b.r(0.6, 0.95);
                let d = [a.cos() * up.cos(), a.sin() * up.cos(), up.sin()];
                let base = [0.0, 0.0, z - 0.005];
                let rw = len * b.r(0.15, 0.22);
                b.lathe_along(
                    base,
                    [d[0], d[1], z - 0.005 + d[2]],
                    &[(0.0, 0.0), (rw, len * 0.35), (rw * 0.5, len * 0.8), (0.0, len)],
                );
            }
        }
        2 => {
            // cactus: a ribless column with a round top and one or two arms
            let cr = room * b.r(0.25, 0.4);
            let ch = pot_h * b.r(0.8, 1.6);
            b.post(0.0, 0.0, cr, z - 0.01, z + ch);
            b.sphere([0.0, 0.0, z + ch], cr);
            for k in 0..b.int(1, 2) {
                let s = if k == 0 { 1.0 } else { -1.0 };
                let az = z + ch * b.r(0.3, 0.6);
                let ar = cr * b.r(0.5, 0.7);
                let ax = s * (cr + ar * 1.5);
                b.cylinder([0.0, 0.0, az], [ax, 0.0, az], ar);
                let top = az + ch * b.r(0.2, 0.35);
                b.post(ax, 0.0, ar, az - ar * 0.5, top);
                b.sphere([ax, 0.0, top], ar);
            }
        }
        _ => {
            // leafy stems, each ending in two or three flat leaves
            let n = b.int(3, 5);
            for k in 0..n {
                let a = TAU * k as f64 / n as f64 + b.r(0.0, 0.6);
                let lean = b.r(0.1, 0.5);
                let len = pot_h * b.r(0.7, 1.3);
                let d = Vector3::new(a.cos() * lean.sin(), a.sin() * lean.sin(), lean.cos());
                let tip = Vector3::new(0.0, 0.0, z) + d * len;
                b.cylinder([0.0, 0.0, z - 0.01], arr(tip), 0.003);
                for j in 0..b.int(2, 3) {
                    let turn = a + 2.0 * (j as f64 - 1.0) * b.r(0.4, 0.7);
                    let dir = Vector3::new(turn.cos() * 0.8, turn.sin() * 0.8, 0.6).normalize();
                    let (ll, lw) = (pot_h * b.r(0.3, 0.5), pot_h * b.r(0.12, 0.2));
                    leaf(b, tip - d * 0.005, dir, [ll, lw, 0.004]);
                }
            }
        }
    }
}

/// A flat lens-shaped leaf from `base` along the unit `dir`, `size` = length, width, thickness.
fn leaf(b: &mut Builder, base: Vector3<f64>, dir: Vector3<f64>, size: [f64; 3]) {
    let side = Vector3::z().cross(&dir).try_normalize(1e-9).unwrap_or_else(Vector3::x);
    let normal = dir.cross(&side);
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[dir, side, normal]));
    let mut outline = Vec::new();
    for i in 0..=6 {
        let s = i as f64 / 6.0;
        outline.push([size[0] * s, size[1] / 2.0 * (PI * s).sin()]);
    }
    for i in (1..6).rev() {
        let s = i as f64 / 6.0;
        outline.push([size[0] * s, -size[1] / 2.0 * (PI * s).sin()]);
    }
    b.prism(&outline, size[2], Isometry3::from_parts(Translation3::from(base), rot));
}

// --- electronics -----------------------------------------------------------

/// Camera, one of three kinds: a DSLR (body, hand grip, pentaprism hump with
/// eyecup and hot shoe, mode dial, zoom lens); a compact (rounded slim body,
/// telescoping lens extended or retracted, flash window); a mirrorless body
/// with a small viewfinder hump or a rangefinder's flat top and window, and a
/// short prime. Lenses have a recessed front element and by chance a hood;
/// the camera stands on the table or on a mini tripod.
fn camera(b: &mut Builder) {
    let kind = b.int(0, 2);
    let z0 = if b.chance(0.3) {
        let (zh, spread) = (b.r(0.1, 0.16), b.r(0.08, 0.12));
        b.post(0.0, 0.0, 0.012, zh - 0.03, zh);
        for k in 0..3 {
            let a = TAU * k as f64 / 3.0 + 0.5;
            b.cylinder([0.0, 0.0, zh - 0.025], [spread * a.cos(), spread * a.sin(), 0.005], 0.005);
            b.sphere([spread * a.cos(), spread * a.sin(), 0.007], 0.007);
        }
        zh
    } else {
        0.0
    };
    let (d, w, hb) = match kind {
        0 => (b.r(0.07, 0.085), b.r(0.13, 0.15), b.r(0.08, 0.09)),
        1 => (b.r(0.025, 0.035), b.r(0.095, 0.11), b.r(0.055, 0.065)),
        _ => (b.r(0.035, 0.045), b.r(0.12, 0.135), b.r(0.07, 0.082)),
    };
    let top = z0 + hb;
    if kind == 1 {
        b.prism_xy(&rounded_rect(d, w, d * 0.4), z0, top);
    } else {
        b.cuboid([0.0, 0.0, z0 + hb / 2.0], [d, w, hb]);
    }
    let ly = if kind == 1 { w * 0.15 } else { 0.008 };
    let axis_z = z0 + hb * 0.48;
    let hood = kind != 1 && b.chance(0.4);
    // the lens's widest ring (hood, mount, telescope) stays above the table
    let lr = match kind {
        0 => b.r(0.03, 0.038),
        1 => b.r(0.018, 0.024),
        _ => b.r(0.022, 0.03),
    }
    .min(hb * 0.48 - if hood { 0.013 } else { 0.008 });
    // grip at the right hand (-y), shutter button on it
    let gy = -w / 2.0 + w * 0.13;
    if kind != 1 {
        let gd = if kind == 0 { b.r(0.02, 0.03) } else { b.r(0.01, 0.016) };
        b.cuboid([d / 2.0, gy, z0 + hb * 0.48], [gd * 2.0, w * 0.22, hb * 0.94]);
        b.post(d / 2.0 + gd * 0.3, gy, 0.007, top - 0.001, top + 0.005);
        b.post(0.0, w / 2.0 - 0.025, 0.013, top - 0.001, top + 0.01);
        for s in [-1.0, 1.0] {
            b.cuboid([0.0, s * (w / 2.0 + 0.002), top - 0.012], [0.012, 0.006, 0.01]);
        }
    } else {
        b.post(0.0, gy, 0.006, top - 0.001, top + 0.004);
        b.torus([0.0, gy, top + 0.001], [0.0, 0.0, 1.0], 0.008, 0.002);
        b.cuboid([d / 2.0, -w * 0.3, top - 0.01], [0.004, 0.025, 0.012]);
    }
    b.cuboid([-d / 2.0, -w * 0.08, z0 + hb * 0.5], [0.004, w * 0.55, hb * 0.6]);
    match kind {
        0 => {
            let ht = b.r(0.018, 0.026);
            b.prism_xz(
                &[
                    [-d / 2.0 + 0.004, top - 0.004],
                    [d / 2.0 - 0.008, top - 0.004],
                    [d / 2.0 - 0.025, top + ht],
                    [-d / 2.0 + 0.014, top + ht],
                ],
                0.055,
                ly,
            );
            b.cuboid([-d / 2.0 - 0.006, ly, top - 0.002], [0.014, 0.04, 0.03]);
            b.cuboid([0.0, ly, top + ht], [0.022, 0.02, 0.006]);
        }
        1 => {}
        _ => {
            if b.chance(0.5) {
                b.cuboid([-d * 0.1, ly, top + 0.008], [d * 0.75, 0.04, 0.02]);
            } else {
                b.cuboid([d / 2.0, w * 0.32, top - 0.012], [0.004, 0.022, 0.014]);
            }
        }
    }
    let len = match kind {
        0 => b.r(0.06, 0.13),
        1 => 0.0,
        _ => b.r(0.025, 0.05),
    };
    let mount = [d / 2.0, ly, axis_z];
    if kind == 1 {
        // telescoping barrels, each narrower than the one behind
        let out = if b.chance(0.6) { b.r(0.012, 0.02) } else { 0.004 };
        let mut x = d / 2.0;
        let mut r = lr + 0.004;
        b.cylinder([x - 0.002, ly, axis_z], [x + 0.004, ly, axis_z], r + 0.003);
        for _ in 0..3 {
            b.cylinder([x - 0.002, ly, axis_z], [x + out, ly, axis_z], r);
            x += out;
            r -= 0.003;
        }
        lens(b, [x - 0.001, ly, axis_z], r, 0.006, false);
    } else {
        lens(b, mount, lr, len, hood);
    }
}

/// A lens along +x from the mount at `m`: mount ring, a lathed barrel with a
/// recessed front element, a focus ring, by chance a flared hood.
fn lens(b: &mut Builder, m: [f64; 3], r: f64, len: f64, hood: bool) {
    let at = |dx: f64| [m[0] + dx, m[1], m[2]];
    b.cylinder(at(-0.003), at(0.005), r + 0.003);
    let dip = (len * 0.3).min(0.006);
    b.lathe_along(
        at(0.0),
        at(1.0),
        &[(0.0, 0.0), (r, 0.0), (r, len), (r * 0.85, len), (r * 0.6, len - dip), (0.0, len - dip)],
    );
    if len > 0.02 {
        b.cylinder(at(len * 0.3), at(len * 0.65), r + 0.002);
    }
    if hood {
        let hl = r * 0.8;
        b.lathe_along(
            at(len - 0.004),
            at(len + 1.0),
            &[(r - 0.001, 0.0), (r + 0.003, 0.0), (r + 0.012, hl), (r + 0.009, hl)],
        );
    }
}

/// Mobile phone, one of four kinds: a smartphone lying face down (camera
/// bump with one to three lenses and a flash, side keys, the screen under
/// it); a smartphone standing on a desk stand (base, lip, back rest and its
/// strut); an open flip phone (keypad half, hinge barrel, screen half at an
/// obtuse angle, outer display); a bar phone with a screen, keypad, nav ring
/// and a stub antenna.
fn cellphone(b: &mut Builder) {
    match b.int(0, 3) {
        0 => smartphone(b, false),
        1 => smartphone(b, true),
        2 => flip_phone(b),
        _ => bar_phone(b),
    }
}

fn smartphone(b: &mut Builder, on_stand: bool) {
    let (l, w, t) = (b.r(0.135, 0.165), b.r(0.064, 0.078), b.r(0.007, 0.0095));
    // the phone's frame: x along it, w out of its back
    let f = if on_stand {
        let lean = b.r(0.25, 0.45);
        let (bt, bd) = (0.006, b.r(0.08, 0.11));
        b.cuboid([0.0, 0.0, bt / 2.0], [bd, w * 0.7, bt]);
        b.cuboid([bd / 2.0 - 0.003, 0.0, bt + 0.004], [0.006, w * 0.7, 0.012]);
        let f = standing([bd / 2.0 - 0.007, 0.0, bt], lean, l, t);
        f.cuboid(b, [l * 0.05, 0.0, t / 2.0 + 0.003], [l * 0.55, w * 0.6, 0.006]);
        let knee = f.at([-l * 0.15, 0.0, t / 2.0 + 0.005]);
        b.beam(knee, [knee[0] - 0.01, 0.0, bt], w * 0.5, 0.006);
        f
    } else {
        Frame::new([0.0, 0.0, t / 2.0 + 0.0008], [0.0; 3])
    };
    let corner = w * b.r(0.1, 0.2);
    f.slab(b, [0.0; 3], [l, w, t], corner);
    f.cuboid(b, [0.0, 0.0, -t / 2.0], [l - 0.006, w - 0.005, 0.0016]);
    let lenses = b.int(1, 3);
    let lr = b.r(0.004, 0.0065);
    let (bl, bw) = (lr * 2.6 * lenses.min(2) as f64 + 0.004, lr * 2.6 * lenses.div_ceil(2) as f64 + 0.004);
    let (bu, bv) = (l / 2.0 - bl / 2.0 - 0.008, w / 2.0 - bw / 2.0 - 0.008);
    if b.chance(0.7) {
        f.slab(b, [bu, bv, t / 2.0], [bl, bw, 0.003], lr * 1.2);
    }
    for k in 0..lenses {
        let (du, dv) = ([0.5, -0.5, 0.5][k] * lr * 2.6, [0.5, 0.5, -0.5][k] * lr * 2.6);
        let (u, v) = (bu + if lenses == 1 { 0.0 } else { du }, bv + if lenses < 3 { 0.0 } else { dv });
        f.cylinder(b, [u, v, t / 2.0], [u, v, t / 2.0 + 0.0028], lr);
    }
    f.cylinder(b, [bu - bl / 2.0 - 0.004, bv, t / 2.0], [bu - bl / 2.0 - 0.004, bv, t / 2.0 + 0.002], 0.0018);
    for (u, len) in [(l * 0.22, 0.025), (l * 0.02, 0.012)] {
        f.cuboid(b, [u, w / 2.0, 0.0], [len, 0.002, 0.003]);
    }
}

/// The frame of a slab `l` long, `t` thick leaning back by `lean` from the
/// vertical, its front bottom edge at `e`: x up along it, w out of its back.
fn standing(e: [f64; 3], lean: f64, l: f64, t: f64) -> Frame {
    let (s, c) = lean.sin_cos();
    let (up, back) = (Vector3::new(-s, 0.0, c), Vector3::new(-c, 0.0, -s));
    let centre = v3(e) + up * (l / 2.0) + back * (t / 2.0);
    Frame::new(arr(centre), [0.0, -(FRAC_PI_2 + lean), 0.0])
}

fn flip_phone(b: &mut Builder) {
    let (l1, w, t1) = (b.r(0.085, 0.095), b.r(0.045, 0.05), b.r(0.009, 0.011));
    let (l2, t2) = (l1 * b.r(0.95, 1.0), b.r(0.007, 0.009));
    let lower = Frame::new([l1 / 2.0, 0.0, t1 / 2.0], [0.0; 3]);
    lower.slab(b, [0.0; 3], [l1, w, t1], 0.008);
    let keys = Frame::new([l1 / 2.0, 0.0, t1], [0.0; 3]);
    button_grid(b, &keys, [l1 * 0.12, 0.0], [4, 3], [0.011, 0.013], [0.008, 0.011, 0.0025]);
    b.torus([l1 * 0.3, 0.0, t1 + 0.0005], [0.0, 0.0, 1.0], 0.007, 0.0016);
    b.post(l1 * 0.3, 0.0, 0.0035, t1 - 0.001, t1 + 0.0015);
    for s in [-1.0, 1.0] {
        keys.cuboid(b, [-l1 * 0.2, s * w * 0.33, 0.0008], [0.008, 0.01, 0.0025]);
    }
    let hz = t1 * 0.75;
    b.cylinder([0.0, -w * 0.45, hz], [0.0, w * 0.45, hz], t1 * 0.6);
    let phi = b.r(2.6, 2.9);
    let up = Frame::new([0.0, 0.0, hz], [0.0, -phi, 0.0]);
    let upper = up.sub([l2 / 2.0 + t1 * 0.3, 0.0, 0.0], [0.0; 3]);
    upper.slab(b, [0.0; 3], [l2, w, t2], 0.008);
    upper.cuboid(b, [l2 * 0.05, 0.0, -t2 / 2.0], [l2 * 0.6, w - 0.008, 0.0016]);
    upper.cuboid(b, [l2 * 0.4, 0.0, -t2 / 2.0], [0.003, 0.012, 0.0016]);
    upper.cuboid(b, [l2 * 0.1, 0.0, t2 / 2.0], [0.025, 0.022, 0.0016]);
    if b.chance(0.5) {
        upper.cylinder(b, [l2 / 2.0 - 0.003, w * 0.32, 0.0], [l2 / 2.0 + 0.015, w * 0.32, 0.0], 0.003);
    }
}

fn bar_phone(b: &mut Builder) {
    let (l, w, t) = (b.r(0.105, 0.12), b.r(0.044, 0.05), b.r(0.014, 0.02));
    Frame::new([0.0, 0.0, t / 2.0], [0.0; 3]).slab(b, [0.0; 3], [l, w, t], w * 0.25);
    let f = Frame::new([0.0, 0.0, t], [0.0; 3]);
    f.cuboid(b, [l * 0.22, 0.0, 0.0], [l * 0.3, w * 0.75, 0.002]);
    button_grid(b, &f, [-l * 0.24, 0.0], [4, 3], [0.011, 0.012], [0.008, 0.01, 0.003]);
    b.torus([-l * 0.01, 0.0, t + 0.0005], [0.0, 0.0, 1.0], 0.008, 0.0018);
    b.post(-l * 0.01, 0.0, 0.004, t - 0.001, t + 0.002);
    for s in [-1.0, 1.0] {
        f.cuboid(b, [-l * 0.01, s * w * 0.36, 0.0008], [0.009, 0.008, 0.003]);
    }
    if b.chance(0.6) {
        let (y, z) = (w * 0.3, t * 0.55);
        b.cylinder([l / 2.0 - 0.004, y, z], [l / 2.0 + 0.016, y, z], 0.0045);
        b.sphere([l / 2.0 + 0.017, y, z], 0.004);
    }
}

/// Computer monitor: a flat panel with a bezel round a recessed screen (or a
/// curved panel of turned segments), a back housing, VESA plate and a neck
/// on a rectangular plate, a round disc or two V feet, the panel tilted back
/// a little; or, by chance, a CRT with a deep tapered back on a swivel foot.
fn display(b: &mut Builder) {
    if b.chance(0.15) {
        crt(b);
        return;
    }
    let curved = b.chance(0.4);
    let w = if curved { b.r(0.6, 0.8) } else { b.r(0.45, 0.65) };
    let h = w * b.r(0.52, 0.62);
    let t = b.r(0.012, 0.022);
    let tilt = b.r(0.0, 0.2);
    let base_t = b.r(0.012, 0.02);
    let zc = base_t + b.r(0.08, 0.16) + h / 2.0;
    let f = Frame::new([0.0, 0.0, zc], [0.0, -tilt, 0.0]);
    let bz = b.r(0.006, 0.02);
    if curved {
        let rc = b.r(1.0, 1.8);
        let n = 7;
        let span = w / rc / n as f64;
        for k in 0..n {
            let a = (k as f64 - (n - 1) as f64 / 2.0) * span;
            let seg = f.sub([rc * (1.0 - a.cos()), rc * a.sin(), 0.0], [0.0, 0.0, -a]);
            seg.cuboid(b, [0.0; 3], [t, rc * span + 0.004, h]);
            seg.cuboid(b, [t / 2.0 - 0.0015, 0.0, bz * 0.5], [0.007, rc * span + 0.004, h - 2.0 * bz]);
        }
    } else {
        f.cuboid(b, [0.0; 3], [t, w, h]);
        let bd = 0.007;
        let u = t / 2.0 + bd / 2.0 - 0.001;
        for s in [-1.0, 1.0] {
            f.cuboid(b, [u, 0.0, s * (h / 2.0 - bz / 2.0)], [bd, w, bz]);
            f.cuboid(b, [u, s * (w / 2.0 - bz / 2.0), 0.0], [bd, bz, h - 2.0 * bz]);
        }
        f.cuboid(b, [t / 2.0 - 0.0005, 0.0, 0.0], [0.007, w - 2.0 * bz, h - 2.0 * bz]);
        let led = [u + bd / 2.0 - 0.004, w * 0.4, -h / 2.0 + bz / 2.0];
        f.cylinder(b, led, [led[0] + 0.007, led[1], led[2]], 0.004);
    }
    // back housing: a tapered block behind the panel
    let hd = b.r(0.02, 0.045);
    let back = -t / 2.0 + 0.001;
    let rect = |u: f64, hw: f64, hh: f64| [[u, -hw, -hh], [u, hw, -hh], [u, hw, hh], [u, -hw, hh]].map(|p| f.at(p));
    hexa(b, rect(back, w * 0.36, h * 0.32), rect(back - hd, w * 0.22, h * 0.22));
    let joint = f.at([back - hd - 0.006, 0.0, -h * 0.05]);
    f.cuboid(b, [back - hd - 0.004, 0.0, -h * 0.05], [0.012, 0.1, 0.1]);
    let foot = [joint[0] - b.r(0.0, 0.03), 0.0, base_t - 0.002];
    let (nw, nt) = (b.r(0.04, 0.08), b.r(0.015, 0.03));
    b.beam(foot, joint, nw, nt);
    let bx = foot[0] + b.r(0.04, 0.08);
    match b.int(0, 2) {
        0 => {
            let size = [b.r(0.16, 0.22), b.r(0.2, 0.3), base_t];
            b.cuboid([bx, 0.0, base_t / 2.0], size);
        }
        1 => {
            let r = b.r(0.1, 0.13);
            b.post(bx, 0.0, r, 0.0, base_t);
        }
        _ => {
            let (reach, spread) = (b.r(0.15, 0.22), b.r(0.4, 0.7));
            for s in [-1.0, 1.0] {
                let end = [foot[0] + reach * spread.cos(), s * reach * spread.sin(), base_t / 2.0];
                b.beam([foot[0], 0.0, base_t / 2.0], end, 0.035, base_t);
                b.post(end[0], end[1], 0.02, 0.0, base_t);
            }
            b.post(foot[0], 0.0, nw * 0.6, 0.0, base_t);
        }
    }
}

fn crt(b: &mut Builder) {
    let (w, h) = (b.r(0.36, 0.44), b.r(0.34, 0.4));
    let depth = w * b.r(0.9, 1.1);
    let z0 = 0.05;
    let zc = z0 + h / 2.0;
    b.cuboid([-0.03, 0.0, zc], [0.06, w, h]);
    let rect = |x: f64, hw: f64, hh: f64, dz: f64| {
        [[x, -hw, zc + dz - hh], [x, hw, zc + dz - hh], [x, hw, zc + dz + hh], [x, -hw, zc + dz + hh]]
    };
    hexa(b, rect(-0.059, w * 0.48, h * 0.47, 0.0), rect(-depth, w * 0.28, h * 0.3, h * 0.05));
    b.ellipsoid([0.0, 0.0, zc + h * 0.03], [0.012, w * 0.4, h * 0.38]);
    for k in 0..3 {
        b.post(0.01, -w * 0.3 + 0.02 * k as f64, 0.006, z0 - 0.004, z0 + 0.016);
    }
    b.post(-depth * 0.35, 0.0, w * 0.3, 0.0, 0.02);
    b.lathe([-depth * 0.35, 0.0, 0.018], &[(0.0, 0.0), (w * 0.25, 0.0), (w * 0.15, z0 - 0.016), (0.0, z0 - 0.016)]);
}

/// Headphones standing on their ear cups, one of three styles: over-ear
/// (big cups, thick cushions, padded band), on-ear (small flat cups, thin
/// cushions, plain band), studio (double rail band over a suspension strap).
/// Each cup: a shell with a rounded back and logo plate, a cushion ring (a
/// torus, its hole a recess), a fork yoke on two pivots and a slider up into
/// the band. By chance a boom microphone and a cable along the table.
fn earphone(b: &mut Builder) {
    let style = b.int(0, 2);
    let rc = match style {
        0 => b.r(0.045, 0.055),
        1 => b.r(0.032, 0.04),
        _ => b.r(0.042, 0.05),
    };
    let dc = if style == 1 { b.r(0.015, 0.022) } else { b.r(0.025, 0.035) };
    let cush = if style == 1 { b.r(0.006, 0.009) } else { b.r(0.011, 0.015) };
    let half = b.r(0.065, 0.08);
    let zc = rc + 0.002;
    let ry = rc + 0.01;
    let y_yoke = half + 2.0 * cush + dc * 0.45;
    let band_z = zc + ry + b.r(0.015, 0.04);
    let band_h = b.r(0.09, 0.13);
    for s in [-1.0, 1.0] {
        let y_in = s * (half + 1.8 * cush);
        let y_out = y_in + s * dc;
        b.lathe_along(
            [0.0, y_in - s * 0.002, zc],
            [0.0, y_out, zc],
            &[(0.0, 0.0), (rc, 0.0), (rc, dc * 0.55), (rc * 0.8, dc + 0.002), (0.0, dc + 0.002)],
        );
        b.torus([0.0, s * (half + cush), zc], [0.0, 1.0, 0.0], rc - cush, cush);
        b.cylinder([0.0, y_out - s * 0.002, zc], [0.0, y_out + s * 0.004, zc], rc * 0.45);
        let yoke = ellipse_arc([0.0, s * y_yoke, zc], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [ry, ry], [0.0, PI], 14);
        centre_capped_tube(b, &yoke, 0.0045);
        for x in [1.0, -1.0] {
            b.cylinder([x * (ry + 0.004), s * y_yoke, zc], [x * (rc - 0.006), s * y_yoke, zc], 0.005);
        }
        b.cuboid([0.0, s * y_yoke, (zc + ry + band_z) / 2.0 + 0.004], [0.022, 0.008, band_z - zc - ry + 0.016]);
    }
    let band = ellipse_arc([0.0, 0.0, band_z], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [y_yoke, band_h], [0.0, PI], 12);
    if style == 2 {
        for x in [-0.012, 0.012] {
            let rail: Vec<[f64; 3]> = band.iter().map(|p| [x, p[1], p[2]]).collect();
            centre_capped_tube(b, &rail, 0.0025);
        }
        let strap = ellipse_arc(
            [0.0, 0.0, band_z],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [y_yoke - 0.01, band_h - 0.022],
            [0.3, PI - 0.3],
            8,
        );
        beams(b, &strap, 0.035, 0.005);
        for p in [band[1], band[11]] {
            b.cuboid(p, [0.03, 0.012, 0.02]);
        }
    } else {
        beams(b, &band, 0.026, 0.006);
    }
    if style == 0 {
        let pad = ellipse_arc(
            [0.0, 0.0, band_z],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [y_yoke - 0.008, band_h - 0.01],
            [0.6, PI - 0.6],
            6,
        );
        beams(b, &pad, 0.034, 0.012);
    }
    let y_back = half + 1.8 * cush + dc;
    if b.chance(0.35) {
        let boom = [
            [rc * 0.5, -y_back + 0.004, zc - rc * 0.3],
            [rc * 0.95, -y_back - 0.004, zc - rc * 0.45],
            [rc + 0.05, -half - 0.01, zc - rc * 0.45],
            [rc + 0.09, -half * 0.5, zc - rc * 0.3],
        ];
        centre_capped_tube(b, &boom, 0.003);
        b.ellipsoid([rc + 0.095, -half * 0.45, zc - rc * 0.29], [0.011, 0.008, 0.008]);
    }
    if b.chance(0.4) {
        let y = half + 1.8 * cush + dc * 0.5;
        let cable = [
            [-rc * 0.5, y, zc - rc * 0.7],
            [-rc * 0.85, y, zc - rc * 0.9],
            [-rc - 0.03, y, 0.003],
            [-rc - 0.08, y * 0.5, 0.003],
            [-rc - 0.12, -0.02, 0.003],
            [-rc - 0.14, -0.07, 0.003],
        ];
        centre_capped_tube(b, &cable, 0.0022);
        b.cylinder([-rc - 0.14, -0.068, 0.004], [-rc - 0.14, -0.1, 0.004], 0.004);
    }
}

/// Tap on a deck plate, one of four kinds: a single-lever mixer with a high
/// gooseneck spout and side lever; a two-handle centreset (a raised body, a
/// short arched spout, cross, lever or knob handles on two valve bodies); a
/// mixer with a straight spout and a joystick lever on top; a pull-down
/// kitchen tap with a spray head at the end of its gooseneck. Spouts end in
/// a hollow aerator.
fn faucet(b: &mut Builder) {
    let rect_deck = b.chance(0.4);
    let kind = b.int(0, 3);
    let rcol = b.r(0.018, 0.026);
    if rect_deck || kind == 1 {
        let (dl, dw) = if kind == 1 { (0.06, b.r(0.16, 0.2)) } else { (0.08, 0.08) };
        b.cuboid([0.0, 0.0, 0.005], [dl, dw, 0.01]);
    } else {
        b.lathe([0.0; 3], &[(0.0, 0.0), (rcol + 0.012, 0.0), (rcol + 0.008, 0.01), (0.0, 0.01)]);
    }
    match kind {
        1 => {
            let hb = b.r(0.03, 0.045);
            let bw = b.r(0.05, 0.075);
            b.cuboid([0.0, 0.0, hb / 2.0], [0.05, 2.0 * bw + 0.04, hb]);
            let (sr, reach) = (b.r(0.01, 0.013), b.r(0.09, 0.14));
            b.post(0.0, 0.0, sr + 0.004, hb - 0.005, hb + 0.025);
            let zs = hb + 0.02;
            let mut spout = ellipse_arc(
                [reach / 2.0, 0.0, zs],
                [1.0, 0.0, 0.0],
                [0.0, 0.0, 1.0],
                [reach / 2.0, reach * 0.35],
                [PI, 0.0],
                12,
            );
            spout.push([reach, 0.0, zs - 0.012]);
            centre_capped_tube(b, &spout, sr);
            aerator(b, [reach, 0.0, zs - 0.012], sr);
            let style = b.int(0, 2);
            for s in [-1.0, 1.0] {
                let y = s * bw;
                b.post(0.0, y, 0.017, hb - 0.004, hb + 0.03);
                let z = hb + 0.035;
                match style {
                    0 => {
                        b.beam([-0.03, y, z], [0.03, y, z], 0.01, 0.01);
                        b.beam([0.0, y - 0.03, z], [0.0, y + 0.03, z], 0.01, 0.01);
                        for (dx, dy) in [(0.03, 0.0), (-0.03, 0.0), (0.0, 0.03), (0.0, -0.03)] {
                            b.sphere([dx, y + dy, z], 0.008);
                        }
                    }
                    1 => b.beam([0.0, y, z], [-0.06, y + s * 0.02, z + 0.02], 0.014, 0.008),
                    _ => {
                        b.frustum([0.0, y, z - 0.006], [0.0, y, z + 0.018], 0.02, 0.016);
                        b.post(0.0, y, 0.006, z + 0.017, z + 0.021);
                    }
                }
            }
        }
        2 => {
            let hc = b.r(0.1, 0.18);
            b.post(0.0, 0.0, rcol, 0.0, hc);
            b.post(0.0, 0.0, rcol * 0.95, hc, hc + 0.025);
            let (sr, reach) = (b.r(0.009, 0.013), b.r(0.12, 0.2));
            let z = hc * 0.7;
            b.cylinder([0.0, 0.0, z], [reach, 0.0, z - 0.015], sr);
            aerator(b, [reach - sr, 0.0, z - 0.015 - sr * 0.5], sr * 0.9);
            let lever = b.r(0.07, 0.1);
            b.beam([0.0, 0.0, hc + 0.022], [-lever, 0.0, hc + 0.045], 0.02, 0.01);
            b.sphere([-lever, 0.0, hc + 0.045], 0.009);
        }
        _ => {
            let hc = if kind == 0 { b.r(0.12, 0.2) } else { b.r(0.2, 0.3) };
            b.post(0.0, 0.0, rcol, 0.0, hc);
            let (sr, reach, rise) = (b.r(0.009, 0.013), b.r(0.07, 0.12), b.r(0.08, 0.16));
            let spout = ellipse_arc([reach, 0.0, hc], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [reach, rise], [PI, 0.0], 18);
            centre_capped_tube(b, &spout, sr);
            let end = [2.0 * reach, 0.0, hc];
            if kind == 3 {
                b.cylinder([end[0], 0.0, hc + 0.01], [end[0], 0.0, hc - 0.06], sr + 0.008);
                aerator(b, [end[0], 0.0, hc - 0.06], sr + 0.006);
            } else {
                aerator(b, end, sr);
            }
            let zl = hc * b.r(0.45, 0.7);
            b.cylinder([0.0, rcol * 0.5, zl], [0.0, rcol + 0.02, zl], 0.015);
            let rise = b.r(0.0, 0.04);
            b.beam([0.0, rcol + 0.014, zl], [-0.05, rcol + 0.014, zl + rise], 0.012, 0.008);
        }
    }
}

/// A nozzle pointing down under `top`: a short hollow ring, its bore a recess.
fn aerator(b: &mut Builder, top: [f64; 3], r: f64) {
    ring(b, [top[0], top[1], top[2] - 0.014], [0.0, 0.0, 1.0], [r * 0.55, r + 0.002], 0.016);
}

/// Computer keyboard: a wedge base (low at the front), one key cap per key
/// over the main block's five rows, by chance a function row, a navigation
/// block and arrows (tenkeyless), a numeric pad (full size). Low chiclet or
/// tall mechanical caps; rubber pads or flip-out feet under it; by chance a
/// wrist rest and a cable.
fn keyboard(b: &mut Builder) {
    let pitch = b.r(0.018, 0.0195);
    let key_h = if b.chance(0.5) { b.r(0.009, 0.012) } else { b.r(0.005, 0.007) };
    let layout = b.int(0, 2);
    let margin = b.r(0.008, 0.02);
    let f_row = layout > 0;
    let width = match layout {
        0 => 15.0,
        1 => 18.5,
        _ => 23.0,
    } * pitch;
    let rows = if f_row { 6.5 } else { 5.0 };
    let (l, d) = (width + 2.0 * margin, rows * pitch + 2.0 * margin);
    let foot = if b.chance(0.5) { 0.01 } else { 0.004 };
    let (tf, tb) = (foot + b.r(0.01, 0.016), foot + b.r(0.02, 0.03));
    b.prism_yz(
        &[[-d / 2.0, foot], [d / 2.0, foot], [d / 2.0, tb], [-d / 2.0 + 0.006, tf], [-d / 2.0, tf - 0.004]],
        l,
        0.0,
    );
    for (x, y) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
        let (px, py) = (x * (l / 2.0 - 0.03), y * (d / 2.0 - 0.015));
        if y > 0.0 && foot > 0.005 {
            b.cuboid([px, py, foot / 2.0 + 0.001], [0.04, 0.008, foot + 0.002]);
        } else {
            b.post(px, py, 0.007, 0.0, foot + 0.001);
        }
    }
    let slope = ((tb - tf) / (d - 0.006)).atan();
    let deck = |y: f64| tf + (y + d / 2.0 - 0.006) * slope.tan();
    let y0 = d / 2.0 - margin;
    let frame = |u: f64, rows_back: f64| {
        let y = y0 - rows_back * pitch * slope.cos();
        Frame::new([-l / 2.0 + margin + u * pitch, y, deck(y)], [slope, 0.0, 0.0])
    };
    let main_v = if f_row { 1.5 } else { 0.0 };
    if f_row {
        key_rows(b, &frame(0.0, 0.0), &[&F_ROW], pitch, key_h);
        key_rows(b, &frame(15.5, 0.0), &[&[1.0; 3]], pitch, key_h);
        key_rows(b, &frame(15.5, main_v), &[&[1.0; 3], &[1.0; 3]], pitch, key_h);
        key_rows(b, &frame(15.5, main_v + 3.0), &[&[-1.0, 1.0], &[1.0; 3]], pitch, key_h);
    }
    key_rows(b, &frame(0.0, main_v), &MAIN_ROWS, pitch, key_h);
    if layout == 2 {
        key_rows(
            b,
            &frame(19.0, main_v),
            &[&[1.0; 4], &[1.0; 4], &[1.0; 4], &[1.0; 4], &[2.0, 1.0, 1.0]],
            pitch,
            key_h,
        );
    }
    if b.chance(0.3) {
        Frame::new([0.0, -d / 2.0 - 0.045, 0.011], [0.0; 3]).slab(b, [0.0; 3], [l * 0.95, 0.075, 0.022], 0.02);
    }
    if b.chance(0.5) {
        let z = (foot + tb) / 2.0;
        let cable = [
            [0.0, d / 2.0 - 0.005, z],
            [0.0, d / 2.0 + 0.03, z],
            [0.03, d / 2.0 + 0.07, 0.003],
            [0.12, d / 2.0 + 0.09, 0.003],
        ];
        centre_capped_tube(b, &cable, 0.0025);
    }
}

/// Function row: Esc, a gap, then F1-F12 in groups of four.
const F_ROW: [f64; 16] = [1.0, -1.0, 1.0, 1.0, 1.0, 1.0, -0.5, 1.0, 1.0, 1.0, 1.0, -0.5, 1.0, 1.0, 1.0, 1.0];

/// The main block's rows, back to front, in key widths (15 units each).
const MAIN_ROWS: [&[f64]; 5] = [
    &[1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 2.0],
    &[1.5, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.5],
    &[1.75, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 2.25],
    &[2.25, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 2.75],
    &[1.25, 1.25, 1.25, 6.25, 1.25, 1.25, 1.25, 1.25],
];

/// Laptop, open: a rounded base on four feet with one cap per key, by chance
/// a numeric pad, a touchpad, side ports; one long hinge barrel or two
/// hinges; the lid opened 92-132 degrees with its screen and webcam; by
/// chance a thick (gaming) base with a rear vent block.
fn laptop(b: &mut Builder) {
    let pitch = b.r(0.0175, 0.019);
    let d = b.r(0.21, 0.26);
    let numpad = b.chance(0.3);
    let kw = if numpad { 19.0 } else { 15.0 } * pitch;
    let l = kw + b.r(0.02, 0.05);
    let thick = b.chance(0.3);
    let t = if thick { b.r(0.022, 0.03) } else { b.r(0.012, 0.018) };
    let foot = 0.003;
    let corner = b.r(0.004, 0.012);
    Frame::new([0.0, 0.0, foot + t / 2.0], [0.0; 3]).slab(b, [0.0; 3], [l, d, t], corner);
    for (x, y) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
        b.post(x * (l / 2.0 - 0.03), y * (d / 2.0 - 0.03), 0.006, 0.0, foot + 0.001);
    }
    let top = foot + t;
    let back = d / 2.0 - b.r(0.02, 0.035);
    let keys = Frame::new([-kw / 2.0, back, top], [0.0; 3]);
    key_rows(b, &keys, &MAIN_ROWS, pitch, 0.004);
    if numpad {
        let pad = Frame::new([-kw / 2.0 + 15.0 * pitch, back, top], [0.0; 3]);
        key_rows(b, &pad, &[&[1.0; 4], &[1.0; 4], &[1.0; 4], &[1.0; 4], &[2.0, 1.0, 1.0]], pitch, 0.004);
    }
    let front = back - 5.0 * pitch;
    let room = front + d / 2.0;
    let (tw, th) = (b.r(0.09, 0.13), b.r(0.06, 0.08).min(room - 0.02));
    b.cuboid([if numpad { -2.0 * pitch } else { 0.0 }, -d / 2.0 + room / 2.0, top - 0.001], [tw, th, 0.004]);
    if b.chance(0.6) {
        for s in [-1.0, 1.0] {
            for k in 0..b.int(1, 3) {
                b.cuboid(
                    [s * l / 2.0, d * 0.2 - 0.02 * k as f64, foot + t / 2.0],
                    [0.004, 0.012, (t * 0.4).max(0.004)],
                );
            }
        }
    }
    if thick {
        b.cuboid([0.0, d / 2.0 + 0.006, foot + t * 0.45], [l * 0.7, 0.014, t * 0.7]);
    }
    let hinge = [0.0, d / 2.0 - 0.006, top - 0.002];
    if b.chance(0.5) {
        b.cylinder([-l * 0.3, hinge[1], hinge[2]], [l * 0.3, hinge[1], hinge[2]], 0.006);
    } else {
        for s in [-1.0, 1.0] {
            b.cylinder([s * l * 0.32, hinge[1], hinge[2]], [s * l * 0.38, hinge[1], hinge[2]], 0.007);
        }
    }
    let psi = b.r(1.6, 2.3);
    let (dl, tl) = (d - 0.005, b.r(0.005, 0.008));
    let lid = Frame::new(hinge, [PI - psi, 0.0, 0.0]);
    lid.slab(b, [0.0, dl / 2.0, -tl / 2.0], [l, dl, tl], corner);
    let bez = b.r(0.006, 0.015);
    lid.cuboid(b, [0.0, dl / 2.0 + 0.004, -0.0015], [l - 2.0 * bez, dl - 2.0 * bez - 0.01, 0.004]);
    lid.cylinder(b, [0.0, dl - bez / 2.0 + 0.001, -0.0035], [0.0, dl - bez / 2.0 + 0.001, 0.0015], 0.003);
}

/// Loudspeaker, one of three kinds: a bookshelf box on four feet; a tower on
/// a plinth with spikes; a round smart speaker (lathed body with a recessed
/// top, light ring, buttons, fabric band, foot ring). Box speakers have a
/// baffle by chance, a dome tweeter and one to three woofers (each a basket
/// with a cone recess, surround and dust cap), a front or rear port (a hollow
/// tube) and binding posts.
fn loudspeaker(b: &mut Builder) {
    if b.chance(0.4) {
        round_speaker(b);
    } else {
        let tower = b.chance(0.5);
        box_speaker(b, tower);
    }
}

fn box_speaker(b: &mut Builder, tower: bool) {
    let (w, d, h) = if tower {
        (b.r(0.18, 0.25), b.r(0.25, 0.35), b.r(0.8, 1.05))
    } else {
        (b.r(0.15, 0.22), b.r(0.2, 0.28), b.r(0.25, 0.38))
    };
    let z0 = if tower {
        b.cuboid([0.0, 0.0, 0.04], [d + 0.04, w + 0.04, 0.02]);
        for (x, y) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
            let (px, py) = (x * (d / 2.0 + 0.005), y * (w / 2.0 + 0.005));
            b.frustum([px, py, 0.0], [px, py, 0.031], 0.0, 0.012);
        }
        0.05
    } else {
        for (x, y) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
            b.post(x * (d / 2.0 - 0.03), y * (w / 2.0 - 0.03), 0.012, 0.0, 0.011);
        }
        0.01
    };
    b.cuboid([0.0, 0.0, z0 + h / 2.0], [d, w, h]);
    let mut fx = d / 2.0;
    if b.chance(0.5) {
        b.cuboid([d / 2.0 + 0.006, 0.0, z0 + h / 2.0], [0.014, w - 0.01, h - 0.01]);
        fx += 0.013;
    }
    let tr = b.r(0.014, 0.02);
    let tz = z0 + h - tr - b.r(0.03, 0.05);
    driver(b, [fx - 0.002, 0.0, tz], tr, true);
    let n = if tower { b.int(2, 3) } else { 1 };
    let wr = (w * b.r(0.34, 0.42)).min(0.09);
    let mut z = tz - tr - 0.02 - wr;
    for _ in 0..n {
        driver(b, [fx - 0.002, 0.0, z], wr, false);
        z -= 2.0 * wr + 0.02;
    }
    let pr = b.r(0.018, 0.028);
    let front_port = z - pr > z0 + 0.01 && b.chance(0.6);
    let (px, pz, dir) = if front_port { (fx - 0.03, z + wr - pr, 1.0) } else { (-d / 2.0 + 0.03, z0 + h * 0.75, -1.0) };
    ring(b, [px, 0.0, pz], [dir, 0.0, 0.0], [pr, pr + 0.006], 0.036);
    for s in [-1.0, 1.0] {
        b.cylinder([-d / 2.0 + 0.005, s * 0.02, z0 + h * 0.2], [-d / 2.0 - 0.02, s * 0.02, z0 + h * 0.2], 0.007);
    }
}

/// A driver on a baffle facing +x at `c`: a woofer (basket with a cone
/// recess, surround, dust cap) or a tweeter (face plate and dome).
fn driver(b: &mut Builder, c: [f64; 3], r: f64, dome: bool) {
    let tip = [c[0] + 1.0, c[1], c[2]];
    let dd = (r * 0.25).max(0.012);
    if dome {
        let (pr, pd) = (r * 1.6, 0.012);
        b.lathe_along(c, tip, &[(0.0, 0.0), (pr, 0.0), (pr, pd), (r * 1.1, pd), (r, pd * 0.6), (0.0, pd * 0.6)]);
        b.ellipsoid([c[0] + pd * 0.6, c[1], c[2]], [r * 0.5, r, r]);
    } else {
        b.lathe_along(c, tip, &[(0.0, 0.0), (r, 0.0), (r, dd), (r * 0.92, dd), (r * 0.3, dd * 0.25), (0.0, dd * 0.25)]);
        b.torus([c[0] + dd * 0.88, c[1], c[2]], [1.0, 0.0, 0.0], r * 0.82, (r * 0.07).max(0.006));
        b.ellipsoid([c[0] + dd * 0.25, c[1], c[2]], [(r * 0.12).max(0.006), r * 0.28, r * 0.28]);
    }
}

fn round_speaker(b: &mut Builder) {
    let r = b.r(0.05, 0.09);
    let h = b.r(0.1, 0.22);
    let rt = r * b.r(0.75, 1.0);
    let z0 = 0.008;
    ring(b, [0.0; 3], [0.0, 0.0, 1.0], [r * 0.6, r * 0.75], z0 + 0.002);
    let top = h - 0.006;
    b.lathe(
        [0.0, 0.0, z0],
        &[
            (0.0, 0.0),
            (r * 0.9, 0.0),
            (r, 0.012),
            (rt, h - 0.015),
            (rt * 0.93, h),
            (rt * 0.78, h),
            (rt * 0.74, top),
            (0.0, top),
        ],
    );
    b.torus([0.0, 0.0, z0 + top], [0.0, 0.0, 1.0], rt * 0.6, 0.003);
    for k in 0..b.int(2, 4) {
        let a = FRAC_PI_2 * k as f64;
        b.post(rt * 0.3 * a.cos(), rt * 0.3 * a.sin(), 0.006, z0 + top - 0.001, z0 + top + 0.003);
    }
    if b.chance(0.6) {
        let zb = h * 0.6;
        b.lathe(
            [0.0, 0.0, z0],
            &[
                (r * 0.97, 0.014),
                (r + 0.002 + (rt - r) * 0.05, 0.016),
                (r + 0.002 + (rt - r) * (zb / h), zb),
                (r * 0.97 + (rt - r) * (zb / h), zb),
            ],
        );
    }
    b.cylinder([-r * 0.9, 0.0, z0 + 0.03], [-r - 0.01, 0.0, z0 + 0.03], 0.006);
}

/// Microphone, one of four kinds: a studio condenser in a shock mount (two
/// rings on elastic links) on a desk stand; a handheld dynamic mic (tapered
/// handle, ball grille) in a clip on a mini tripod, tilted up, by chance a
/// cable; a USB podcast mic in a U yoke with pivot knobs on a round or square
/// base; a conference gooseneck on a base box with a foam-covered capsule.
fn microphone(b: &mut Builder) {
    match b.int(0, 3) {
        0 => {
            let base_r = b.r(0.07, 0.09);
            b.lathe([0.0; 3], &[(0.0, 0.0), (base_r, 0.0), (base_r, 0.01), (base_r * 0.7, 0.018), (0.0, 0.018)]);
            let hp = b.r(0.15, 0.3);
            b.post(0.0, 0.0, 0.008, 0.015, hp);
            b.post(0.0, 0.0, 0.012, hp - 0.03, hp);
            let rm = b.r(0.022, 0.028);
            let lb = b.r(0.1, 0.14);
            let (mx, z1) = (rm + 0.03, hp + 0.01);
            b.beam([0.0, 0.0, hp - 0.01], [mx, 0.0, z1 + 0.02], 0.012, 0.012);
            b.post(mx, 0.0, rm, z1, z1 + lb);
            b.lathe(
                [mx, 0.0, z1 + lb],
                &[(0.0, 0.0), (rm + 0.001, 0.0), (rm + 0.001, rm * 0.8), (rm * 0.6, rm * 1.5), (0.0, rm * 1.7)],
            );
            b.torus([mx, 0.0, z1 + lb], [0.0, 0.0, 1.0], rm + 0.001, 0.002);
            for zr in [z1 + lb * 0.2, z1 + lb * 0.65] {
                let rr = rm + 0.018;
                b.torus([mx, 0.0, zr], [0.0, 0.0, 1.0], rr, 0.003);
                for k in 0..4 {
                    let a = FRAC_PI_2 * k as f64 + 0.4;
                    b.beam(
                        [mx + rm * 0.9 * a.cos(), rm * 0.9 * a.sin(), zr],
                        [mx + rr * a.cos(), rr * a.sin(), zr + 0.006],
                        0.004,
                        0.004,
                    );
                }
            }
            b.beam([mx - rm - 0.018, 0.0, z1 + lb * 0.2], [mx - rm - 0.018, 0.0, z1 + lb * 0.65], 0.01, 0.005);
        }
        1 => {
            let (zh, spread) = (b.r(0.1, 0.14), b.r(0.09, 0.13));
            for k in 0..3 {
                let a = TAU * k as f64 / 3.0;
                b.cylinder([0.0, 0.0, zh], [spread * a.cos(), spread * a.sin(), 0.006], 0.006);
            }
            b.post(0.0, 0.0, 0.012, zh - 0.02, zh + 0.005);
            let mast = zh + b.r(0.03, 0.08);
            b.post(0.0, 0.0, 0.006, zh, mast);
            let e = b.r(0.25, 0.6);
            let dir = Vector3::new(e.cos(), 0.0, e.sin());
            let clip = Vector3::new(0.0, 0.0, mast + 0.02);
            b.cuboid([0.0, 0.0, mast + 0.008], [0.02, 0.02, 0.02]);
            let (back, front) = (clip - dir * 0.07, clip + dir * 0.07);
            b.frustum(arr(back), arr(front), 0.013, 0.02);
            ring(b, arr(clip - dir * 0.015), arr(dir), [0.0145, 0.02], 0.03);
            b.sphere(arr(front + dir * 0.02), 0.027);
            b.torus(arr(front), arr(dir), 0.021, 0.003);
            b.cylinder(arr(back - dir * 0.01), arr(back + dir * 0.005), 0.011);
            if b.chance(0.5) {
                let tail = back - dir * 0.01;
                let cable =
                    [arr(tail), arr(tail - dir * 0.04), [tail.x - 0.06, 0.02, 0.003], [tail.x - 0.1, 0.07, 0.003]];
                centre_capped_tube(b, &cable, 0.003);
            }
        }
        2 => {
            let round = b.chance(0.5);
            if round {
                let r = b.r(0.06, 0.08);
                b.post(0.0, 0.0, r, 0.0, 0.015);
            } else {
                let size = [b.r(0.1, 0.13), b.r(0.1, 0.13), 0.02];
                b.cuboid([0.0, 0.0, 0.01], size);
            }
            let (rm, lb) = (b.r(0.028, 0.035), b.r(0.12, 0.16));
            let zc = 0.02 + b.r(0.02, 0.05) + lb / 2.0;
            let half = lb / 2.0;
            b.lathe(
                [0.0, 0.0, zc - half],
                &[(0.0, 0.0), (rm * 0.8, 0.0), (rm, rm * 0.4), (rm, lb - rm), (rm * 0.7, lb - rm * 0.25), (0.0, lb)],
            );
            let ya = rm + 0.008;
            b.beam([0.0, -ya, 0.02], [0.0, ya, 0.02], 0.02, 0.01);
            for s in [-1.0, 1.0] {
                b.cuboid([0.0, s * ya, (0.02 + zc) / 2.0], [0.02, 0.008, zc - 0.02 + 0.01]);
                b.cylinder([0.0, s * (rm - 0.004), zc], [0.0, s * (ya + 0.012), zc], 0.011);
            }
            b.cylinder([rm - 0.004, 0.0, zc - lb * 0.1], [rm + 0.006, 0.0, zc - lb * 0.1], 0.008);
            b.cylinder([rm - 0.004, 0.0, zc + lb * 0.1], [rm + 0.004, 0.0, zc + lb * 0.1], 0.005);
        }
        _ => {
            let (bl, bw, bh) = (b.r(0.1, 0.14), b.r(0.07, 0.09), b.r(0.03, 0.045));
            b.prism_xz(&[[bl / 2.0, 0.0], [bl / 2.0, bh * 0.6], [-bl / 2.0, bh], [-bl / 2.0, 0.0]], bw, 0.0);
            b.cuboid([bl * 0.25, 0.0, bh * 0.72], [0.025, 0.025, 0.006]);
            let (rise, reach) = (b.r(0.15, 0.3), b.r(0.08, 0.15));
            let x0 = -bl * 0.3;
            let mut neck = vec![[x0, 0.0, bh - 0.005], [x0, 0.0, bh + rise * 0.4]];
            neck.extend(
                ellipse_arc(
                    [x0 + reach, 0.0, bh + rise * 0.4],
                    [1.0, 0.0, 0.0],
                    [0.0, 0.0, 1.0],
                    [reach, rise * 0.6],
                    [PI, 0.4],
                    10,
                )
                .into_iter()
                .skip(1),
            );
            centre_capped_tube(b, &neck, 0.005);
            let (p, q) = (neck[neck.len() - 2], neck[neck.len() - 1]);
            let dir = (v3(q) - v3(p)).normalize();
            let tip = v3(q) + dir * 0.04;
            b.cylinder(q, arr(tip), 0.009);
            b.torus(arr(v3(q) + dir * 0.005), arr(dir), 0.009, 0.002);
            b.lathe_along(
                arr(tip - dir * 0.01),
                arr(tip + dir),
                &[(0.0, 0.0), (0.014, 0.01), (0.013, 0.035), (0.0, 0.05)],
            );
        }
    }
}

/// Printer, one of three kinds: an inkjet with a rear sheet feeder tilted
/// back (paper in it by chance), a front output slot (a recess in the body)
/// with its tray out and a stop flap; an all-in-one inkjet whose scanner lid
/// is shut or open over the glass, with a tilted control panel; a laser
/// printer with a recessed output tray on top, paper cassette drawer, panel
/// and by chance the manual-feed flap open.
fn printer(b: &mut Builder) {
    match b.int(0, 2) {
        0 => inkjet(b, false),
        1 => inkjet(b, true),
        _ => laser(b),
    }
}

fn inkjet(b: &mut Builder, scanner: bool) {
    let (d, w) = (b.r(0.3, 0.42), b.r(0.4, 0.5));
    let h = if scanner { b.r(0.16, 0.22) } else { b.r(0.12, 0.17) };
    let (sz, sh, sd) = (h * 0.25, b.r(0.02, 0.03), d * b.r(0.3, 0.45));
    // body round the output slot, open at the front
    b.cuboid([0.0, 0.0, sz / 2.0], [d, w, sz]);
    b.cuboid([0.0, 0.0, (sz + sh + h) / 2.0], [d, w, h - sz - sh]);
    b.cuboid([-sd / 2.0, 0.0, sz + sh / 2.0], [d - sd, w, sh + 0.002]);
    for s in [-1.0, 1.0] {
        b.cuboid([d / 2.0 - sd / 2.0, s * (w / 2.0 - 0.015), sz + sh / 2.0], [sd, 0.03, sh + 0.002]);
    }
    let out = b.r(0.05, 0.18);
    let tray_x = d / 2.0 - sd / 2.0 + out / 2.0;
    b.cuboid([tray_x, 0.0, sz + 0.003], [sd + out, w * 0.6, 0.006]);
    b.cuboid([d / 2.0 + out - 0.003, 0.0, sz + 0.015], [0.006, w * 0.5, 0.024]);
    if b.chance(0.5) {
        b.cuboid([tray_x, 0.0, sz + 0.01], [sd * 0.8 + out, w * 0.5, 0.008]);
    }
    let lean = b.r(0.3, 0.6);
    let len = b.r(0.12, 0.2);
    let foot = [-d / 2.0 + 0.04, 0.0, h - 0.01];
    let end = [foot[0] - len * lean.sin(), 0.0, foot[2] + len * lean.cos()];
    if !scanner || b.chance(0.5) {
        b.beam(foot, end, w * 0.7, 0.006);
        if b.chance(0.6) {
            b.beam([foot[0] + 0.006, 0.0, foot[2]], [end[0] + 0.006, 0.0, end[2] - 0.03], w * 0.55, 0.006);
        }
        for s in [-1.0, 1.0] {
            b.beam([foot[0], s * w * 0.36, foot[2]], [end[0], s * w * 0.36, end[2]], 0.01, 0.02);
        }
    }
    if scanner {
        let theta = if b.chance(0.5) { 0.0 } else { b.r(0.4, 1.2) };
        if theta > 0.0 {
            b.cuboid([0.0, 0.0, h - 0.003], [d - 0.06, w - 0.1, 0.008]);
        }
        hinged_lid(b, [-d / 2.0, 0.0, h], [d, w, 0.02], theta);
        b.cuboid_rot([d / 2.0 + 0.02, w * 0.2, h * 0.75], [0.05, w * 0.4, 0.012], [0.0, 0.6, 0.0]);
    } else {
        let panel = Frame::new([d * 0.3, w * 0.3, h], [0.0; 3]);
        button_grid(b, &panel, [0.0, 0.0], [2, 3], [0.02, 0.02], [0.012, 0.012, 0.006]);
    }
}

fn laser(b: &mut Builder) {
    let (d, w, h) = (b.r(0.35, 0.45), b.r(0.38, 0.45), b.r(0.25, 0.38));
    let rec = b.r(0.04, 0.07);
    let z0 = 0.006;
    b.cuboid([0.0, 0.0, z0 + (h - rec) / 2.0], [d, w, h - rec]);
    // walls round the recessed output tray
    let zt = z0 + h - rec / 2.0;
    for s in [-1.0, 1.0] {
        b.cuboid([0.0, s * (w / 2.0 - 0.03), zt], [d, 0.06, rec]);
    }
    b.cuboid([-d / 2.0 + d * 0.12, 0.0, zt], [d * 0.24, w - 0.1, rec]);
    b.cuboid([d / 2.0 - 0.02, 0.0, zt - rec * 0.25], [0.04, w - 0.1, rec * 0.5]);
    let slope = (rec * 0.6 / (d * 0.6)).atan();
    b.cuboid_rot([d * 0.05, 0.0, z0 + h - rec + rec * 0.3], [d * 0.66, w - 0.1, 0.01], [0.0, slope, 0.0]);
    if b.chance(0.5) {
        b.cuboid([d * 0.05, 0.0, z0 + h - rec + rec * 0.3 + 0.008], [0.2, w * 0.5, 0.01]);
    }
    let pull = b.r(0.0, 0.06);
    let ch = h * 0.22;
    b.cuboid([d / 2.0 - 0.1 + pull, 0.0, z0 + ch / 2.0 + 0.004], [0.22, w - 0.03, ch]);
    b.cuboid([d / 2.0 + pull + 0.004, 0.0, z0 + ch * 0.7], [0.012, w * 0.3, 0.012]);
    b.cuboid_rot([d / 2.0 + 0.005, w * 0.25, z0 + h - 0.04], [0.04, w * 0.35, 0.03], [0.0, 0.5, 0.0]);
    if b.chance(0.4) {
        let open = b.r(0.6, 1.3);
        let hz = z0 + ch + 0.03;
        let l = h * 0.35;
        let (s, c) = open.sin_cos();
        b.cuboid_rot([d / 2.0 + l / 2.0 * s, 0.0, hz + l / 2.0 * c], [0.01, w * 0.7, l], [0.0, open, 0.0]);
    }
    for (x, y) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
        b.cuboid([x * (d / 2.0 - 0.03), y * (w / 2.0 - 0.03), z0 / 2.0 + 0.0005], [0.025, 0.025, z0 + 0.001]);
    }
}

/// Remote control, one of three layouts: a TV remote (power key, 3x4 number
/// pad, a direction ring round an OK key, volume and channel rockers, colour
/// keys); a slim streaming remote (big ring, a few round keys); an air
/// conditioner remote (display window, big keys). The body is a rounded slab
/// or a side profile with a battery hump underneath (an open underside); an
/// IR window at the front end.
fn remote_control(b: &mut Builder) {
    let layout = b.int(0, 2);
    let l = match layout {
        0 => b.r(0.17, 0.23),
        1 => b.r(0.12, 0.16),
        _ => b.r(0.13, 0.17),
    };
    let w = match layout {
        0 => b.r(0.045, 0.055),
        1 => b.r(0.03, 0.04),
        _ => b.r(0.05, 0.06),
    };
    let t = b.r(0.014, 0.022);
    if b.chance(0.5) {
        let hl = b.r(0.05, 0.08);
        b.prism_xz(
            &[
                [-l / 2.0, 0.004],
                [-l / 2.0 + 0.012, 0.0],
                [-l / 2.0 + hl, 0.0],
                [-l / 2.0 + hl + 0.015, 0.005],
                [l / 2.0 - 0.012, 0.004],
                [l / 2.0, 0.006],
                [l / 2.0, t * 0.8],
                [l / 2.0 - 0.01, t],
                [-l / 2.0, t],
            ],
            w,
            0.0,
        );
    } else {
        let corner = w * b.r(0.2, 0.45);
        b.prism_xy(&rounded_rect(l, w, corner), 0.0, t);
    }
    b.cuboid([l / 2.0, 0.0, t * 0.5], [0.004, w * 0.5, t * 0.4]);
    let f = Frame::new([0.0, 0.0, t], [0.0; 3]);
    let key = |u: f64| [u, 0.0];
    match layout {
        0 => {
            b.post(l * 0.42, -w * 0.25, 0.005, t - 0.001, t + 0.003);
            button_grid(b, &f, key(l * 0.22), [4, 3], [0.013, w * 0.27], [0.009, w * 0.2, 0.004]);
            ring_pad(b, [-l * 0.02, 0.0, t], 0.014);
            for s in [-1.0, 1.0] {
                f.cuboid(b, [-l * 0.2, s * w * 0.3, 0.0012], [0.03, 0.01, 0.004]);
            }
            button_grid(b, &f, key(-l * 0.32), [1, 4], [0.01, w * 0.2], [0.006, w * 0.14, 0.004]);
        }
        1 => {
            ring_pad(b, [l * 0.22, 0.0, t], w * 0.32);
            button_grid(b, &f, key(-l * 0.08), [3, 2], [0.018, w * 0.45], [0.012, w * 0.3, 0.004]);
            f.cylinder(b, [l * 0.42, 0.0, -0.001], [l * 0.42, 0.0, 0.003], 0.004);
        }
        _ => {
            f.cuboid(b, [l * 0.2, 0.0, 0.001], [l * 0.32, w * 0.75, 0.004]);
            button_grid(b, &f, key(-l * 0.2), [3, 2], [0.022, w * 0.45], [0.016, w * 0.35, 0.005]);
            b.post(-l * 0.42, 0.0, 0.007, t - 0.001, t + 0.004);
        }
    }
}

/// A direction ring (torus) round an OK key on a face at height `c[2]`.
fn ring_pad(b: &mut Builder, c: [f64; 3], r: f64) {
    b.torus([c[0], c[1], c[2] + 0.0008], [0.0, 0.0, 1.0], r, (r * 0.22).max(0.002));
    b.post(c[0], c[1], r * 0.5, c[2] - 0.001, c[2] + 0.0025);
}

/// Desk telephone, one of three kinds: an office phone (wedge base, keypad,
/// display and function keys on its slope, the handset on a raised cradle,
/// a coiled cord looping to the table); a rotary phone (dial plate, finger
/// wheel with ten finger-hole rims and a stop, the handset across two fork
/// posts, coiled cord); a cordless phone standing in its charging base (a
/// slot between a rest and a lip), keypad and screen on its face, by chance
/// an antenna.
fn telephone(b: &mut Builder) {
    match b.int(0, 2) {
        0 => office_phone(b),
        1 => rotary_phone(b),
        _ => cordless_phone(b),
    }
}

fn office_phone(b: &mut Builder) {
    let (l, w) = (b.r(0.18, 0.23), b.r(0.2, 0.26));
    let (hf, hb) = (b.r(0.025, 0.035), b.r(0.06, 0.085));
    let cw = 0.065;
    b.prism_xz(
        &[[l / 2.0, 0.0], [l / 2.0, hf], [-l / 2.0 + 0.03, hb], [-l / 2.0, hb], [-l / 2.0, 0.0]],
        w - cw,
        -cw / 2.0,
    );
    let yc = w / 2.0 - cw / 2.0;
    b.cuboid([0.0, yc, hb / 2.0], [l, cw, hb]);
    let hl = b.r(0.19, 0.22);
    handset(b, [0.0, yc, hb], [1.0, 0.0], hl);
    b.cuboid([0.0, yc, hb + 0.004], [0.03, 0.02, 0.01]);
    let run = l - 0.03;
    let theta = ((hb - hf) / run).atan();
    let f = Frame::new([0.015, -cw / 2.0, (hf + hb) / 2.0], [0.0, theta, 0.0]);
    let span = w - cw;
    button_grid(b, &f, [run * 0.2, -span * 0.15], [4, 3], [0.016, 0.018], [0.011, 0.013, 0.006]);
    f.cuboid(b, [-run * 0.3, -span * 0.1, 0.0], [0.04, span * 0.5, 0.005]);
    let n = b.int(3, 5);
    button_grid(b, &f, [run * 0.1, span * 0.3], [n, 1], [0.016, 0.02], [0.01, 0.014, 0.006]);
    let p0 = [hl * 0.45, yc, hb + 0.01];
    let mid = [l / 2.0 + 0.05, w / 2.0 + 0.04, 0.008];
    let turns = [b.r(8.0, 12.0), b.r(8.0, 12.0)];
    coil(b, p0, mid, turns[0], 0.006, 0.002);
    coil(b, mid, [-l / 4.0, w / 2.0 + 0.002, 0.02], turns[1], 0.006, 0.002);
}

fn rotary_phone(b: &mut Builder) {
    let (l, w) = (b.r(0.2, 0.23), b.r(0.15, 0.18));
    let (hf, hb) = (b.r(0.035, 0.05), b.r(0.09, 0.11));
    let xt = -l * 0.1;
    b.prism_xz(
        &[[l / 2.0, 0.0], [l / 2.0, hf], [xt, hb], [-l / 2.0 + 0.012, hb], [-l / 2.0, hb - 0.012], [-l / 2.0, 0.0]],
        w,
        0.0,
    );
    let run = l / 2.0 - xt;
    let theta = ((hb - hf) / run).atan();
    let f = Frame::new([(l / 2.0 + xt) / 2.0, 0.0, (hf + hb) / 2.0], [0.0, theta, 0.0]);
    let dr = (w * 0.3).min(run * 0.45);
    f.cylinder(b, [0.0, 0.0, -0.002], [0.0, 0.0, 0.004], dr);
    ring_face(b, &f, dr);
    let xf = (-l / 2.0 + xt) / 2.0;
    let hl = b.r(0.2, 0.22);
    let fork_h = 0.035;
    for s in [-1.0, 1.0] {
        b.post(xf, s * hl * 0.2, 0.007, hb - 0.002, hb + fork_h);
        b.beam([xf - 0.012, s * hl * 0.2, hb + fork_h], [xf + 0.012, s * hl * 0.2, hb + fork_h], 0.01, 0.008);
    }
    handset(b, [xf, 0.0, hb + fork_h - 0.024], [0.0, 1.0], hl);
    let turns = b.r(10.0, 16.0);
    coil(b, [xf, -hl * 0.45, hb + fork_h - 0.02], [-l / 4.0, -w / 2.0 - 0.002, 0.03], turns, 0.006, 0.002);
}

/// The finger wheel of a rotary dial on the face `f` (w out of it): a ring,
/// ten finger-hole rims round it, a centre card and the finger stop.
fn ring_face(b: &mut Builder, f: &Frame, dr: f64) {
    let wheel = f.sub([0.0, 0.0, 0.004], [0.0; 3]);
    ring(b, wheel.at([0.0; 3]), wheel.dir([0.0, 0.0, 1.0]), [dr * 0.4, dr * 0.92], 0.005);
    wheel.cylinder(b, [0.0, 0.0, -0.001], [0.0, 0.0, 0.004], dr * 0.35);
    for k in 0..10 {
        let a = 0.6 + 0.45 * k as f64;
        b.torus(
            wheel.at([dr * 0.68 * a.cos(), dr * 0.68 * a.sin(), 0.005]),
            wheel.dir([0.0, 0.0, 1.0]),
            dr * 0.14,
            0.0017,
        );
    }
    wheel.cuboid(b, [dr * 0.8 * 0.2f64.cos(), -dr * 0.8 * 0.2f64.sin(), 0.006], [0.01, 0.004, 0.008]);
}

fn cordless_phone(b: &mut Builder) {
    let (bl, bw, bh) = (b.r(0.09, 0.11), b.r(0.09, 0.11), b.r(0.025, 0.035));
    b.cuboid([0.0, 0.0, bh / 2.0], [bl, bw, bh]);
    let (hl, hw, ht) = (b.r(0.14, 0.16), b.r(0.045, 0.05), b.r(0.02, 0.025));
    let lean = b.r(0.15, 0.3);
    let slot = 0.012;
    let e = [bl * 0.15, 0.0, bh - slot];
    let f = standing(e, lean, hl, ht);
    // rest behind the handset and a lip in front of it: a slot it stands in
    let rest = f.at([-hl / 2.0 + 0.03, 0.0, ht / 2.0 + 0.008]);
    b.cuboid([(rest[0] - bl / 2.0) / 2.0, 0.0, bh + 0.02], [rest[0] + bl / 2.0, bw, 0.04]);
    b.cuboid([e[0] + 0.008, 0.0, bh + 0.004], [0.01, bw, 0.008]);
    b.cylinder([bl / 2.0 - 0.015, bw * 0.3, bh - 0.002], [bl / 2.0 - 0.015, bw * 0.3, bh + 0.003], 0.004);
    f.slab(b, [0.0; 3], [hl, hw, ht], hw * 0.25);
    let face = f.sub([0.0, 0.0, -ht / 2.0], [PI, 0.0, 0.0]);
    button_grid(b, &face, [-hl * 0.15, 0.0], [4, 3], [0.012, 0.013], [0.009, 0.01, 0.004]);
    face.cuboid(b, [hl * 0.22, 0.0, 0.0], [0.04, hw * 0.75, 0.003]);
    ring_pad(b, face.at([hl * 0.06, 0.0, 0.0]), 0.008);
    if b.chance(0.4) {
        let base = f.at([hl / 2.0 - 0.005, hw * 0.3, 0.0]);
        b.post(base[0], base[1], 0.005, base[2] - 0.01, base[2] + 0.05);
    }
}

/// A telephone handset lying horizontally along `dir` (x, y) centred over
/// (c[0], c[1]), its cups' undersides at height c[2]: an arched grip between
/// an ear cup and a mouth cup.
fn handset(b: &mut Builder, c: [f64; 3], dir: [f64; 2], len: f64) {
    let at = |s: f64, dz: f64| [c[0] + dir[0] * s, c[1] + dir[1] * s, c[2] + dz];
    let end = len / 2.0 - 0.025;
    b.beam(at(-end, 0.03), at(0.0, 0.04), 0.04, 0.022);
    b.beam(at(0.0, 0.04), at(end, 0.03), 0.04, 0.022);
    for s in [-1.0, 1.0] {
        b.cylinder(at(s * end, 0.0), at(s * end, 0.035), 0.025);
    }
}

// --- shared parts ----------------------------------------------------------

/// A local frame for parts on tilted or turned faces: rotated like
/// `cuboid_rot` by roll, pitch, yaw, then placed at `origin`.
#[derive(Clone, Copy)]
struct Frame {
    origin: Vector3<f64>,
    rot: UnitQuaternion<f64>,
}

impl Frame {
    fn new(origin: [f64; 3], rpy: [f64; 3]) -> Self {
        Self { origin: v3(origin), rot: UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]) }
    }

    /// World point of the local point `p`.
    fn at(&self, p: [f64; 3]) -> [f64; 3] {
        arr(self.origin + self.rot * v3(p))
    }

    /// World direction of the local direction `p`.
    fn dir(&self, p: [f64; 3]) -> [f64; 3] {
        arr(self.rot * v3(p))
    }

    /// A frame at the local point `origin`, further turned by `rpy`.
    fn sub(&self, origin: [f64; 3], rpy: [f64; 3]) -> Frame {
        Frame { origin: v3(self.at(origin)), rot: self.rot * UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]) }
    }

    fn cuboid(&self, b: &mut Builder, centre: [f64; 3], size: [f64; 3]) {
        let (r, p, y) = self.rot.euler_angles();
        b.cuboid_rot(self.at(centre), size, [r, p, y]);
    }

    fn cylinder(&self, b: &mut Builder, a: [f64; 3], c: [f64; 3], radius: f64) {
        b.cylinder(self.at(a), self.at(c), radius);
    }

    /// A slab with rounded corners: `size` = length (u), width (v), thickness (w).
    fn slab(&self, b: &mut Builder, centre: [f64; 3], size: [f64; 3], corner: f64) {
        let pose = Isometry3::from_parts(Translation3::from(v3(self.at(centre))), self.rot);
        b.prism(&rounded_rect(size[0], size[1], corner), size[2], pose);
    }
}

fn v3(p: [f64; 3]) -> Vector3<f64> {
    Vector3::new(p[0], p[1], p[2])
}

fn arr(v: Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Hollow vessel about the vertical axis through `base`: `outer` is its outer
/// wall from the bottom edge up to the rim (heights rising above the floor);
/// the inner wall follows it `wall` inside, down to a floor at height `floor`.
fn vessel(b: &mut Builder, base: [f64; 3], outer: &[(f64, f64)], wall: f64, floor: f64) {
    let mut profile = vec![(0.0, outer[0].1)];
    profile.extend_from_slice(outer);
    for &(r, h) in outer.iter().rev().take_while(|p| p.1 > floor) {
        profile.push(((r - wall).max(wall), h));
    }
    profile.push(((radius_at(outer, floor) - wall).max(wall), floor));
    profile.push((0.0, floor));
    b.lathe(base, &profile);
}

/// Radius of the outline `outer` (going up) at height `h`, on its highest
/// segment spanning `h` (the wall, not a foot).
fn radius_at(outer: &[(f64, f64)], h: f64) -> f64 {
    for s in outer.windows(2).rev() {
        let ((r0, h0), (r1, h1)) = (s[0], s[1]);
        if h1 > h0 && (h0..=h1).contains(&h) {
            return r0 + (r1 - r0) * (h - h0) / (h1 - h0);
        }
    }
    outer.last().map_or(0.0, |p| p.0)
}

/// A hollow ring (a short tube) of `radii` = inner, outer, `len` long from
/// `a` along the unit `axis`.
fn ring(b: &mut Builder, a: [f64; 3], axis: [f64; 3], radii: [f64; 2], len: f64) {
    let tip = [a[0] + axis[0], a[1] + axis[1], a[2] + axis[2]];
    b.lathe_along(a, tip, &[(radii[0], 0.0), (radii[1], 0.0), (radii[1], len), (radii[0], len)]);
}

/// An open-topped box of four walls `t` thick on a floor: outer `size`,
/// centred over `c`, standing on `z0`.
fn open_top_box(b: &mut Builder, c: [f64; 2], z0: f64, size: [f64; 3], t: f64) {
    let [l, w, h] = size;
    b.cuboid([c[0], c[1], z0 + t / 2.0], [l, w, t]);
    for s in [-1.0, 1.0] {
        b.cuboid([c[0] + s * (l - t) / 2.0, c[1], z0 + h / 2.0], [t, w, h]);
        b.cuboid([c[0], c[1] + s * (w - t) / 2.0, z0 + h / 2.0], [l - 2.0 * t, t, h]);
    }
}

/// A flat lid hinged on the line along y through `hinge`, lying towards +x
/// when shut, swung up by `theta`.
fn hinged_lid(b: &mut Builder, hinge: [f64; 3], size: [f64; 3], theta: f64) {
    let (s, c) = theta.sin_cos();
    let (hx, hz) = (size[0] / 2.0, size[2] / 2.0);
    b.cuboid_rot([hinge[0] + hx * c - hz * s, hinge[1], hinge[2] + hx * s + hz * c], size, [0.0, -theta, 0.0]);
}

/// A handle in the x-z plane, out towards +x from the wall points `top` and
/// `bottom` (x, z): a loop reaching `reach` beyond the further of them,
/// round (`square` 1) or squared (towards 0), a tube of radius `r`.
fn handle_loop(b: &mut Builder, top: [f64; 2], bottom: [f64; 2], reach: f64, square: f64, r: f64) {
    let cx = top[0].max(bottom[0]);
    let (cz, hz) = ((top[1] + bottom[1]) / 2.0, (top[1] - bottom[1]) / 2.0);
    let mut path = vec![[top[0], 0.0, top[1]]];
    for k in 0..=12 {
        let a = FRAC_PI_2 - PI * k as f64 / 12.0;
        let (s, c) = a.sin_cos();
        let x = cx + reach * c.abs().powf(square);
        let z = cz + hz * s.signum() * s.abs().powf(square);
        path.push([x, 0.0, z]);
    }
    path.push([bottom[0], 0.0, bottom[1]]);
    centre_capped_tube(b, &path, r);
}

/// Flat beams (`width` across, `height` thick) between consecutive points.
fn beams(b: &mut Builder, path: &[[f64; 3]], width: f64, height: f64) {
    for s in path.windows(2) {
        b.beam(s[0], s[1], width, height);
    }
}

/// A coiled cord: a helix of `turns` about the segment `p0`-`p1`, coil
/// radius `rc`, wire radius `rw`.
fn coil(b: &mut Builder, p0: [f64; 3], p1: [f64; 3], turns: f64, rc: f64, rw: f64) {
    let (a, c) = (v3(p0), v3(p1));
    let axis = (c - a).normalize();
    let side = axis.cross(&if axis.z.abs() < 0.9 { Vector3::z() } else { Vector3::x() }).normalize();
    let up = axis.cross(&side);
    let n = (turns * 10.0) as usize;
    let path: Vec<[f64; 3]> = (0..=n)
        .map(|k| {
            let s = k as f64 / n as f64;
            let (sn, cs) = (TAU * turns * s).sin_cos();
            arr(a + (c - a) * s + rc * (cs * side + sn * up))
        })
        .collect();
    centre_capped_tube(b, &path, rw);
}

/// A closed hexahedron from one face's corners `a` (in order round it) and
/// the opposite face's `c` (same order).
fn hexa(b: &mut Builder, a: [[f64; 3]; 4], c: [[f64; 3]; 4]) {
    let vertices: Vec<Point3<f64>> = a.iter().chain(c.iter()).map(|p| Point3::new(p[0], p[1], p[2])).collect();
    let mut triangles = vec![[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7]];
    for i in 0..4u32 {
        let j = (i + 1) % 4;
        triangles.extend([[i, j, j + 4], [i, j + 4, i + 4]]);
    }
    push_outward(b, vertices, triangles);
}

/// Outline of an `l` x `w` rectangle centred on the origin, its corners
/// rounded to radius `r`, counter-clockwise.
fn rounded_rect(l: f64, w: f64, r: f64) -> Vec<[f64; 2]> {
    let r = r.min(l * 0.499).min(w * 0.499);
    let mut out = Vec::new();
    for (q, (sx, sy)) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)].into_iter().enumerate() {
        for k in 0..=4 {
            let a = FRAC_PI_2 * (q as f64 + k as f64 / 4.0);
            out.push([sx * (l / 2.0 - r) + r * a.cos(), sy * (w / 2.0 - r) + r * a.sin()]);
        }
    }
    out
}

/// Key caps in rows on the face `f` (w up): each row's key widths in units
/// of `pitch` (a negative width is a gap), the first row at the back (v = 0)
/// and the rest in front of it (-v), from u = 0.
fn key_rows(b: &mut Builder, f: &Frame, rows: &[&[f64]], pitch: f64, height: f64) {
    for (r, row) in rows.iter().enumerate() {
        let v = -(r as f64 + 0.5) * pitch;
        let mut u = 0.0;
        for &w in row.iter() {
            let span = w.abs() * pitch;
            if w > 0.0 {
                f.cuboid(b, [u + span / 2.0, v, height * 0.3], [span - 0.15 * pitch, 0.85 * pitch, height]);
            }
            u += span;
        }
    }
}

/// `count` = (along u, along v) buttons of `cap` size (u, v, height) on the
/// face `f` (w up), centred on `centre` (u, v), `pitch` apart.
fn button_grid(b: &mut Builder, f: &Frame, centre: [f64; 2], count: [usize; 2], pitch: [f64; 2], cap: [f64; 3]) {
    for i in 0..count[0] {
        for j in 0..count[1] {
            let u = centre[0] + (i as f64 - (count[0] - 1) as f64 / 2.0) * pitch[0];
            let v = centre[1] + (j as f64 - (count[1] - 1) as f64 / 2.0) * pitch[1];
            f.cuboid(b, [u, v, cap[2] * 0.3], cap);
        }
    }
}
