//! Reconstruction metrics on the OctoMap: entropy over the metrics box,
//! coverage against the ground truth, known volume and voxel counts.

use serde::Serialize;

use crate::config::MapConfig;
use crate::error::Result;
use crate::evaluation::ground_truth::GroundTruth;
use crate::map::grid::KeyBox;
use crate::map::{voxel_entropy, OcTree};

/// Metrics of a map.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Metrics {
    /// Fraction of ground-truth voxels occupied at this or any earlier
    /// measurement (the paper's coverage: it never decreases).
    pub coverage: f64,
    /// Fraction of ground-truth voxels occupied in the map now.
    pub map_coverage: f64,
    /// As `coverage`, against every surface voxel (whatever the GT mode).
    pub surface_coverage: f64,
    /// Sum of voxel entropies (nats) over the box, unknown at p = 0.5.
    pub entropy: f64,
    /// Known (free or occupied) volume in the box, m^3.
    pub covered_volume_m3: f64,
    /// Occupied cells in the box (pruned leaves counted per cell).
    pub occupied: u64,
    /// Free cells in the box.
    pub free: u64,
    /// Unknown cells in the box.
    pub unknown: u64,
    /// Accuracy (precision): the fraction of the box's occupied cells within
    /// one voxel (their 26-neighbourhood) of the object's true surface; 1
    /// when none is occupied. Completeness's companion: with a perfect
    /// camera it is what the map's discretisation costs.
    pub accuracy: f64,
    /// Occupied cells in the box farther than one voxel from the surface.
    pub stray_occupied: u64,
}

/// The cells of a leaf (centre key `key`, `half` and `size` as in
/// [`compute`]) inside the box that lie farther than one voxel from every
/// key of `surface` (sorted).
fn stray_cells(key: &[i64; 3], half: i64, size: i64, kb: &KeyBox, surface: &[octomap_sys::Key]) -> u64 {
    let lo: Vec<i64> = (0..3).map(|i| (key[i] - half).max(kb.min[i])).collect();
    let hi: Vec<i64> = (0..3).map(|i| (key[i] - half + size - 1).min(kb.max[i])).collect();
    let near = |x: i64, y: i64, z: i64| {
        (-1..=1).any(|dx| {
            (-1..=1).any(|dy| {
                (-1..=1).any(|dz| {
                    let k = [x + dx, y + dy, z + dz];
                    k.iter().all(|v| (0..=u16::MAX as i64).contains(v))
                        && surface
                            .binary_search(&octomap_sys::Key { x: k[0] as u16, y: k[1] as u16, z: k[2] as u16 })
                            .is_ok()
                })
            })
        })
    };
    let mut stray = 0;
    for x in lo[0]..=hi[0] {
        for y in lo[1]..=hi[1] {
            for z in lo[2]..=hi[2] {
                stray += u64::from(!near(x, y, z));
            }
        }
    }
    stray
}

/// Computes the metrics. Coarse (pruned) leaves are clipped to the box and
/// weighted by the number of cells they cover.
/// `covered` accumulates the ground truth's covered voxels over the calls.
pub fn compute(tree: &OcTree, cfg: &MapConfig, gt: &GroundTruth, covered: &mut Covered) -> Result<Metrics> {
    let r = cfg.resolution_m;
    let kb = KeyBox::from_config(cfg);
    let (lo, hi) = kb.coord_bounds(r);
    let mut leaves = Vec::new();
    tree.leaves_in_box(lo, hi, &mut leaves)?;
    let occ_thres = octomap_sys::logodds(tree.sensor_model().occupancy_threshold) as f32;
    let (mut occupied, mut free, mut entropy_known, mut stray) = (0u64, 0u64, 0.0f64, 0u64);
    for leaf in &leaves {
        let half =
            if leaf.depth >= octomap_sys::TREE_DEPTH { 0 } else { 1i64 << (octomap_sys::TREE_DEPTH - leaf.depth - 1) };
        let size = if half == 0 { 1 } else { 2 * half };
        let key = [leaf.key.x as i64, leaf.key.y as i64, leaf.key.z as i64];
        let mut n = 1u64;
        for (i, k) in key.iter().enumerate() {
            let a = (k - half).max(kb.min[i]);
            let b = (k - half + size - 1).min(kb.max[i]);
            n *= (b - a + 1).max(0) as u64;
        }
        if n == 0 {
            continue;
        }
        let p = octomap_sys::probability(leaf.log_odds as f64);
        entropy_known += n as f64 * voxel_entropy(p);
        if leaf.log_odds >= occ_thres {
            occupied += n;
            stray += stray_cells(&key, half, size, &kb, &gt.surface);
        } else {
            free += n;
        }
    }
    let total = kb.cells();
    let unknown = total - occupied - free;
    let entropy = entropy_known + unknown as f64 * std::f64::consts::LN_2;
    let c = covered.update(tree, gt)?;
    Ok(Metrics {
        coverage: c.coverage,
        map_coverage: c.map_coverage,
        surface_coverage: c.surface_coverage,
        entropy,
        covered_volume_m3: (occupied + free) as f64 * r * r * r,
        occupied,
        free,
        unknown,
        accuracy: if occupied == 0 { 1.0 } else { (occupied - stray) as f64 / occupied as f64 },
        stray_occupied: stray,
    })
}

