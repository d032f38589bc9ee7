//! Coverage ground truth on the map's voxel grid.
//!
//! The *surface* is every voxel the object's surface passes through above the
//! floor contact (dense surface samples at a quarter voxel). The *observable*
//! surface (the default, [`GtMode::Observable`]) keeps the surface voxels
//! that a dense reference scan hits with ray end points: the candidate views
//! at the view height and at the lowest and highest camera heights the robot
//! can hold, rendered without the robot at 640 x 480, no map update. It is
//! what the authors' ground truth is in effect (see
//! `docs/authors-protocol.md`). The reference scan costs a few hundred
//! renders, so its result is cached on disk, keyed by everything it depends on.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::config::{CameraConfig, ViewSpaceConfig};
use crate::error::{Error, Result};
use crate::map::{coord_to_key, Key};
use crate::planning::view_space;
use crate::sim::objects::{Fnv, Object};
use crate::sim::scan_rig::ScanRig;

/// Which voxels coverage is measured against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GtMode {
    /// Surface voxels that the reference scan hits.
    Observable,
    /// Every surface voxel above `map.gt_z_min_m`.
    Surface,
}

/// The ground truth's settings (the `gt` section of the configuration).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GtConfig {
    /// Which voxels coverage is measured against.
    pub mode: GtMode,
    /// Image width of the reference scan, pixels (the authors' sensor: 640 x 480).
    pub scan_width: u32,
    /// Image height of the reference scan, pixels.
    pub scan_height: u32,
    /// Rings of the reference scan: 3 (the view space's height and the
    /// lowest and highest camera heights the robot reaches) or 1 (the view
    /// space's height only). The paper does not say; its sensitivity is in
    /// `docs/sensitivity.md`.
    pub rings: u32,
    /// Height of the lowest ring below the view height (m): the lowest camera
    /// height the wheeled robot holds.
    pub ring_below_m: f64,
    /// Height of the highest ring above the view height (m): the highest camera
    /// height the wheeled robot holds looking level.
    pub ring_above_m: f64,
}

impl Default for GtConfig {
    fn default() -> Self {
        Self {
            mode: GtMode::Observable,
            scan_width: 640,
            scan_height: 480,
            rings: 3,
            ring_below_m: 0.2,
            ring_above_m: 0.25,
        }
    }
}

/// The reference scan's views and sensor.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceScan {
    /// The candidate view space (its own height is one of `heights`).
    pub views: ViewSpaceConfig,
    /// Camera heights of the view rings.
    pub heights: Vec<f64>,
    /// The scan camera (its width and height are the reference scan's).
    pub camera: CameraConfig,
}

impl ReferenceScan {
    /// The view space at its own height and at `z_min`, `z_max` (the lowest and
    /// highest camera heights), with the camera's FoV and range at the GT's image size.
    pub fn new(views: &ViewSpaceConfig, z_min: f64, z_max: f64, camera: &CameraConfig, gt: &GtConfig) -> Self {
        let mut heights = vec![views.height_m];
        let others = if gt.rings > 1 { vec![z_min, z_max] } else { vec![] };
        for z in others {
            if !heights.iter().any(|h| (h - z).abs() < 1e-9) {
                heights.push(z);
            }
        }
        let camera = CameraConfig { width: gt.scan_width, height: gt.scan_height, ..*camera };
        Self { views: *views, heights, camera }
    }

    fn hash(&self, h: &mut Fnv) {
        let c = &self.camera;
        h.u64(c.width as u64);
        h.u64(c.height as u64);
        h.f64s(&[c.vfov_deg, c.max_range_m, c.floor_z_m]);
        h.u64(self.views.positions as u64);
        h.f64s(&[self.views.radius_m, self.views.offset_deg]);
        h.f64s(&self.heights);
    }
}

/// The ground truth: the surface voxels, and which of them coverage counts.
#[derive(Debug, Clone)]
pub struct GroundTruth {
    /// Voxel edge length of the grid the keys are on (m).
    pub resolution: f64,
    /// Which voxels coverage counts.
    pub mode: GtMode,
    /// Surface voxels, sorted and distinct.
    pub surface: Vec<Key>,
    /// Per surface voxel: hit by the reference scan (all true when there was none).
    pub observable: Vec<bool>,
    /// Number of observable voxels (None: no reference scan was made).
    pub observable_len: Option<usize>,
}

