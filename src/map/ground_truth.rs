//! Coverage ground truth: the map-grid voxels that the object's surface passes
//! through, from dense surface samples above the hidden bottom.

use std::collections::HashSet;

use crate::map::{coord_to_key, Key};
use crate::sim::objects::Object;

#[derive(Debug, Clone)]
pub struct GroundTruth {
    pub resolution: f64,
    /// Sorted, distinct.
    pub keys: Vec<Key>,
}

impl GroundTruth {
    /// Samples the surface at a quarter of the voxel size, so that every voxel the
    /// surface passes through holds samples; keeps those above `z_min`.
    pub fn compute(object: &Object, resolution: f64, z_min: f64) -> Self {
        let mut set = HashSet::new();
        for p in object.surface_samples(resolution / 4.0) {
            if p.z <= z_min {
                continue;
            }
            let k = |c: f64| coord_to_key(c, resolution).clamp(0, u16::MAX as i64) as u16;
            set.insert(Key { x: k(p.x), y: k(p.y), z: k(p.z) });
        }
        let mut keys: Vec<Key> = set.into_iter().collect();
        keys.sort();
        Self { resolution, keys }
    }

    pub fn len(&self) -> usize {
        self.keys.len()
    }

    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }
}
