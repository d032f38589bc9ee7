//! The authors' RSV gain as their compiled code computes it
//! (`focus_point.cpp`, `get_view_ig_rsv`): for each ray, OctoMap's `castRay`
//! (unknown voxels ignored); on a hit, `computeRayKeys(origin, hit)` into a
//! `KeyRay` declared inside the ray loop, and the ray counts when
//! `search(*ray.end())` finds no node. `*ray.end()` is one past the last key
//! written. `KeyRay` allocates 100 000 keys whose constructor leaves them
//! uninitialised, and glibc hands every ray the block the previous ray freed,
//! so that slot holds the key an earlier, longer ray wrote at that index, or
//! zero bytes (a key far outside any map: unknown) where none did.
//! [`KeyRaySlots`] is that storage; `tools/authors_rsv.cc` runs their loop
//! against Debian's OctoMap and checks the model (`docs/authors-protocol.md`).

use nalgebra::Vector3;

use crate::map::{Key, OcTree};
use crate::planning::rays::{Fov, RayConfig, RayCounters};
use crate::planning::view_space::View;
use crate::Result;

/// The zero bytes of fresh storage, read as a key.
const ZERO_KEY: Key = Key { x: 0, y: 0, z: 0 };

/// The storage behind the authors' per-ray `KeyRay` over one view-evaluation
/// call: what each index last held. A new call starts from zero keys (in
/// their node the block may hold other data then; only rays longer than
/// every earlier ray of the call can read it).
#[derive(Debug, Clone, Default)]
pub struct KeyRaySlots {
    keys: Vec<Key>,
}

impl KeyRaySlots {
    /// Storage that no ray has written.
    pub fn new() -> Self {
        Self::default()
    }

    /// Writes a ray's keys from index 0, as `computeRayKeys` does.
    fn write(&mut self, ray: &[Key]) {
        if self.keys.len() < ray.len() {
            self.keys.resize(ray.len(), ZERO_KEY);
        }
        self.keys[..ray.len()].copy_from_slice(ray);
    }

    /// The key at index `n`: one past the end of a ray of `n` keys.
    fn at(&self, n: usize) -> Key {
        self.keys.get(n).copied().unwrap_or(ZERO_KEY)
    }
}

/// One ray as the authors' code passes it to `castRay`: float origin and
/// direction (to the ray's end at max range; OctoMap normalises it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuthorsRay {
    /// The camera position.
    pub origin: [f32; 3],
    /// End at max range minus origin.
    pub direction: [f32; 3],
}

/// A view's RSV rays in the authors' loop order: yaw outer (left to right),
/// pitch inner (lowest first), over `cfg.rsv_h_deg` x `cfg.rsv_v_deg`.
pub fn authors_rays(view: &View, fov: Fov, cfg: &RayConfig) -> Vec<AuthorsRay> {
    let step = cfg.angular_step_deg.to_radians();
    let p = view.pose.position;
    let origin = [p.x as f32, p.y as f32, p.z as f32];
    let pitches = cfg.rsv_v_deg.angles(fov.v, step);
    let mut out = Vec::new();
    for a in cfg.rsv_h_deg.angles(fov.h, step) {
        for &b in &pitches {
            let d = view.pose.rotation * Vector3::new(a.sin() * b.cos(), b.sin(), -a.cos() * b.cos());
            let e = p + d * cfg.max_range_m;
            let direction = [0, 1, 2].map(|i| (e[i] - origin[i] as f64) as f32);
            out.push(AuthorsRay { origin, direction });
        }
    }
    out
}

/// What the authors' loop finds on one ray.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AuthorsRayOutcome {
    /// `castRay` reached an occupied voxel within range.
    pub hit: bool,
    /// The voxel read one past the end is unknown: the ray counts.
    pub counts: bool,
    /// Keys `computeRayKeys` wrote (0 without a hit).
    pub keys: usize,
}

