//! Casting rays of a (real or expanded) field of view through the map: the
//! rear-side-voxel gain of a view (Isler et al. 2016), the ray entropy of the
//! paper's focus point and its view entropy (ENT).

use nalgebra::{Point3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::map::grid::KeyBox;
use crate::map::raycast::{point_key, ray_keys, VoxelQuery};
use crate::map::{voxel_entropy, Key};

/// Parameters of the ray queries (paper Table I).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RayConfig {
    /// Angle between neighbouring rays, in yaw and in pitch (degrees).
    pub angular_step_deg: f64,
    /// Length of every ray from the camera position (m).
    pub max_range_m: f64,
    /// The authors' code also adds the entropy of a ray's end voxel.
    pub include_end_voxel: bool,
    /// What a ray of a candidate view scores for its RSV gain.
    pub rsv_gain: RsvGain,
    /// Yaw range of the RSV rays: "fov" (the camera's, centred on the optical
    /// axis) or [low, high] degrees from low in steps.
    pub rsv_h_deg: AngleRange,
    /// Pitch range of the RSV rays, as `rsv_h_deg`.
    pub rsv_v_deg: AngleRange,
}

impl Default for RayConfig {
    fn default() -> Self {
        Self {
            angular_step_deg: 5.0,
            max_range_m: 4.5,
            include_end_voxel: false,
            rsv_gain: RsvGain::RearSide,
            rsv_h_deg: AngleRange::Fov,
            rsv_v_deg: AngleRange::Fov,
        }
    }
}

/// The RSV gain's ray test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RsvGain {
    /// The paper (Isler et al.): the first occupied voxel is directly behind an unknown one.
    RearSide,
    /// The upper bound of the authors' code: the ray reaches any occupied
    /// voxel, the floor layer included (their past-the-end read when it finds
    /// a zero key).
    AnyOccupied,
    /// The authors' code as it runs (`planning::authors`): OctoMap's
    /// `castRay`, then the voxel one past the end of `computeRayKeys`' keys,
    /// read from the storage an earlier, longer ray left, must be unknown.
    PastTheEnd,
}

/// A range of ray angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AngleRange {
    /// The field of view in question, rays symmetric about its axis.
    Fov,
    /// From `low` to at most `high` degrees, in angular steps from `low`.
    Deg([f64; 2]),
}

impl Serialize for AngleRange {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match self {
            AngleRange::Fov => s.serialize_str("fov"),
            AngleRange::Deg(r) => r.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for AngleRange {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            S(String),
            R([f64; 2]),
        }
        match Raw::deserialize(d)? {
            Raw::S(s) if s == "fov" => Ok(AngleRange::Fov),
            Raw::R([a, b]) if a.is_finite() && b.is_finite() && a <= b && a >= -90.0 && b <= 90.0 => {
                Ok(AngleRange::Deg([a, b]))
            }
            _ => Err(serde::de::Error::custom("expected \"fov\" or [low, high] degrees with -90 <= low <= high <= 90")),
        }
    }
}

impl AngleRange {
    /// Ray angles (radians): for `Fov`, `floor(half / step)` steps each side of 0.
    pub fn angles(&self, fov: f64, step: f64) -> Vec<f64> {
        match self {
            AngleRange::Fov => {
                let n = ((fov / 2.0) / step + 1e-9).floor() as i64;
                (-n..=n).map(|i| i as f64 * step).collect()
            }
            AngleRange::Deg([lo, hi]) => {
                let (lo, hi) = (lo.to_radians(), hi.to_radians());
                let n = ((hi - lo) / step + 1e-9).floor() as i64;
                (0..=n).map(|i| lo + i as f64 * step).collect()
            }
        }
    }
}

/// A field of view: horizontal and vertical angles, radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fov {
    /// Horizontal angle (rad).
    pub h: f64,
    /// Vertical angle (rad).
    pub v: f64,
}

impl Fov {
    /// A FoV from horizontal and vertical angles in degrees.
    pub fn from_degrees(h: f64, v: f64) -> Self {
        Self { h: h.to_radians(), v: v.to_radians() }
    }
}

/// Work done by ray queries (for the paper's complexity check).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct RayCounters {
    /// Number of rays cast.
    pub rays_cast: u64,
    /// Number of voxels inside the box the rays visited (with repeats across rays).
    pub voxels_visited: u64,
}

impl RayCounters {
    /// Adds the counts of `o`.
    pub fn add(&mut self, o: &RayCounters) {
        self.rays_cast += o.rays_cast;
        self.voxels_visited += o.voxels_visited;
    }
}

/// Unit ray directions of a field of view (hfov x vfov, radians) about a
/// camera rotation (MuJoCo camera frame: x right, y up, looking along -z), at
/// `step` radians: yaw and pitch offsets symmetric about the optical axis,
/// `floor(half / step)` each side. `skip_below` drops rays pitched lower than
/// that many radians below the lowest (0: keep all).
pub fn fov_rays(rotation: &UnitQuaternion<f64>, hfov: f64, vfov: f64, step: f64, skip_below: f64) -> Vec<Vector3<f64>> {
    grid_rays(rotation, &AngleRange::Fov.angles(hfov, step), &AngleRange::Fov.angles(vfov, step), skip_below)
}

