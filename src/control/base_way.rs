//! A differential base's way through clutter: the shortest path on a grid
//! round the obstacles and the forbidden cylinder, to the point its parking
//! law starts from.
//!
//! Why a grid: the base cannot move sideways, so the QP's obstacle rows stop
//! it at the first obstacle on its way, and the circulation row (a velocity
//! along the obstacle) is infeasible with the non-holonomic row (measured:
//! TIAGo stopped at the first box on 181 of the 200 views of the cluttered
//! scene). A path found before the motion gives the steering a direction that
//! goes round them. The base is a disc of the robot's reach (its base's and
//! held arms' spheres): a cell is free when its centre keeps that far and a
//! margin from every obstacle's footprint and outside the forbidden
//! cylinder's circle; Dijkstra's distances on the 8-connected grid are a
//! navigation function, and the base aims a little way down it.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::geometry::Solid;

/// The grid's cell (m).
pub const CELL_M: f64 = 0.05;

/// How far past the obstacles, the start and the target the grid reaches (m):
/// room to go round the outside of the clutter.
const BORDER_M: f64 = 1.5;

/// The base aims at the point this far down its path (m): the grid's
/// 45-degree steps smoothed.
const LOOKAHEAD_M: f64 = 0.3;

/// The margin (m) the way keeps from obstacles beyond the robot's reach (the
/// obstacle rows keep their own).
pub const OBSTACLE_MARGIN_M: f64 = 0.05;

/// Within this distance (m) of the target blocked cells count as free: a
/// parking pose inside a margin (facing the axis, inside the circle the robot
/// may not turn round in) is still reached.
const TARGET_BUBBLE_M: f64 = 0.3;

/// ... and at least this far (m), in sight or not.
const MIN_AIM_M: f64 = 0.1;

/// A base in a blocked cell (parked at a view inside the cylinder's circle,
/// or pushed into an obstacle's margin) heads for the best free cell within
/// this distance (m).
const ESCAPE_M: f64 = 1.0;

/// Horizontal distance (m) from `p` to a solid's footprint (negative inside).
pub fn footprint_distance(solid: &Solid, p: [f64; 2]) -> f64 {
    match solid {
        Solid::Box { center, half, yaw } => {
            let (c, s) = (yaw.cos(), yaw.sin());
            let (dx, dy) = (p[0] - center.x, p[1] - center.y);
            let (lx, ly) = ((c * dx + s * dy).abs() - half.x, (-s * dx + c * dy).abs() - half.y);
            let outside = lx.max(0.0).hypot(ly.max(0.0));
            if outside > 0.0 {
                outside
            } else {
                lx.max(ly)
            }
        }
        Solid::Cylinder { center, radius, .. } => (p[0] - center.x).hypot(p[1] - center.y) - radius,
    }
}

/// The grid, its free cells and each one's path length to the target.
#[derive(Debug, Clone)]
pub struct WayMap {
    origin: [f64; 2],
    nx: usize,
    ny: usize,
    blocked: Vec<bool>,
    /// Path length (m) from each cell to the target; infinite where none.
    cost: Vec<f64>,
    target: [f64; 2],
}

