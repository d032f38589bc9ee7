//! The sampling baseline (paper Appendix): RRT* in 3D camera-position space
//! from the current camera position to the NBV, avoiding the forbidden
//! cylinder and the obstacles; around each path node (those more than 1 m
//! from start and goal) views are sampled and the best by view entropy (ENT)
//! becomes the next intermediate target. Seeded: the same seed gives the same
//! path and samples.

use nalgebra::{Point3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::geometry::{look_rotation, solid_lower_bound, CameraPose, Solid};
use crate::rng::Rng;

/// The tree's and the sampled views' height band starts this far below the
/// view height (m): the authors' 0.3 m under their 0.45 m views (`rrt_star.py`,
/// `plan_inspection_path.py`; the paper does not say).
pub const BAND_BELOW_VIEW_M: f64 = 0.15;
/// ... and ends this far above it (m): the authors' 0.5 m. Higher camera
/// positions, pitched up, are out of the wheeled robot's reach (issue 43).
pub const BAND_ABOVE_VIEW_M: f64 = 0.05;

/// Settings of the RRT* planner and its view sampling (the `rrt` section of the configuration).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RrtConfig {
    /// Longest extension of the tree towards a sample (m).
    pub step_m: f64,
    /// Iterations per plan; all of them run (the path keeps improving).
    pub max_iterations: usize,
    /// Probability that a sample is the goal itself.
    pub goal_bias: f64,
    /// Neighbourhood radius of the rewiring (choose-parent and rewire) step (m).
    pub rewire_radius_m: f64,
    /// Edges are checked for collisions at this spacing (m).
    pub edge_check_m: f64,
    /// Path nodes this close to the start or the goal (m) get no sampled views.
    pub drop_near_m: f64,
    /// Views sampled around each intermediate path node.
    pub views_per_node: usize,
    /// Inner radius of the shell around a node in which views are sampled (m).
    pub sample_radius_min_m: f64,
    /// Outer radius of that shell (m).
    pub sample_radius_max_m: f64,
    /// Yaw and pitch of sampled views: uniform within +- this of facing the axis (degrees).
    pub sample_angle_deg: f64,
    /// Lowest camera height allowed (m); per robot: view height - [`BAND_BELOW_VIEW_M`] unless set.
    pub z_min_m: f64,
    /// Highest camera height allowed (m); per robot: view height + [`BAND_ABOVE_VIEW_M`] unless set.
    pub z_max_m: f64,
    /// Sampling region: within this radius of the axis (m).
    pub region_radius_m: f64,
    /// Clearance of the camera from obstacles and the forbidden cylinder (m;
    /// the end-effector sphere's radius unless set).
    pub clearance_m: f64,
    /// Radius of the forbidden cylinder around the object axis (m; the
    /// controller's unless set).
    pub forbidden_radius_m: f64,
}

impl Default for RrtConfig {
    fn default() -> Self {
        Self {
            step_m: 0.5,
            max_iterations: 5000,
            goal_bias: 0.1,
            rewire_radius_m: 1.0,
            edge_check_m: 0.05,
            drop_near_m: 1.0,
            views_per_node: 20,
            sample_radius_min_m: 0.05,
            sample_radius_max_m: 0.4,
            sample_angle_deg: 30.0,
            z_min_m: 0.45 - BAND_BELOW_VIEW_M,
            z_max_m: 0.45 + BAND_ABOVE_VIEW_M,
            region_radius_m: 4.5,
            clearance_m: 0.12,
            forbidden_radius_m: 2.75,
        }
    }
}

/// Where the camera may be.
#[derive(Debug, Clone)]
pub struct FreeSpace<'a> {
    /// The static obstacles.
    pub obstacles: &'a [Solid],
    /// Height band, region, clearance and forbidden radius (and the planner's settings).
    pub cfg: RrtConfig,
}

impl FreeSpace<'_> {
    /// True when the camera may be at `p`: within the height band and the region,
    /// and clear of the forbidden cylinder and the obstacles by `clearance_m`.
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        let c = &self.cfg;
        if p.z < c.z_min_m || p.z > c.z_max_m {
            return false;
        }
        let r = p.x.hypot(p.y);
        if r < c.forbidden_radius_m + c.clearance_m || r > c.region_radius_m {
            return false;
        }
        self.obstacles.iter().all(|s| solid_lower_bound(s, p) > c.clearance_m)
    }

    /// True when the straight segment from `a` to `b` is free, checked every `edge_check_m`.
    pub fn edge(&self, a: &Point3<f64>, b: &Point3<f64>) -> bool {
        let n = ((b - a).norm() / self.cfg.edge_check_m).ceil().max(1.0) as usize;
        (0..=n).all(|i| self.contains(&(a + (b - a) * (i as f64 / n as f64))))
    }
}

/// An RRT* tree and the path it found.
#[derive(Debug, Clone, PartialEq)]
pub struct RrtResult {
    /// Tree nodes (camera positions, m); node 0 is the start.
    pub nodes: Vec<Point3<f64>>,
    /// Parent of each node (`usize::MAX` for the start).
    pub parents: Vec<usize>,
    /// Path length from the start to each node (m).
    pub costs: Vec<f64>,
    /// Start to goal, empty when no path was found.
    pub path: Vec<Point3<f64>>,
    /// Length of the path (m; infinite when none was found).
    pub cost: f64,
    /// Iterations run (all of `max_iterations`).
    pub iterations: usize,
}

