//! Thin bridge over OctoMap 1.9 (Debian's `liboctomap-dev`) and a safe
//! [`OcTree`] that owns the tree.
//!
//! The unsafe surface is the `cxx` bridge below; C++ exceptions come back as
//! [`Error`]s and no raw pointer leaves this crate. Coordinates are metres in the
//! world frame; keys are OctoMap's 16-bit voxel keys at the finest depth (16).

use std::path::Path;
use std::pin::Pin;

// The bridge mirrors C++ signatures (coordinates as scalars).
#[allow(clippy::too_many_arguments)]
#[cxx::bridge(namespace = "focusnbv")]
mod ffi {
    /// A voxel key at the finest depth.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
    struct Key {
        x: u16,
        y: u16,
        z: u16,
    }

    /// Result of a node search: `known` is false for unknown space.
    #[derive(Debug, Clone, Copy, PartialEq)]
    struct NodeInfo {
        known: bool,
        log_odds: f32,
    }

    #[derive(Debug, Clone, Copy, PartialEq)]
    struct RayHit {
        hit: bool,
        x: f32,
        y: f32,
        z: f32,
    }

    /// A leaf of the tree: `depth` < 16 marks a pruned (coarse) leaf that
    /// covers 2^(16 - depth) cells per axis starting at its key's cell.
    #[derive(Debug, Clone, Copy, PartialEq)]
    struct Leaf {
        key: Key,
        depth: u32,
        log_odds: f32,
    }

    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    struct ChangedKey {
        key: Key,
        /// True when the node was created by the change (it was unknown).
        created: bool,
    }

    /// A leaf value written by an update.
    #[derive(Debug, Clone, Copy, PartialEq)]
    struct KeyValue {
        key: Key,
        log_odds: f32,
    }

    /// Counters of one [`OcTree::integrate_frame`] call.
    #[derive(Debug, Clone, Copy, Default, PartialEq)]
    struct FrameStats {
        ray_voxels: usize,
        free_updates: usize,
        occupied_updates: usize,
        /// Microseconds spent tracing rays (and de-duplicating keys).
        trace_us: f64,
        /// Microseconds spent updating the tree.
        update_us: f64,
        /// Rays the trace stepped at once: 4 (AVX2) or 1 (one by one); 0: no trace.
        trace_lanes: u32,
        /// Voxels the update wrote at once: 8 (AVX2, deferred updates) or 1; 0: no update.
        apply_lanes: u32,
    }