/// A heap entry: a cell and its path length so far (the smallest first).
#[derive(PartialEq)]
struct Entry(f64, usize);

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl WayMap {
    /// The grid round `obstacles`, `from` and the forbidden circle of
    /// `radius` (m, 0 for none), a cell blocked where the base's origin would
    /// come within `clearance` (m) of an obstacle's footprint or inside the
    /// circle; with no path lengths yet ([`WayMap::plan`]).
    pub fn new(obstacles: &[Solid], clearance: f64, radius: f64, from: [f64; 2]) -> Self {
        let (mut lo, mut hi) =
            ([from[0].min(-radius), from[1].min(-radius)], [from[0].max(radius), from[1].max(radius)]);
        for s in obstacles {
            let (c, r) = match s {
                Solid::Box { center, half, .. } => (center, half.x.hypot(half.y)),
                Solid::Cylinder { center, radius, .. } => (center, *radius),
            };
            lo = [lo[0].min(c.x - r), lo[1].min(c.y - r)];
            hi = [hi[0].max(c.x + r), hi[1].max(c.y + r)];
        }
        let pad = clearance + BORDER_M;
        let origin = [lo[0] - pad, lo[1] - pad];
        let nx = ((hi[0] + pad - origin[0]) / CELL_M).ceil() as usize + 1;
        let ny = ((hi[1] + pad - origin[1]) / CELL_M).ceil() as usize + 1;
        let mut blocked = vec![false; nx * ny];
        for j in 0..ny {
            for i in 0..nx {
                let p = [origin[0] + i as f64 * CELL_M, origin[1] + j as f64 * CELL_M];
                blocked[j * nx + i] =
                    p[0].hypot(p[1]) < radius || obstacles.iter().any(|s| footprint_distance(s, p) < clearance);
            }
        }
        Self { origin, nx, ny, blocked, cost: vec![f64::INFINITY; nx * ny], target: from }
    }

    fn cell(&self, p: [f64; 2]) -> Option<usize> {
        let (i, j) = (((p[0] - self.origin[0]) / CELL_M).round(), ((p[1] - self.origin[1]) / CELL_M).round());
        (i >= 0.0 && j >= 0.0 && (i as usize) < self.nx && (j as usize) < self.ny)
            .then(|| j as usize * self.nx + i as usize)
    }

    fn centre(&self, k: usize) -> [f64; 2] {
        [self.origin[0] + (k % self.nx) as f64 * CELL_M, self.origin[1] + (k / self.nx) as f64 * CELL_M]
    }

    /// Where cell `k` leads: the target itself for its own cell, else the cell's centre.
    fn point(&self, k: usize) -> [f64; 2] {
        if self.cost[k] == 0.0 {
            self.target
        } else {
            self.centre(k)
        }
    }

    fn neighbours(&self, k: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let (i, j) = ((k % self.nx) as i64, (k / self.nx) as i64);
        [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1)].into_iter().filter_map(
            move |(di, dj): (i64, i64)| {
                let (a, b) = (i + di, j + dj);
                (a >= 0 && b >= 0 && (a as usize) < self.nx && (b as usize) < self.ny).then(|| {
                    let step = if di != 0 && dj != 0 { std::f64::consts::SQRT_2 } else { 1.0 };
                    (b as usize * self.nx + a as usize, step * CELL_M)
                })
            },
        )
    }

    /// True where the base's origin may be at `p` (inside the grid, not blocked).
    pub fn is_free(&self, p: [f64; 2]) -> bool {
        self.cell(p).is_some_and(|k| !self.blocked[k])
    }

    /// Path lengths over the free cells to `target` (the cells within
    /// `TARGET_BUBBLE_M` (0.3 m) of it count as free: a target in a margin is still
    /// reached).
    pub fn plan(&mut self, target: [f64; 2]) {
        self.target = target;
        self.cost.iter_mut().for_each(|c| *c = f64::INFINITY);
        let Some(t) = self.cell(target) else { return };
        let mut heap = BinaryHeap::new();
        self.cost[t] = 0.0;
        heap.push(Entry(0.0, t));
        while let Some(Entry(d, k)) = heap.pop() {
            if d > self.cost[k] {
                continue;
            }
            let next: Vec<(usize, f64)> = self
                .neighbours(k)
                .filter(|&(n, _)| {
                    let c = self.centre(n);
                    !self.blocked[n] || (c[0] - target[0]).hypot(c[1] - target[1]) <= TARGET_BUBBLE_M
                })
                .collect();
            for (n, step) in next {
                if d + step < self.cost[n] {
                    self.cost[n] = d + step;
                    heap.push(Entry(d + step, n));
                }
            }
        }
    }

    /// True when every point of the segment (sampled at half a cell) is on a
    /// cell with a way to the target.
    fn line_has_way(&self, a: [f64; 2], b: [f64; 2]) -> bool {
        let n = ((b[0] - a[0]).hypot(b[1] - a[1]) / (CELL_M / 2.0)).ceil().max(1.0) as usize;
        (0..=n).all(|k| {
            let t = k as f64 / n as f64;
            self.cell([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]).is_some_and(|c| self.cost[c].is_finite())
        })
    }

    /// The way from `p`: its length (m) and the unit direction to drive; None
    /// where the grid has no way (outside it, or no free cell reaches the
    /// target from within `ESCAPE_M` (1 m)).
    pub fn way(&self, p: [f64; 2]) -> Option<(f64, [f64; 2])> {
        let k = self.cell(p)?;
        let (start, extra) = if self.cost[k].is_finite() {
            (k, 0.0)
        } else {
            // out to the nearest cell with a way (the shortest way out, not a
            // shortcut through the obstacle), of those the one with the shortest way on
            let n = (ESCAPE_M / CELL_M).ceil() as i64;
            let (i, j) = ((k % self.nx) as i64, (k / self.nx) as i64);
            let mut best: Option<(f64, f64, usize)> = None;
            for b in (j - n).max(0)..=(j + n).min(self.ny as i64 - 1) {
                for a in (i - n).max(0)..=(i + n).min(self.nx as i64 - 1) {
                    let c = b as usize * self.nx + a as usize;
                    if !self.cost[c].is_finite() {
                        continue;
                    }
                    let q = self.centre(c);
                    // hops within a cell of each other count as equally near
                    let hop = ((q[0] - p[0]).hypot(q[1] - p[1]) / CELL_M).round();
                    let better = best.is_none_or(|(h, l, _)| hop < h || (hop == h && self.cost[c] < l));
                    if hop * CELL_M <= ESCAPE_M && better {
                        best = Some((hop, self.cost[c], c));
                    }
                }
            }
            let (_, _, c) = best?;
            let q = self.centre(c);
            (c, (q[0] - p[0]).hypot(q[1] - p[1]))
        };
        // Down the navigation function for the lookahead's length, as far as
        // the straight line from the base stays on cells with a way once past
        // MIN_AIM_M (the lookahead would cut the corners of the margins). The
        // direction is the mean of those to the cells walked: one cell's
        // staircase step turned the aim by up to 9 deg, and the heading's
        // saturated law answered +-0.1 rad/s by turns (the base wiggled,
        // 1.5 mm/s sideways from its servos' lag). It is seen from the cell
        // the way starts at: a base in a blocked cell (drifted a centimetre
        // into the margin the way hugs) keeps the way's direction, turned out
        // by its depth below (the nearest free cell changes as it moves: aims
        // at it chattered).
        let mut at = start;
        let mut walked = extra;
        let from = if extra > 0.0 { self.centre(start) } else { p };
        let towards = |q: [f64; 2]| {
            let (dx, dy) = (q[0] - from[0], q[1] - from[1]);
            let d = dx.hypot(dy);
            (d > 1e-9).then(|| [dx / d, dy / d])
        };
        let mut sum = [0.0, 0.0];
        let mut add = |q: [f64; 2]| {
            if let Some(u) = towards(q) {
                sum = [sum[0] + u[0], sum[1] + u[1]];
            }
        };
        while walked < LOOKAHEAD_M && self.cost[at] > 0.0 {
            let Some((n, step)) = self
                .neighbours(at)
                .filter(|&(n, _)| self.cost[n] < self.cost[at])
                .min_by(|a, b| self.cost[a.0].total_cmp(&self.cost[b.0]))
            else {
                break;
            };
            // the first cells always (an aim a centimetre away would turn the
            // base round and round on the spot), then as far as in sight
            if walked >= MIN_AIM_M && extra == 0.0 && !self.line_has_way(p, self.centre(n)) {
                break;
            }
            at = n;
            walked += step;
            add(self.point(at));
        }
        let length = extra + self.cost[start];
        if at == start {
            add(self.point(at));
        }
        if extra > 0.0 {
            // out by the depth, fully at two cells
            let (ox, oy) = (from[0] - p[0], from[1] - p[1]);
            let d = ox.hypot(oy).max(1e-12);
            let n = sum[0].hypot(sum[1]);
            let w = (extra / (2.0 * CELL_M)).min(1.0) * n.max(1.0);
            sum = [sum[0] + w * ox / d, sum[1] + w * oy / d];
        }
        let n = sum[0].hypot(sum[1]);
        if n < 1e-9 {
            return Some((length, [0.0, 0.0]));
        }
        let aim = self.point(at);
        let d = (aim[0] - p[0]).hypot(aim[1] - p[1]);
        Some((length.max(d), [sum[0] / n, sum[1] / n]))
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point3, Vector3};

    use super::*;

    fn post(x: f64, y: f64, r: f64) -> Solid {
        Solid::Cylinder { center: Point3::new(x, y, 0.0), radius: r, z_min: 0.0, z_max: 1.0 }
    }

    /// Where a point driven along the way at 1 cm steps came: where it
    /// ended, the closest it came to the solids' footprints and to the axis,
    /// and the highest y it reached.
    struct Followed {
        end: [f64; 2],
        near: f64,
        axis: f64,
        highest: f64,
    }

    fn follow(map: &WayMap, from: [f64; 2], solids: &[Solid]) -> Followed {
        let mut f = Followed { end: from, near: f64::INFINITY, axis: f64::INFINITY, highest: f64::NEG_INFINITY };
        for _ in 0..5000 {
            let Some((len, d)) = map.way(f.end) else { break };
            let step = len.min(0.01);
            let p = [f.end[0] + step * d[0], f.end[1] + step * d[1]];
            f.near = solids.iter().map(|s| footprint_distance(s, p)).fold(f.near, f64::min);
            f.axis = f.axis.min(p[0].hypot(p[1]));
            f.highest = f.highest.max(p[1]);
            f.end = p;
        }
        f
    }

    #[test]
    fn a_footprint_distance_is_the_rectangles_and_the_circles() {
        let b = Solid::Box { center: Point3::new(1.0, 0.0, 0.5), half: Vector3::new(0.5, 0.2, 0.5), yaw: 0.0 };
        assert!((footprint_distance(&b, [2.0, 0.0]) - 0.5).abs() < 1e-12);
        assert!((footprint_distance(&b, [2.0, 0.6]) - 0.5f64.hypot(0.4)).abs() < 1e-12);
        assert!((footprint_distance(&b, [1.0, 0.1]) + 0.1).abs() < 1e-12);
        // turned a quarter: its long side along y
        let t = Solid::Box {
            center: Point3::new(1.0, 0.0, 0.5),
            half: Vector3::new(0.5, 0.2, 0.5),
            yaw: std::f64::consts::FRAC_PI_2,
        };
        assert!((footprint_distance(&t, [1.0, 1.0]) - 0.5).abs() < 1e-12);
        assert!((footprint_distance(&post(0.0, 0.0, 0.3), [0.0, 1.0]) - 0.7).abs() < 1e-12);
    }

    #[test]
    fn the_way_goes_round_an_obstacle_and_the_cylinder_keeping_its_clearance() {
        // a post on the straight line between start and target, both outside
        // a circle of 2 m; between its margin and the circle a way 0.7 m wide
        let solids = [post(0.0, 3.4, 0.3)];
        let (from, target) = ([2.5, 2.9], [-2.5, 2.9]);
        let mut map = WayMap::new(&solids, 0.4, 2.0, from);
        map.plan(target);
        let Followed { end, near, axis, .. } = follow(&map, from, &solids);
        assert!((end[0] - target[0]).hypot(end[1] - target[1]) < 0.02, "ended at {end:?}");
        // the grid's cells round the clearance down by at most half a diagonal
        assert!(near > 0.4 - CELL_M, "came within {near} m of the post");
        assert!(axis > 2.0 - CELL_M, "came within {axis} m of the axis");
        // and the length is about the shortest path's: between the post and the cylinder
        let (len, _) = map.way(from).unwrap();
        let straight = (from[0] - target[0]).hypot(from[1] - target[1]);
        assert!(len > straight && len < straight * 1.3, "{len} against {straight} straight");
    }

    #[test]
    fn a_corridor_too_narrow_sends_the_way_round_the_outside() {
        // the post's margin reaches into the circle: no way between them, so
        // the way goes round the post's far side
        let solids = [post(0.0, 2.6, 0.3)];
        let (from, target) = ([1.8, 1.8], [-1.8, 1.8]);
        let mut map = WayMap::new(&solids, 0.4, 2.0, from);
        map.plan(target);
        let Followed { end, near, highest, .. } = follow(&map, from, &solids);
        assert!((end[0] - target[0]).hypot(end[1] - target[1]) < 0.02, "ended at {end:?}");
        assert!(near > 0.4 - CELL_M, "came within {near} m of the post");
        assert!(highest > 2.6 + 0.3 + 0.4 - CELL_M, "the way stayed inside: y at most {highest}");
    }

    #[test]
    fn a_base_in_a_blocked_cell_heads_out_to_the_nearest_free_way() {
        // parked inside the cylinder's circle, as at a view
        let mut map = WayMap::new(&[], 0.4, 3.3, [3.2, 0.0]);
        map.plan([0.0, 3.6]);
        assert!(!map.is_free([3.2, 0.0]) && map.is_free([0.0, 3.6]));
        let (_, d) = map.way([3.2, 0.0]).unwrap();
        // outwards and round (counter-clockwise, the shorter way)
        assert!(d[0] > 0.0 || d[1] > 0.0, "{d:?}");
        let Followed { end, axis, .. } = follow(&map, [3.2, 0.0], &[]);
        assert!((end[0]).hypot(end[1] - 3.6) < 0.02, "ended at {end:?}");
        assert!(axis > 3.0, "went further in: {axis}");
    }
}