/// The surface voxels of an object: samples at a quarter voxel, those above `z_min`.
pub fn surface_keys(object: &Object, resolution: f64, z_min: f64) -> Vec<Key> {
    let mut set = HashSet::new();
    for p in object.surface_samples(resolution / 4.0) {
        if p.z <= z_min {
            continue;
        }
        if let Some(k) = key_of(p.x, p.y, p.z, resolution) {
            set.insert(k);
        }
    }
    let mut keys: Vec<Key> = set.into_iter().collect();
    keys.sort();
    keys
}

fn key_of(x: f64, y: f64, z: f64, res: f64) -> Option<Key> {
    let k = |c: f64| {
        let k = coord_to_key(c, res);
        (0..=u16::MAX as i64).contains(&k).then_some(k as u16)
    };
    Some(Key { x: k(x)?, y: k(y)?, z: k(z)? })
}

impl GroundTruth {
    /// Every surface voxel counts (`GtMode::Surface`, no reference scan).
    pub fn surface(object: &Object, resolution: f64, z_min: f64) -> Self {
        let surface = surface_keys(object, resolution, z_min);
        let observable = vec![true; surface.len()];
        Self { resolution, mode: GtMode::Surface, surface, observable, observable_len: None }
    }

    /// The surface, and which voxels of it are in `observed`.
    pub fn from_observed(surface: Vec<Key>, observed: &HashSet<Key>, resolution: f64, mode: GtMode) -> Self {
        let observable: Vec<bool> = surface.iter().map(|k| observed.contains(k)).collect();
        let n = observable.iter().filter(|b| **b).count();
        Self { resolution, mode, surface, observable, observable_len: Some(n) }
    }

    /// The ground truth of `gt.mode`. The reference scan comes from the cache
    /// in `cache_dir` when it holds it; otherwise it is computed and stored
    /// there (in surface mode it is skipped).
    /// `progress(done, total)` is called per rendered view; an error from it
    /// (a stop request) ends the scan with that error, nothing cached.
    pub fn build(
        object: &Object,
        resolution: f64,
        z_min: f64,
        gt: &GtConfig,
        scan: &ReferenceScan,
        cache_dir: Option<&Path>,
        progress: &mut dyn FnMut(usize, usize) -> Result<()>,
    ) -> Result<Self> {
        let surface = surface_keys(object, resolution, z_min);
        let key = cache_key(object, resolution, z_min, scan);
        let file = cache_dir.map(|d| cache_file(d, object, key));
        let cached = file.as_deref().and_then(|f| read_cache(f, key));
        let observed = match cached {
            Some(keys) => keys,
            // surface mode needs no reference scan: report it only when cached
            None if gt.mode == GtMode::Surface => {
                let observable = vec![true; surface.len()];
                return Ok(Self { resolution, mode: GtMode::Surface, surface, observable, observable_len: None });
            }
            None => {
                let keys = observed_keys(object, resolution, scan, progress)?;
                if let Some(f) = &file {
                    // a cache that cannot be written costs time, not results
                    if let Err(e) = write_cache(f, key, object, &surface, &keys) {
                        eprintln!("warning: ground-truth cache not written: {e}");
                    }
                }
                keys
            }
        };
        Ok(Self::from_observed(surface, &observed, resolution, gt.mode))
    }

    /// The number of observable voxels when the cache holds the reference scan.
    pub fn cached_observable(
        object: &Object,
        resolution: f64,
        z_min: f64,
        scan: &ReferenceScan,
        cache_dir: &Path,
    ) -> Option<usize> {
        let key = cache_key(object, resolution, z_min, scan);
        let observed = read_cache(&cache_file(cache_dir, object, key), key)?;
        Some(surface_keys(object, resolution, z_min).iter().filter(|k| observed.contains(k)).count())
    }

    /// Number of ground-truth voxels coverage counts.
    pub fn len(&self) -> usize {
        match self.mode {
            GtMode::Surface => self.surface.len(),
            GtMode::Observable => self.observable_len.unwrap_or(self.surface.len()),
        }
    }

    /// True when coverage counts no voxel.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// True when surface voxel `i` counts for `coverage`.
    pub fn counts(&self, i: usize) -> bool {
        self.mode == GtMode::Surface || self.observable[i]
    }
}