    unsafe extern "C++" {
        include!("octomap-sys/include/shim.h");

        type Tree;

        fn new_tree(resolution: f64) -> Result<UniquePtr<Tree>>;
        fn read_binary_file(path: &str) -> Result<UniquePtr<Tree>>;
        fn write_binary_file(self: &Tree, path: &str) -> Result<()>;
        fn leaf_digest(self: &Tree) -> u64;
        fn cpu_has_avx2() -> bool;

        fn getResolution(self: &Tree) -> f64;
        fn setProbHit(self: Pin<&mut Tree>, p: f64);
        fn setProbMiss(self: Pin<&mut Tree>, p: f64);
        fn setClampingThresMin(self: Pin<&mut Tree>, p: f64);
        fn setClampingThresMax(self: Pin<&mut Tree>, p: f64);
        fn setOccupancyThres(self: Pin<&mut Tree>, p: f64);
        fn getProbHit(self: &Tree) -> f64;
        fn getProbMiss(self: &Tree) -> f64;
        fn getClampingThresMin(self: &Tree) -> f64;
        fn getClampingThresMax(self: &Tree) -> f64;
        fn getOccupancyThres(self: &Tree) -> f64;
        fn getProbHitLog(self: &Tree) -> f32;
        fn getProbMissLog(self: &Tree) -> f32;

        fn insert_point_cloud(
            self: Pin<&mut Tree>,
            xyz: &[f32],
            ox: f32,
            oy: f32,
            oz: f32,
            max_range: f64,
            lazy_eval: bool,
            discretize: bool,
        ) -> Result<()>;
        fn integrate_frame(
            self: Pin<&mut Tree>,
            hits: &[f32],
            free_ends: &[f32],
            ox: f32,
            oy: f32,
            oz: f32,
            max_range: f64,
            lazy_eval: bool,
            discretize: bool,
            track: bool,
        ) -> Result<FrameStats>;
        fn frame_changes(self: &Tree) -> &[KeyValue];

        type Tracer;
        type UpdateBatch;
        fn new_tracer(resolution: f64) -> Result<UniquePtr<Tracer>>;
        #[allow(clippy::too_many_arguments)]
        fn trace(
            self: Pin<&mut Tracer>,
            hits: &[f32],
            free_ends: &[f32],
            ox: f32,
            oy: f32,
            oz: f32,
            max_range: f64,
            discretize: bool,
            hit: f32,
            miss: f32,
        ) -> Result<FrameStats>;
        fn take_batch(self: Pin<&mut Tracer>) -> UniquePtr<UpdateBatch>;
        fn recycle(self: Pin<&mut Tracer>, batch: UniquePtr<UpdateBatch>);
        fn set_simd(self: Pin<&mut Tracer>, on: bool);
        fn set_threads(self: Pin<&mut Tracer>, n: u32) -> Result<()>;
        fn apply_batch(
            self: Pin<&mut Tree>,
            batch: Pin<&mut UpdateBatch>,
            lazy_eval: bool,
            track: bool,
        ) -> Result<FrameStats>;
        fn set_node_value_key(self: Pin<&mut Tree>, x: u16, y: u16, z: u16, log_odds: f32) -> Result<()>;
        fn apply_batch_deferred(self: Pin<&mut Tree>, batch: Pin<&mut UpdateBatch>, track: bool) -> Result<FrameStats>;
        fn flush_pending(self: &Tree);
        fn set_apply_simd(self: Pin<&mut Tree>, on: bool);
        fn drop_store(self: Pin<&mut Tree>);
        fn pending_cells(self: &Tree) -> usize;

        fn search_key(self: &Tree, x: u16, y: u16, z: u16, depth: u32) -> Result<NodeInfo>;
        fn search_coord(self: &Tree, x: f64, y: f64, z: f64) -> Result<NodeInfo>;
        fn coord_to_key_checked(self: &Tree, x: f64, y: f64, z: f64) -> Result<Key>;
        fn key_to_coord_xyz(self: &Tree, x: u16, y: u16, z: u16, cx: &mut f64, cy: &mut f64, cz: &mut f64);
        fn cast_ray_to(
            self: &Tree,
            ox: f64,
            oy: f64,
            oz: f64,
            dx: f64,
            dy: f64,
            dz: f64,
            ignore_unknown: bool,
            max_range: f64,
        ) -> Result<RayHit>;
        fn compute_ray_keys_into(
            self: &Tree,
            ox: f64,
            oy: f64,
            oz: f64,
            ex: f64,
            ey: f64,
            ez: f64,
            out: &mut Vec<Key>,
        ) -> Result<bool>;
        fn leaves_in_bbx(
            self: &Tree,
            minx: f64,
            miny: f64,
            minz: f64,
            maxx: f64,
            maxy: f64,
            maxz: f64,
            out: &mut Vec<Leaf>,
        );
        fn set_bbx(self: Pin<&mut Tree>, minx: f64, miny: f64, minz: f64, maxx: f64, maxy: f64, maxz: f64);
        fn useBBXLimit(self: Pin<&mut Tree>, enable: bool);
        fn bbxSet(self: &Tree) -> bool;
        fn enableChangeDetection(self: Pin<&mut Tree>, enable: bool);
        fn isChangeDetectionEnabled(self: &Tree) -> bool;
        fn resetChangeDetection(self: Pin<&mut Tree>);
        fn numChangesDetected(self: &Tree) -> usize;
        fn changed_keys_into(self: &Tree, out: &mut Vec<ChangedKey>);
        fn update_inner(self: Pin<&mut Tree>);
        fn prune(self: Pin<&mut Tree>);
        fn memoryUsage(self: &Tree) -> usize;
        fn size(self: &Tree) -> usize;
        fn num_leaves(self: &Tree) -> usize;
    }
}

pub use ffi::{ChangedKey, FrameStats, Key, KeyValue, Leaf, NodeInfo, RayHit};