impl RrtResult {
    /// True when a path to the goal was found.
    pub fn found(&self) -> bool {
        !self.path.is_empty()
    }
}

/// RRT* from `start` to `goal`, all iterations of the budget (the path keeps
/// shortening as the tree is rewired).
pub fn plan(start: &Point3<f64>, goal: &Point3<f64>, space: &FreeSpace, rng: &mut Rng) -> RrtResult {
    let c = space.cfg;
    let mut nodes = vec![*start];
    let mut parents = vec![usize::MAX];
    let mut costs = vec![0.0];
    let mut goal_node: Option<usize> = None;
    for _ in 0..c.max_iterations {
        let sample = if rng.uniform() < c.goal_bias {
            *goal
        } else {
            let a = rng.range(0.0, std::f64::consts::TAU);
            let r = c.region_radius_m * rng.uniform().sqrt();
            Point3::new(r * a.cos(), r * a.sin(), rng.range(c.z_min_m, c.z_max_m))
        };
        let (near, _) = nodes
            .iter()
            .enumerate()
            .map(|(i, n)| (i, (n - sample).norm_squared()))
            .fold((0, f64::INFINITY), |b, x| if x.1 < b.1 { x } else { b });
        let d = sample - nodes[near];
        let dist = d.norm();
        if dist < 1e-9 {
            continue;
        }
        let new = if dist > c.step_m { nodes[near] + d * (c.step_m / dist) } else { sample };
        if !space.contains(&new) || !space.edge(&nodes[near], &new) {
            continue;
        }
        // choose the cheapest parent among the neighbours
        let neigh: Vec<usize> = (0..nodes.len()).filter(|&i| (nodes[i] - new).norm() <= c.rewire_radius_m).collect();
        let mut parent = near;
        let mut cost = costs[near] + (new - nodes[near]).norm();
        for &i in &neigh {
            let ci = costs[i] + (new - nodes[i]).norm();
            if ci + 1e-12 < cost && space.edge(&nodes[i], &new) {
                parent = i;
                cost = ci;
            }
        }
        let id = nodes.len();
        nodes.push(new);
        parents.push(parent);
        costs.push(cost);
        // rewire the neighbours through the new node
        for &i in &neigh {
            let ci = cost + (nodes[i] - new).norm();
            if ci + 1e-12 < costs[i] && space.edge(&new, &nodes[i]) {
                let delta = costs[i] - ci;
                parents[i] = id;
                // propagate the saving to the subtree
                let mut stack = vec![i];
                while let Some(k) = stack.pop() {
                    costs[k] -= delta;
                    stack.extend((0..nodes.len()).filter(|&j| parents[j] == k));
                }
            }
        }
        if (new - goal).norm() < 1e-9 && goal_node.is_none_or(|g| costs[id] < costs[g]) {
            goal_node = Some(id);
        }
    }
    // the goal node's cost may have dropped by rewiring: read it at the end
    let goal_node =
        (0..nodes.len()).filter(|&i| (nodes[i] - goal).norm() < 1e-9).min_by(|&a, &b| costs[a].total_cmp(&costs[b]));
    let mut path = vec![];
    let mut cost = f64::INFINITY;
    if let Some(g) = goal_node {
        cost = costs[g];
        let mut k = g;
        while k != usize::MAX {
            path.push(nodes[k]);
            k = parents[k];
        }
        path.reverse();
    }
    RrtResult { nodes, parents, costs, path, cost, iterations: c.max_iterations }
}

/// The path nodes that get sampled views: more than `drop_near_m` from start and goal.
pub fn intermediate_nodes(path: &[Point3<f64>], cfg: &RrtConfig) -> Vec<Point3<f64>> {
    let (Some(s), Some(g)) = (path.first(), path.last()) else { return vec![] };
    path.iter().filter(|p| (*p - s).norm() > cfg.drop_near_m && (*p - g).norm() > cfg.drop_near_m).cloned().collect()
}

/// `views_per_node` camera poses around `node`: positions in the spherical
/// shell of radii [min, max] that are free, orientations facing the axis
/// horizontally, turned by a yaw and a pitch uniform in +- sample_angle.
pub fn sample_views(node: &Point3<f64>, space: &FreeSpace, rng: &mut Rng) -> Vec<CameraPose> {
    let c = space.cfg;
    let a = c.sample_angle_deg.to_radians();
    let mut out = Vec::with_capacity(c.views_per_node);
    let mut tries = 0;
    while out.len() < c.views_per_node && tries < 100 * c.views_per_node {
        tries += 1;
        // uniform direction on the sphere, radius uniform in the shell
        let z = rng.range(-1.0, 1.0);
        let t = rng.range(0.0, std::f64::consts::TAU);
        let s = (1.0 - z * z).sqrt();
        let r = rng.range(c.sample_radius_min_m, c.sample_radius_max_m);
        let p = node + Vector3::new(s * t.cos(), s * t.sin(), z) * r;
        let (yaw, pitch) = (rng.range(-a, a), rng.range(-a, a));
        if !space.contains(&p) {
            continue;
        }
        let facing = Vector3::new(-p.x, -p.y, 0.0).normalize();
        let d = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw) * facing;
        let dir = d * pitch.cos() + Vector3::z() * pitch.sin();
        out.push(CameraPose { position: p, rotation: look_rotation(&dir, &Vector3::z()) });
    }
    out
}