/// Keys of the reference scan's ray end points that lie on the object's
/// surface voxels' grid (every hit within range, above the floor).
/// `progress(done, total)` after each view: its error ends the scan.
pub fn observed_keys(
    object: &Object,
    resolution: f64,
    scan: &ReferenceScan,
    progress: &mut dyn FnMut(usize, usize) -> Result<()>,
) -> Result<HashSet<Key>> {
    let mut rig = ScanRig::new(object, &scan.camera)?;
    let mut img = rig.camera.placeholder();
    let mut out = HashSet::new();
    let total = scan.heights.len() * (scan.views.positions as usize) * 5;
    let mut done = 0;
    let max_range = scan.camera.max_range_m;
    for &z in &scan.heights {
        let vcfg = ViewSpaceConfig { height_m: z, ..scan.views };
        for view in view_space::generate(&vcfg) {
            rig.place(&view.pose);
            rig.camera.render_into(&mut rig.scene, &mut img)?;
            let no_return = img.far_m * 0.999;
            let o = img.pose.position;
            let r = img.pose.rotation.to_rotation_matrix();
            for row in 0..img.height {
                for col in 0..img.width {
                    let d = img.at(row, col) as f64;
                    if !d.is_finite() || d >= no_return {
                        continue;
                    }
                    let v = r * img.pixel_ray_camera(row, col) * d;
                    if v.norm() > max_range {
                        continue;
                    }
                    // the map sees float32 points
                    let p = o + v;
                    let (x, y, z) = (p.x as f32 as f64, p.y as f32 as f64, p.z as f32 as f64);
                    if z < scan.camera.floor_z_m {
                        continue;
                    }
                    if let Some(k) = key_of(x, y, z, resolution) {
                        out.insert(k);
                    }
                }
            }
            done += 1;
            progress(done, total)?;
        }
    }
    Ok(out)
}

const CACHE_VERSION: u64 = 1;

fn cache_key(object: &Object, resolution: f64, z_min: f64, scan: &ReferenceScan) -> u64 {
    let mut h = Fnv::new();
    h.u64(CACHE_VERSION);
    h.u64(object.geometry_hash());
    h.f64s(&[resolution, z_min]);
    scan.hash(&mut h);
    h.finish()
}

/// `DIR/gt/<object>-<key>.json`.
fn cache_file(dir: &Path, object: &Object, key: u64) -> PathBuf {
    dir.join("gt").join(format!("{}-{key:016x}.json", sanitize(&object.name)))
}

fn sanitize(name: &str) -> String {
    name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect()
}

/// The cache file: what it was made from, and the observed surface keys.
#[derive(Serialize, Deserialize)]
struct CacheFile {
    version: u64,
    key: String,
    object: String,
    surface_voxels: usize,
    observable_voxels: usize,
    /// x, y, z of each observable key.
    keys: Vec<u16>,
}

fn read_cache(path: &Path, key: u64) -> Option<HashSet<Key>> {
    let bytes = std::fs::read(path).ok()?;
    let c: CacheFile = serde_json::from_slice(&bytes).ok()?;
    if c.version != CACHE_VERSION || c.key != format!("{key:016x}") || !c.keys.len().is_multiple_of(3) {
        return None;
    }
    Some(c.keys.chunks_exact(3).map(|k| Key { x: k[0], y: k[1], z: k[2] }).collect())
}

fn write_cache(path: &Path, key: u64, object: &Object, surface: &[Key], observed: &HashSet<Key>) -> Result<()> {
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d).map_err(|e| Error::io(d, e))?;
    }
    // only what is on the surface matters; sorted so that files compare
    let mut keys: Vec<Key> = surface.iter().filter(|k| observed.contains(k)).copied().collect();
    keys.sort();
    let c = CacheFile {
        version: CACHE_VERSION,
        key: format!("{key:016x}"),
        object: object.name.clone(),
        surface_voxels: surface.len(),
        observable_voxels: keys.len(),
        keys: keys.iter().flat_map(|k| [k.x, k.y, k.z]).collect(),
    };
    crate::util::write_json_atomic(path, &c)
}

/// The cache folder: `$FOCUSNBV_CACHE_DIR`, else `$XDG_CACHE_HOME/focusnbv`,
/// else `~/.cache/focusnbv` (None when none of these is known).
pub fn default_cache_dir() -> Option<PathBuf> {
    let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty()).map(PathBuf::from);
    var("FOCUSNBV_CACHE_DIR")
        .or_else(|| var("XDG_CACHE_HOME").map(|d| d.join("focusnbv")))
        .or_else(|| var("HOME").map(|d| d.join(".cache").join("focusnbv")))
}