// SAFETY: a tree, a tracer and a batch own their memory and have no thread
// affinity; each is used from one thread at a time (`&mut` for changes).
unsafe impl Send for ffi::Tree {}
unsafe impl Send for ffi::Tracer {}
unsafe impl Send for ffi::UpdateBatch {}

/// Traces frames into voxel updates without a tree (see [`OcTree::apply_batch`]),
/// so that tracing the next frame can run beside updating the tree.
pub struct Tracer {
    inner: cxx::UniquePtr<ffi::Tracer>,
}

/// A traced frame: its distinct voxel updates in octree order.
pub struct UpdateBatch {
    inner: cxx::UniquePtr<ffi::UpdateBatch>,
}

impl Tracer {
    pub fn new(resolution: f64) -> Result<Self> {
        Ok(Self { inner: ffi::new_tracer(resolution)? })
    }

    /// The updates [`OcTree::integrate_frame`] would make for this frame, with
    /// the hit and miss log-odds of `tree` ([`OcTree::hit_miss_log_odds`]).
    pub fn trace(
        &mut self,
        hits: &[f32],
        free_ends: &[f32],
        origin: [f32; 3],
        max_range: f64,
        discretize: bool,
        hit_miss: (f32, f32),
    ) -> Result<(FrameStats, UpdateBatch)> {
        finite3("sensor origin", origin.map(f64::from))?;
        let st = self
            .inner
            .pin_mut()
            .trace(hits, free_ends, origin[0], origin[1], origin[2], max_range, discretize, hit_miss.0, hit_miss.1)?;
        Ok((st, UpdateBatch { inner: self.inner.pin_mut().take_batch() }))
    }

    /// Steps four rays at once where the CPU has AVX2 (the default; the same
    /// keys), or one by one (`false`: the reference the tests compare with).
    pub fn set_simd(&mut self, on: bool) {
        self.inner.pin_mut().set_simd(on);
    }

    /// Steps a frame's rays on `n` threads (1, the default: the caller's
    /// alone; the others are started here and wait between frames). Each
    /// steps a share into a grid of its own and the grids are united: the same
    /// voxels, so the same batch, for every `n`. Worth it only where cores
    /// are idle: one episode on a machine, not one per core.
    pub fn set_threads(&mut self, n: usize) -> Result<()> {
        let n = u32::try_from(n)
            .map_err(|_| Error::InvalidInput { what: "trace threads", msg: format!("{n} is too many") })?;
        Ok(self.inner.pin_mut().set_threads(n)?)
    }

    /// Gives an applied batch's buffer back, so the next frames allocate nothing.
    pub fn recycle(&mut self, batch: UpdateBatch) {
        self.inner.pin_mut().recycle(batch.inner);
    }
}

/// The map kernels this CPU runs: `"avx2"` (the tracer steps four rays at
/// once, deferred updates write eight voxels at once) or `"scalar"` (no AVX2:
/// one at a time). Both give the same maps, bit for bit.
pub fn simd_kernel() -> &'static str {
    if ffi::cpu_has_avx2() {
        "avx2"
    } else {
        "scalar"
    }
}

/// `fsync` of a written file: its bytes are on disk before it is renamed into place.
fn sync_file(path: &Path) -> std::io::Result<()> {
    std::fs::File::open(path)?.sync_all()
}

/// `fsync` of the folder holding `path`: its new name survives a power loss.
fn sync_parent(path: &Path) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    std::fs::File::open(dir)?.sync_all()
}

/// Finest depth of an OctoMap tree.
pub const TREE_DEPTH: u32 = 16;

/// What went wrong in a call into OctoMap.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("OctoMap: {0}")]
    Octomap(String),
    #[error("{what}: {msg}")]
    InvalidInput { what: &'static str, msg: String },
    #[error("path {0} is not valid UTF-8")]
    Path(String),
}

impl From<cxx::Exception> for Error {
    fn from(e: cxx::Exception) -> Self {
        Error::Octomap(e.what().to_string())
    }
}

pub type Result<T> = std::result::Result<T, Error>;

/// Sensor model of the tree: hit and miss probabilities, clamping bounds and
/// the occupancy threshold. Defaults are OctoMap's own.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorModel {
    pub prob_hit: f64,
    pub prob_miss: f64,
    pub clamping_min: f64,
    pub clamping_max: f64,
    pub occupancy_threshold: f64,
}

