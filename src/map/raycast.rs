//! Ray traversal over the map's key grid: OctoMap's `computeRayKeys`
//! (Amanatides & Woo DDA, OcTreeBaseImpl.hxx) ported with the same float /
//! double arithmetic, so it yields exactly the keys OctoMap does, and the
//! voxel queries it is used with.

use crate::map::{Key, OcTree, KEY_OFFSET};

/// Anything that answers "what is in this voxel": log-odds, or None for unknown.
pub trait VoxelQuery {
    /// The log-odds of the voxel at `key` (finest depth), or None when it is unknown.
    fn log_odds(&self, key: Key) -> Option<f32>;

    /// The OctoMap itself, where this query is one (the authors' RSV gain
    /// calls OctoMap's own `castRay` and `computeRayKeys`).
    fn octree(&self) -> Option<&OcTree> {
        None
    }
}

/// The plain OctoMap query (`search` at the finest depth): the reference.
impl VoxelQuery for OcTree {
    fn log_odds(&self, key: Key) -> Option<f32> {
        match self.search_key(key, 0) {
            Ok(n) if n.known => Some(n.log_odds),
            _ => None,
        }
    }

    fn octree(&self) -> Option<&OcTree> {
        Some(self)
    }
}

fn coord_to_key_checked(c: f32, resolution_factor: f64) -> Option<u16> {
    let scaled = (resolution_factor * c as f64).floor() as i64 + KEY_OFFSET;
    if (0..2 * KEY_OFFSET).contains(&scaled) {
        Some(scaled as u16)
    } else {
        None
    }
}

/// Calls `visit` with the keys of `computeRayKeys(origin, end)` in order (the
/// end voxel excluded, as OctoMap does) until it returns false. Returns false
/// when a point is outside the tree's range or not finite (OctoMap returns
/// false for the first), and for ends in different voxels whose distance is
/// 0 in float: OctoMap's DDA would step that ray forever. The loop stops
/// after the Manhattan key distance + 3 steps whatever its arithmetic (a
/// ray takes at most that many: one per key, one past the end per axis).
pub fn ray_keys(origin: [f32; 3], end: [f32; 3], resolution: f64, mut visit: impl FnMut(Key) -> bool) -> bool {
    let rf = 1.0 / resolution;
    let mut ko = [0u16; 3];
    let mut ke = [0u16; 3];
    if !origin.iter().chain(&end).all(|v| v.is_finite()) {
        return false;
    }
    for i in 0..3 {
        match (coord_to_key_checked(origin[i], rf), coord_to_key_checked(end[i], rf)) {
            (Some(a), Some(b)) => {
                ko[i] = a;
                ke[i] = b;
            }
            _ => return false,
        }
    }
    if ko == ke {
        return true;
    }
    // point3d is float: the direction, its norm and the division are float
    let mut dir = [end[0] - origin[0], end[1] - origin[1], end[2] - origin[2]];
    let norm_sq = dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2];
    let length = (norm_sq as f64).sqrt() as f32;
    for d in &mut dir {
        *d /= length;
    }
    if !(length > 0.0 && dir.iter().all(|d| d.is_finite())) {
        return false;
    }
    if !visit(Key { x: ko[0], y: ko[1], z: ko[2] }) {
        return true;
    }
    let max_steps: i32 = 3 + (0..3).map(|i| (ko[i] as i32 - ke[i] as i32).abs()).sum::<i32>();
    let mut step = [0i32; 3];
    let mut t_max = [f64::MAX; 3];
    let mut t_delta = [f64::MAX; 3];
    for i in 0..3 {
        step[i] = if dir[i] > 0.0 {
            1
        } else if dir[i] < 0.0 {
            -1
        } else {
            0
        };
        if step[i] != 0 {
            let mut border = ((ko[i] as i64 - KEY_OFFSET) as f64 + 0.5) * resolution;
            border += (step[i] as f64 * resolution * 0.5) as f32 as f64;
            t_max[i] = (border - origin[i] as f64) / dir[i] as f64;
            t_delta[i] = resolution / (dir[i] as f64).abs();
        }
    }
    let mut k = [ko[0] as i32, ko[1] as i32, ko[2] as i32];
    let ke = [ke[0] as i32, ke[1] as i32, ke[2] as i32];
    let length = length as f64;
    for _ in 0..max_steps {
        let dim = if t_max[0] < t_max[1] {
            if t_max[0] < t_max[2] {
                0
            } else {
                2
            }
        } else if t_max[1] < t_max[2] {
            1
        } else {
            2
        };
        k[dim] += step[dim];
        t_max[dim] += t_delta[dim];
        if k == ke {
            break;
        }
        if t_max[0].min(t_max[1]).min(t_max[2]) > length {
            break;
        }
        if !visit(Key { x: k[0] as u16, y: k[1] as u16, z: k[2] as u16 }) {
            break;
        }
    }
    true
}

/// The key of a point (OctoMap's `coordToKeyChecked` on a float point).
pub fn point_key(p: [f32; 3], resolution: f64) -> Option<Key> {
    let rf = 1.0 / resolution;
    Some(Key {
        x: coord_to_key_checked(p[0], rf)?,
        y: coord_to_key_checked(p[1], rf)?,
        z: coord_to_key_checked(p[2], rf)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(origin: [f32; 3], end: [f32; 3]) -> (bool, Vec<Key>) {
        let mut out = vec![];
        let ok = ray_keys(origin, end, 0.05, |k| {
            out.push(k);
            out.len() < 10_000
        });
        (ok, out)
    }

    /// The ray: its keys differ in x and y but its float length is
    /// 0, so the direction is (inf, inf, NaN) and OctoMap's DDA never ends.
    #[test]
    fn a_ray_whose_length_underflows_to_zero_is_refused() {
        let (ok, visited) = keys([-1e-25, -1e-25, 0.5], [1e-25, 1e-25, 0.5]);
        assert!(!ok && visited.is_empty(), "{visited:?}");
    }

    #[test]
    fn non_finite_ends_are_refused() {
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            assert_eq!(keys([bad, 0.0, 0.5], [1.0, 0.0, 0.5]), (false, vec![]));
            assert_eq!(keys([0.0, 0.0, 0.5], [1.0, bad, 0.5]), (false, vec![]));
        }
    }

    /// An ordinary ray: face-adjacent keys from the origin's, at most the
    /// Manhattan key distance of them (the end excluded).
    #[test]
    fn an_ordinary_ray_steps_one_face_at_a_time() {
        let (ok, visited) = keys([0.01, 0.02, 0.03], [1.23, -0.71, 0.94]);
        assert!(ok);
        let ends = point_key([0.01, 0.02, 0.03], 0.05).zip(point_key([1.23, -0.71, 0.94], 0.05)).unwrap();
        let d = |a: Key, b: Key| {
            (a.x as i32 - b.x as i32).abs() + (a.y as i32 - b.y as i32).abs() + (a.z as i32 - b.z as i32).abs()
        };
        assert_eq!(visited[0], ends.0);
        assert_eq!(visited.len() as i32, d(ends.0, ends.1));
        assert!(visited.windows(2).all(|w| d(w[0], w[1]) == 1));
        assert!(!visited.contains(&ends.1));
    }
}