/// The three coverage figures of one measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoverageFigures {
    /// Fraction of the ground truth covered at this or any earlier measurement.
    pub coverage: f64,
    /// Fraction of the ground truth occupied in the map now.
    pub map_coverage: f64,
    /// Fraction of every surface voxel covered so far.
    pub surface_coverage: f64,
}

/// The covered set: the surface voxels occupied at some measurement so far.
#[derive(Debug, Clone, Default)]
pub struct Covered {
    covered: Vec<bool>,
}

impl Covered {
    /// An empty covered set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Per surface voxel of the ground truth (its order): covered so far
    /// (empty before the first measurement).
    pub fn flags(&self) -> &[bool] {
        &self.covered
    }

    /// Adds the ground-truth voxels occupied now to the covered set; returns
    /// the cumulative, present and cumulative-surface fractions.
    pub fn update(&mut self, tree: &OcTree, gt: &GroundTruth) -> Result<CoverageFigures> {
        if self.covered.len() != gt.surface.len() {
            self.covered = vec![false; gt.surface.len()];
        }
        let occ_thres = octomap_sys::logodds(tree.sensor_model().occupancy_threshold) as f32;
        let (mut now, mut cum, mut cum_surface) = (0usize, 0usize, 0usize);
        for (i, k) in gt.surface.iter().enumerate() {
            let n = tree.search_key(*k, 0)?;
            let occupied = n.known && n.log_odds >= occ_thres;
            self.covered[i] |= occupied;
            if self.covered[i] {
                cum_surface += 1;
            }
            if gt.counts(i) {
                now += occupied as usize;
                cum += self.covered[i] as usize;
            }
        }
        let frac = |n: usize, d: usize| if d == 0 { 0.0 } else { n as f64 / d as f64 };
        Ok(CoverageFigures {
            coverage: frac(cum, gt.len()),
            map_coverage: frac(now, gt.len()),
            surface_coverage: frac(cum_surface, gt.surface.len()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cell_is_stray_beyond_one_voxel_of_the_surface() {
        let kb = KeyBox { min: [0, 0, 0], max: [100, 100, 100] };
        let surface = vec![octomap_sys::Key { x: 50, y: 50, z: 50 }];
        // a finest leaf (half 0, size 1) on, beside (diagonally) and two cells off the surface
        assert_eq!(stray_cells(&[50, 50, 50], 0, 1, &kb, &surface), 0);
        assert_eq!(stray_cells(&[51, 49, 51], 0, 1, &kb, &surface), 0);
        assert_eq!(stray_cells(&[52, 50, 50], 0, 1, &kb, &surface), 1);
        // a pruned leaf of 4 x 4 x 4 cells from (48, 48, 48): the 3 x 3 x 3 cells
        // round the surface voxel that it holds are near, the other 37 stray
        assert_eq!(stray_cells(&[50, 50, 50], 2, 4, &kb, &surface), 64 - 27);
        // cells outside the box do not count
        let small = KeyBox { min: [50, 50, 50], max: [51, 51, 51] };
        assert_eq!(stray_cells(&[50, 50, 50], 2, 4, &small, &surface), 0);
    }
}