impl Default for SensorModel {
    fn default() -> Self {
        Self { prob_hit: 0.7, prob_miss: 0.4, clamping_min: 0.1192, clamping_max: 0.971, occupancy_threshold: 0.5 }
    }
}

impl SensorModel {
    fn validate(&self) -> Result<()> {
        let in_unit = |v: f64| v.is_finite() && v > 0.0 && v < 1.0;
        let bad = |what: &'static str, v: f64, expected: &str| {
            Err(Error::InvalidInput { what, msg: format!("{v} is invalid, expected {expected}") })
        };
        if !in_unit(self.prob_hit) || self.prob_hit <= 0.5 {
            return bad("prob_hit", self.prob_hit, "a probability in (0.5, 1)");
        }
        if !in_unit(self.prob_miss) || self.prob_miss >= 0.5 {
            return bad("prob_miss", self.prob_miss, "a probability in (0, 0.5)");
        }
        if !in_unit(self.clamping_min) || !in_unit(self.clamping_max) || self.clamping_min >= self.clamping_max {
            return bad("clamping_min", self.clamping_min, "0 < clamping_min < clamping_max < 1");
        }
        if !in_unit(self.occupancy_threshold) {
            return bad("occupancy_threshold", self.occupancy_threshold, "a probability in (0, 1)");
        }
        Ok(())
    }
}

/// An OctoMap occupancy tree (`octomap::OcTree`) owned from Rust.
pub struct OcTree {
    inner: cxx::UniquePtr<ffi::Tree>,
}

fn finite3(what: &'static str, p: [f64; 3]) -> Result<()> {
    if p.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::InvalidInput { what, msg: format!("{p:?} is not finite") })
    }
}

fn path_str(path: &Path) -> Result<&str> {
    path.to_str().ok_or_else(|| Error::Path(path.display().to_string()))
}

impl OcTree {
    /// An empty tree of voxel edge `resolution` metres (> 0).
    pub fn new(resolution: f64) -> Result<Self> {
        let inner = ffi::new_tree(resolution)?;
        Ok(Self { inner })
    }

    /// Reads an OctoMap binary file (`.bt`).
    pub fn read_binary(path: &Path) -> Result<Self> {
        let inner = ffi::read_binary_file(path_str(path)?)?;
        Ok(Self { inner })
    }

