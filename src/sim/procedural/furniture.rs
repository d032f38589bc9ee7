//! Furniture and large household items.

use super::{Builder, Generator};

/// The categories of this file.
pub(super) const CATEGORIES: &[(&str, Generator)] = &[("chair", chair)];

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