/// Rays at every yaw of `yaws` and pitch of `pitches` (radians), rows from the
/// lowest pitch; `skip_below` drops pitches less than that above the lowest.
pub fn grid_rays(rotation: &UnitQuaternion<f64>, yaws: &[f64], pitches: &[f64], skip_below: f64) -> Vec<Vector3<f64>> {
    let lowest = pitches.iter().cloned().fold(f64::INFINITY, f64::min);
    let mut out = Vec::with_capacity(yaws.len() * pitches.len());
    for &b in pitches {
        if skip_below > 0.0 && b < lowest + skip_below - 1e-9 {
            continue;
        }
        for &a in yaws {
            let d = Vector3::new(a.sin() * b.cos(), b.sin(), -a.cos() * b.cos());
            out.push(rotation * d);
        }
    }
    out
}

/// What one ray found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayResult {
    /// Sum of voxel entropies inside the box before the first occupied voxel
    /// (plus the end voxel's when configured).
    pub entropy: f64,
    /// The first occupied voxel inside the box, within range.
    pub hit: Option<Key>,
    /// That voxel is directly preceded along the ray by an unknown voxel.
    pub rear_side: bool,
    /// Voxels inside the box the ray visited.
    pub voxels: u64,
}

/// Voxel entropy of a log-odds value, remembering the last distinct value:
/// along a ray most known voxels share one value (clamped free space), so
/// exp and ln run rarely.
#[derive(Debug, Clone, Copy)]
struct EntropyCache {
    last: f32,
    value: f64,
}

impl EntropyCache {
    fn new() -> Self {
        Self { last: f32::NAN, value: 0.0 }
    }

    #[inline]
    fn of(&mut self, lo: Option<f32>) -> f64 {
        match lo {
            None => std::f64::consts::LN_2,
            Some(l) if l.to_bits() == self.last.to_bits() => self.value,
            Some(l) => {
                self.last = l;
                self.value = voxel_entropy(octomap_sys::probability(l as f64));
                self.value
            }
        }
    }
}

/// Casts one ray from `origin` along unit `dir` to max range: the keys of
/// OctoMap's `computeRayKeys(origin, end)` followed by the end voxel itself
/// (the last key within range; never one past it, unlike the authors'
/// `*ray.end()`), voxels outside the box ignored. Every voxel within range
/// counts for the entropy up to the first occupied one; `include_end_voxel`
/// adds that occupied voxel's own entropy.
pub fn cast(
    map: &impl VoxelQuery,
    bounds: &KeyBox,
    resolution: f64,
    origin: &Point3<f64>,
    dir: &Vector3<f64>,
    cfg: &RayConfig,
) -> RayResult {
    let o = [origin.x as f32, origin.y as f32, origin.z as f32];
    let e = origin + dir * cfg.max_range_m;
    let e = [e.x as f32, e.y as f32, e.z as f32];
    let mut res = RayResult { entropy: 0.0, hit: None, rear_side: false, voxels: 0 };
    let mut ent = EntropyCache::new();
    // state of the previous key inside the box: Some(None) unknown, Some(Some(l)) known
    let mut prev: Option<Option<f32>> = None;
    let mut visit = |k: Key| -> bool {
        if !bounds.contains(&k) {
            prev = None;
            return true;
        }
        res.voxels += 1;
        let lo = map.log_odds(k);
        if lo.is_some_and(|l| l >= 0.0) {
            res.hit = Some(k);
            res.rear_side = matches!(prev, Some(None));
            if cfg.include_end_voxel {
                res.entropy += ent.of(lo);
            }
            return false;
        }
        res.entropy += ent.of(lo);
        prev = Some(lo);
        true
    };
    let mut stopped = false;
    if ray_keys(o, e, resolution, |k| {
        let go = visit(k);
        stopped = !go;
        go
    }) && !stopped
    {
        // computeRayKeys leaves out the end voxel: it is the ray's last one
        if let Some(k) = point_key(e, resolution) {
            visit(k);
        }
    }
    res
}

/// Casts a bundle of rays; returns per-ray results and counters.
pub fn cast_all(
    map: &impl VoxelQuery,
    bounds: &KeyBox,
    resolution: f64,
    origin: &Point3<f64>,
    dirs: &[Vector3<f64>],
    cfg: &RayConfig,
    counters: &mut RayCounters,
) -> Vec<RayResult> {
    let out: Vec<RayResult> = dirs.iter().map(|d| cast(map, bounds, resolution, origin, d, cfg)).collect();
    counters.rays_cast += dirs.len() as u64;
    counters.voxels_visited += out.iter().map(|r| r.voxels).sum::<u64>();
    out
}