/// Runs the authors' per-ray test on `tree`, reading and writing `slots`.
pub fn authors_ray(
    tree: &OcTree,
    ray: &AuthorsRay,
    max_range: f64,
    slots: &mut KeyRaySlots,
    keys: &mut Vec<Key>,
) -> Result<AuthorsRayOutcome> {
    let o = ray.origin.map(f64::from);
    let hit = tree.cast_ray(o, ray.direction.map(f64::from), true, max_range)?;
    if !hit.hit {
        return Ok(AuthorsRayOutcome { hit: false, counts: false, keys: 0 });
    }
    // computeRayKeys resets the ray first, also when it returns false
    if !tree.compute_ray_keys(o, [hit.x, hit.y, hit.z].map(f64::from), keys)? {
        keys.clear();
    }
    slots.write(keys);
    let counts = !tree.search_key(slots.at(keys.len()), 0)?.known;
    Ok(AuthorsRayOutcome { hit: true, counts, keys: keys.len() })
}

/// A view's gain by the authors' code: the rays that count, evaluated in
/// their order with `slots` carried over from the views evaluated before it
/// in the same call.
pub fn past_the_end_gain(
    tree: &OcTree,
    view: &View,
    fov: Fov,
    cfg: &RayConfig,
    slots: &mut KeyRaySlots,
    counters: &mut RayCounters,
) -> Result<u32> {
    let mut keys = Vec::new();
    let mut gain = 0;
    for ray in authors_rays(view, fov, cfg) {
        let r = authors_ray(tree, &ray, cfg.max_range_m, slots, &mut keys)?;
        counters.rays_cast += 1;
        counters.voxels_visited += r.keys as u64;
        gain += r.counts as u32;
    }
    Ok(gain)
}

/// The input of `tools/authors_rsv.cc` for `views`, in one call and in id
/// order: `views N`, then per view `view ID RAYS MAX_RANGE` and its rays
/// (`authors_rays`) as lines `ox oy oz dx dy dz`.
pub fn harness_input(views: &[View], fov: Fov, cfg: &RayConfig) -> String {
    use std::fmt::Write;
    let mut out = format!("views {}\n", views.len());
    for v in views {
        let rays = authors_rays(v, fov, cfg);
        // writing to a String cannot fail
        let _ = writeln!(out, "view {} {} {}", v.id, rays.len(), cfg.max_range_m);
        for r in rays {
            let [o, d] = [r.origin, r.direction];
            let _ = writeln!(out, "{:e} {:e} {:e} {:e} {:e} {:e}", o[0], o[1], o[2], d[0], d[1], d[2]);
        }
    }
    out
}

/// One view's line of the harness's output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HarnessRow {
    /// The view's id.
    pub view: usize,
    /// Their loop's gain, as compiled.
    pub as_compiled: u32,
    /// The same with the storage made explicit (`KeyRaySlots`' model).
    pub model: u32,
    /// Rays that reach an occupied voxel.
    pub any_hit: u32,
    /// Rays whose last key before the hit is unknown (OctoMap's, no box).
    pub rear_side: u32,
}

/// Parses the harness's output: a line `ID as_compiled model any_hit rear_side` per view.
pub fn parse_harness_output(text: &str) -> Result<Vec<HarnessRow>> {
    text.lines()
        .map(|l| {
            let w: Vec<u32> = l
                .split(' ')
                .map(str::parse)
                .collect::<std::result::Result<_, _>>()
                .map_err(|e| crate::Error::Runtime(format!("authors_rsv output line '{l}': {e}")))?;
            match w[..] {
                [view, as_compiled, model, any_hit, rear_side] => {
                    Ok(HarnessRow { view: view as usize, as_compiled, model, any_hit, rear_side })
                }
                _ => Err(crate::Error::Runtime(format!("authors_rsv output line '{l}': expected 5 numbers"))),
            }
        })
        .collect()
}