    /// Writes the tree as an OctoMap binary file (`.bt`, opens in octovis),
    /// atomically and durably: through a temporary file beside it, synced to
    /// disk and renamed when complete, so a full disk, a kill or a power loss
    /// never leaves a half-written map. OctoMap's `writeBinary` converts the
    /// tree to maximum likelihood and prunes it; here a copy is converted,
    /// and the tree itself is left as it was (the same bytes either way).
    pub fn write_binary(&self, path: &Path) -> Result<()> {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        // per process and per call: two maps written to one path at once never share a file
        static N: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let tmp = path.with_file_name(format!(".{name}.{}.{n}.tmp", std::process::id()));
        let written = path_str(&tmp)
            .and_then(|p| Ok(self.tree().write_binary_file(p)?))
            .and_then(|()| sync_file(&tmp).map_err(|e| Error::Octomap(format!("writing {}: {e}", path.display()))));
        if let Err(e) = written {
            let _ = std::fs::remove_file(&tmp);
            return Err(match e {
                Error::Octomap(m) => Error::Octomap(m.replace(&tmp.display().to_string(), &path.display().to_string())),
                e => e,
            });
        }
        std::fs::rename(&tmp, path).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            Error::Octomap(format!("writing {}: {e}", path.display()))
        })?;
        sync_parent(path).map_err(|e| Error::Octomap(format!("writing {}: {e}", path.display())))
    }

    /// A digest of every leaf (key, depth and log-odds bits, in the tree's
    /// order; FNV-1a, 64 bits) as 16 hex digits: equal for two trees of the
    /// same values, where a `.bt` file, which keeps maximum-likelihood states
    /// only, cannot tell trees apart whose free-space log-odds differ.
    pub fn log_odds_digest(&self) -> String {
        format!("{:016x}", self.tree().leaf_digest())
    }

    /// The tree to change: with every deferred update in it, and the store
    /// of deferred updates dropped (the change may not go through it).
    fn pin(&mut self) -> Pin<&mut ffi::Tree> {
        // The UniquePtr is never null: every constructor above checks it.
        self.inner.pin_mut().drop_store();
        self.inner.pin_mut()
    }

    /// The tree to read: with every deferred update in it.
    fn tree(&self) -> &ffi::Tree {
        self.inner.flush_pending();
        &self.inner
    }

    /// The tree's settings and key arithmetic, which deferred updates do not change.
    fn settings(&self) -> &ffi::Tree {
        &self.inner
    }

    pub fn resolution(&self) -> f64 {
        self.settings().getResolution()
    }

    pub fn set_sensor_model(&mut self, m: &SensorModel) -> Result<()> {
        m.validate()?;
        let mut t = self.pin();
        t.as_mut().setProbHit(m.prob_hit);
        t.as_mut().setProbMiss(m.prob_miss);
        t.as_mut().setClampingThresMin(m.clamping_min);
        t.as_mut().setClampingThresMax(m.clamping_max);
        t.as_mut().setOccupancyThres(m.occupancy_threshold);
        Ok(())
    }

    pub fn sensor_model(&self) -> SensorModel {
        let t = self.settings();
        SensorModel {
            prob_hit: t.getProbHit(),
            prob_miss: t.getProbMiss(),
            clamping_min: t.getClampingThresMin(),
            clamping_max: t.getClampingThresMax(),
            occupancy_threshold: t.getOccupancyThres(),
        }
    }

    /// OctoMap's `insertPointCloud`: `xyz` holds x, y, z triples in the world
    /// frame; points beyond `max_range` (< 0: no limit) only clear space. An
    /// error, before any update, when a point is not finite, when a ray could
    /// cross more keys than OctoMap's `KeyRay` holds (100 000: use a max
    /// range), or when a ray's ends lie in different voxels but its length is
    /// 0 in float (OctoMap's DDA would never end).
    pub fn insert_point_cloud(
        &mut self,
        xyz: &[f32],
        origin: [f32; 3],
        max_range: f64,
        lazy_eval: bool,
        discretize: bool,
    ) -> Result<()> {
        finite3("sensor origin", origin.map(f64::from))?;
        self.pin().insert_point_cloud(xyz, origin[0], origin[1], origin[2], max_range, lazy_eval, discretize)?;
        Ok(())
    }

    /// Integrates one sensor frame with exactly the updates that
    /// `insertPointCloud(hits)` makes (each distinct key once, occupied wins over
    /// free), plus rays to `free_ends` that only clear space (no-return pixels,
    /// floor returns). Several times faster than `insertPointCloud`: dense
    /// de-duplication instead of hash sets, and updates in octree order.
    ///
    /// With `discretize`, the updates of `insertPointCloud(.., discretize =
    /// true)`: every point is discretized first (far returns included), then
    /// one ray per distinct end voxel is cast to its centre, clipped to max
    /// range when the centre lies beyond it; free-only ends go the same way.
    ///
    /// A ray whose ends lie in different voxels but whose length is 0 in
    /// float (OctoMap's DDA would step forever) is an error; so is a
    /// bounding-box limit ([`OcTree::set_bbx_limit`]), which only
    /// [`OcTree::insert_point_cloud`] implements.
    pub fn integrate_frame(
        &mut self,
        hits: &[f32],
        free_ends: &[f32],
        origin: [f32; 3],
        max_range: f64,
        lazy_eval: bool,
        discretize: bool,
    ) -> Result<FrameStats> {
        self.integrate(hits, free_ends, origin, max_range, lazy_eval, discretize, false)
    }

    /// [`OcTree::integrate_frame`] that also records every leaf it wrote and
    /// its new log-odds (clamped or early-aborted keys are not written): what a
    /// mirror of the map needs to stay in step. Read them with [`OcTree::frame_changes`].
    pub fn integrate_frame_tracked(
        &mut self,
        hits: &[f32],
        free_ends: &[f32],
        origin: [f32; 3],
        max_range: f64,
        lazy_eval: bool,
        discretize: bool,
    ) -> Result<FrameStats> {
        self.integrate(hits, free_ends, origin, max_range, lazy_eval, discretize, true)
    }

    #[allow(clippy::too_many_arguments)]
    fn integrate(
        &mut self,
        hits: &[f32],
        free_ends: &[f32],
        origin: [f32; 3],
        max_range: f64,
        lazy_eval: bool,
        discretize: bool,
        track: bool,
    ) -> Result<FrameStats> {
        finite3("sensor origin", origin.map(f64::from))?;
        Ok(self.pin().integrate_frame(
            hits, free_ends, origin[0], origin[1], origin[2], max_range, lazy_eval, discretize, track,
        )?)
    }

    /// The leaves written by the last [`OcTree::integrate_frame_tracked`]
    /// (or tracked batch).
    pub fn frame_changes(&self) -> &[KeyValue] {
        self.settings().frame_changes()
    }

    /// The tree's hit and miss log-odds, as its updates use them.
    pub fn hit_miss_log_odds(&self) -> (f32, f32) {
        (self.settings().getProbHitLog(), self.settings().getProbMissLog())
    }

    /// Applies a traced frame: the same tree as [`OcTree::integrate_frame`] of
    /// that frame. With `track`, the written leaves are in [`OcTree::frame_changes`].
    pub fn apply_batch(&mut self, batch: &mut UpdateBatch, track: bool) -> Result<FrameStats> {
        Ok(self.pin().apply_batch(batch.inner.pin_mut(), false, track)?)
    }

    /// [`OcTree::apply_batch`] with the tree itself deferred: the frame's
    /// voxels get their new log-odds (OctoMap's clamped f32 addition, its
    /// early abort) in a store of the finest voxels, and the tree receives
    /// them all at once when it is next read or changed (any other method).
    /// The tree it then holds is the one frame-by-frame updates give (the
    /// log-odds of a voxel depend on its own updates alone, inner nodes and
    /// pruning on the leaves alone): the bridge tests compare them. With
    /// change detection on, it is [`OcTree::apply_batch`]; a bounding-box
    /// limit is an error (neither implements OctoMap's box).
    pub fn apply_batch_deferred(&mut self, batch: &mut UpdateBatch, track: bool) -> Result<FrameStats> {
        Ok(self.inner.pin_mut().apply_batch_deferred(batch.inner.pin_mut(), track)?)
    }

    /// Off: [`OcTree::apply_batch_deferred`] updates its voxels one by one,
    /// the reference for the eight-at-a-time (AVX2) path it takes where the
    /// CPU has AVX2. Both give the same values, bit for bit.
    pub fn set_apply_simd(&mut self, on: bool) {
        self.inner.pin_mut().set_apply_simd(on);
    }

    /// Writes the deferred values into the tree now (every read does it first).
    pub fn catch_up(&self) {
        self.tree();
    }

    /// Voxels whose deferred values the tree has not received yet.
    pub fn pending_voxels(&self) -> usize {
        self.settings().pending_cells()
    }

    /// OctoMap's `setNodeValue` (log-odds, clamped to the thresholds).
    pub fn set_node_value(&mut self, key: Key, log_odds: f32) -> Result<()> {
        self.pin().set_node_value_key(key.x, key.y, key.z, log_odds)?;
        Ok(())
    }

    /// The node at `key` searched down to `depth` (0 = finest).
    pub fn search_key(&self, key: Key, depth: u32) -> Result<NodeInfo> {
        Ok(self.tree().search_key(key.x, key.y, key.z, depth)?)
    }

    /// The node containing a point; unknown (not `known`) outside the tree's range.
    pub fn search(&self, p: [f64; 3]) -> Result<NodeInfo> {
        Ok(self.tree().search_coord(p[0], p[1], p[2])?)
    }

    pub fn coord_to_key(&self, p: [f64; 3]) -> Result<Key> {
        Ok(self.settings().coord_to_key_checked(p[0], p[1], p[2])?)
    }

    /// Centre of the voxel of `key`.
    pub fn key_to_coord(&self, key: Key) -> [f64; 3] {
        let (mut x, mut y, mut z) = (0.0, 0.0, 0.0);
        self.settings().key_to_coord_xyz(key.x, key.y, key.z, &mut x, &mut y, &mut z);
        [x, y, z]
    }

    /// OctoMap's `castRay`: `hit` only on an occupied voxel (end = its centre).
    pub fn cast_ray(&self, origin: [f64; 3], dir: [f64; 3], ignore_unknown: bool, max_range: f64) -> Result<RayHit> {
        Ok(self.tree().cast_ray_to(
            origin[0],
            origin[1],
            origin[2],
            dir[0],
            dir[1],
            dir[2],
            ignore_unknown,
            max_range,
        )?)
    }

    /// OctoMap's `computeRayKeys` on the points rounded to float, as it
    /// takes them: the keys from `origin` to `end`, end voxel excluded. False
    /// when either point is outside the tree's range; an error for a ray that
    /// could cross more keys than OctoMap's `KeyRay` holds (100 000), and for
    /// ends in different voxels whose distance is 0 in float.
    pub fn compute_ray_keys(&self, origin: [f64; 3], end: [f64; 3], out: &mut Vec<Key>) -> Result<bool> {
        finite3("ray origin", origin)?;
        finite3("ray end", end)?;
        Ok(self.settings().compute_ray_keys_into(origin[0], origin[1], origin[2], end[0], end[1], end[2], out)?)
    }

    /// Every leaf that `begin_leafs_bbx` yields for the box (coarse leaves may
    /// straddle its edge: clip them by key and size).
    pub fn leaves_in_box(&self, min: [f64; 3], max: [f64; 3], out: &mut Vec<Leaf>) -> Result<()> {
        finite3("box min", min)?;
        finite3("box max", max)?;
        self.tree().leaves_in_bbx(min[0], min[1], min[2], max[0], max[1], max[2], out);
        Ok(())
    }

    /// Bounding box for OctoMap's `useBBXLimit` (which drops the updates of
    /// keys outside it). Only [`OcTree::insert_point_cloud`] honours it: the
    /// frame paths ([`OcTree::integrate_frame`], [`OcTree::apply_batch`],
    /// [`OcTree::apply_batch_deferred`]) refuse to run while it is set.
    pub fn set_bbx_limit(&mut self, limit: Option<([f64; 3], [f64; 3])>) -> Result<()> {
        match limit {
            Some((lo, hi)) => {
                finite3("bbx min", lo)?;
                finite3("bbx max", hi)?;
                self.pin().set_bbx(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
                self.pin().useBBXLimit(true);
            }
            None => self.pin().useBBXLimit(false),
        }
        Ok(())
    }

    pub fn bbx_limited(&self) -> bool {
        self.settings().bbxSet()
    }

    /// Turns on OctoMap's change detection (new nodes and occupancy flips).
    pub fn enable_change_detection(&mut self, enable: bool) {
        self.pin().enableChangeDetection(enable);
    }

    pub fn change_detection_enabled(&self) -> bool {
        self.settings().isChangeDetectionEnabled()
    }

    pub fn reset_change_detection(&mut self) {
        self.pin().resetChangeDetection();
    }

    pub fn changed_keys(&self, out: &mut Vec<ChangedKey>) {
        self.tree().changed_keys_into(out);
    }

    pub fn num_changes(&self) -> usize {
        self.tree().numChangesDetected()
    }

    /// Recomputes inner nodes after lazy updates.
    pub fn update_inner_occupancy(&mut self) {
        self.pin().update_inner();
    }

    pub fn prune(&mut self) {
        self.pin().prune();
    }

    /// Bytes as OctoMap reports them (about half the real heap).
    pub fn memory_usage(&self) -> usize {
        self.tree().memoryUsage()
    }

    pub fn num_nodes(&self) -> usize {
        self.tree().size()
    }

    pub fn num_leaves(&self) -> usize {
        self.tree().num_leaves()
    }
}

impl std::fmt::Debug for OcTree {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OcTree").field("resolution", &self.resolution()).field("nodes", &self.num_nodes()).finish()
    }
}

/// Log-odds of a probability.
pub fn logodds(p: f64) -> f64 {
    (p / (1.0 - p)).ln()
}

/// Probability of a log-odds value.
pub fn probability(l: f64) -> f64 {
    1.0 - 1.0 / (1.0 + l.exp())
}
