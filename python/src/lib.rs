//! focusnbv's Python bindings: the Rust episode ([`StepwiseEpisode`]) as the
//! `focusnbv._focusnbv.Episode` class, arrays as numpy arrays, a Python focus
//! policy as a [`FocusPolicy`]. Only conversions live here: every check and
//! computation is the library's. The GIL is released while the robot moves
//! and the map integrates; Ctrl-C is polled (about every 50 ms) through the
//! episode's progress calls and stops it like the CLI's first Ctrl-C.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use nalgebra::{Point3, Vector3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use focusnbv::episode::config::Profile;
use focusnbv::episode::methods::{FocusMethod, FocusPolicy, FocusQuery, FocusSource, Planning};
use focusnbv::episode::stepwise::{self, BoxGrid};
use focusnbv::episode::{self as ep, EpisodeOptions, LoadedConfig, Method, NbvPick, Progress, StepwiseEpisode};
use focusnbv::error::Error;
use focusnbv::geometry::{look_rotation, unit, CameraPose};
use focusnbv::robot::RobotSpec;

type Arr1<'py, T> = Bound<'py, PyArray1<T>>;
type Arr2<'py, T> = Bound<'py, PyArray2<T>>;

/// A library error as the Python exception of its kind, with the same message.
fn py_err(e: Error) -> PyErr {
    let msg = e.to_string();
    match e {
        Error::Input(_) | Error::InputFile { .. } => PyValueError::new_err(msg),
        Error::Io { .. } => PyOSError::new_err(msg),
        _ => PyRuntimeError::new_err(msg),
    }
}

/// Runs `f` on this thread with the GIL released. `f` touches only the
/// episode (no Python object); what makes it `!Send` (MuJoCo's pointers, the
/// strategy) never leaves this thread, which `detach` does not change.
fn without_gil<T, F: FnOnce() -> T>(py: Python<'_>, f: F) -> T {
    struct OnThisThread<F>(F);
    // SAFETY: detach runs the closure on the calling thread, before it returns.
    unsafe impl<F> Send for OnThisThread<F> {}
    impl<F> OnThisThread<F> {
        fn into_inner(self) -> F {
            self.0
        }
    }
    struct Out<T>(T);
    // SAFETY: as above: the value is made and taken on this thread.
    unsafe impl<T> Send for Out<T> {}
    impl<T> Out<T> {
        fn into_inner(self) -> T {
            self.0
        }
    }
    let f = OnThisThread(f);
    py.detach(move || Out(f.into_inner()())).into_inner()
}

/// The Python exception that ended a step (a policy's, Ctrl-C's), shared with
/// the callbacks that catch it.
#[derive(Default, Clone)]
struct Raised(Arc<Mutex<Option<PyErr>>>);

impl Raised {
    fn set(&self, e: PyErr) {
        if let Ok(mut slot) = self.0.lock() {
            slot.get_or_insert(e);
        }
    }

    fn take(&self) -> Option<PyErr> {
        self.0.lock().ok().and_then(|mut s| s.take())
    }
}

/// Polls Python's signal handlers (Ctrl-C) from the episode's progress
/// calls; a raised signal stops the episode and is kept to be re-raised.
struct Signals {
    stop: Arc<AtomicBool>,
    raised: Raised,
    last: Instant,
}

impl Signals {
    fn new(stop: Arc<AtomicBool>, raised: Raised) -> Self {
        Self { stop, raised, last: Instant::now() }
    }

    fn poll(&mut self) {
        if self.last.elapsed() < Duration::from_millis(50) {
            return;
        }
        self.last = Instant::now();
        if let Err(e) = Python::attach(|py| py.check_signals()) {
            self.raised.set(e);
            self.stop.store(true, Ordering::Relaxed);
        }
    }
}

impl Progress for Signals {
    fn ground_truth(&mut self, _done: usize, _total: usize) {
        self.poll();
    }
    fn step(&mut self, _done: usize, _coverage: f64, _sim_time_s: f64) {
        self.poll();
    }
    fn tick(&mut self, _sim_time_s: f64) {
        self.poll();
    }
}

fn grid_to_numpy<'py, T: numpy::Element + Copy>(py: Python<'py>, g: BoxGrid<T>) -> PyResult<Bound<'py, PyAny>> {
    let [nx, ny, nz] = g.dims;
    Ok(g.cells.into_pyarray(py).reshape([nz, ny, nx])?.into_any())
}

fn point3(name: &str, v: &Bound<'_, PyAny>) -> PyResult<[f64; 3]> {
    let xs: Vec<f64> = v.extract().map_err(|_| {
        PyTypeError::new_err(format!("{name}: expected a sequence of 3 floats (x, y, z), got {}", describe(v)))
    })?;
    <[f64; 3]>::try_from(xs.as_slice())
        .map_err(|_| PyValueError::new_err(format!("{name}: expected 3 floats (x, y, z), got {}", xs.len())))
}

fn describe(v: &Bound<'_, PyAny>) -> String {
    v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "an object".into())
}

/// A TOML value for `--set` from a Python value.
fn toml_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    // Python's and numpy's bools, then integers (numpy's too: __index__), then floats
    if matches!(describe(v).as_str(), "bool" | "bool_") {
        if let Ok(b) = v.extract::<bool>() {
            return Ok(b.to_string());
        }
    }
    if v.cast::<pyo3::types::PyFloat>().is_err() && v.hasattr("__index__")? {
        if let Ok(i) = v.extract::<i64>() {
            return Ok(i.to_string());
        }
    }
    if let Ok(f) = v.extract::<f64>() {
        return Ok(if f.is_nan() {
            "nan".into()
        } else if f.is_infinite() {
            if f > 0.0 {
                "inf".into()
            } else {
                "-inf".into()
            }
        } else {
            format!("{f:?}")
        });
    }
    if let Ok(s) = v.extract::<String>() {
        return Ok(serde_json::Value::String(s).to_string());
    }
    if let Ok(l) = v.cast::<PyList>() {
        let items: PyResult<Vec<String>> = l.iter().map(|x| toml_value(key, &x)).collect();
        return Ok(format!("[{}]", items?.join(", ")));
    }
    Err(PyTypeError::new_err(format!("sets['{key}']: expected a bool, int, float, str or list, got {}", describe(v))))
}

/// A Python callable as the focus method's focus point.
struct PyFocus {
    callable: Py<PyAny>,
    raised: Raised,
}

impl FocusPolicy for PyFocus {
    fn focus_point(&mut self, ctx: &mut Planning, q: &FocusQuery) -> focusnbv::error::Result<Point3<f64>> {
        let (log_odds, occupancy) = {
            let m = ctx.map.map()?;
            (stepwise::log_odds_grid(&m, ctx.bounds), stepwise::occupancy_grid(&m, ctx.bounds))
        };
        let out = Python::attach(|py| -> PyResult<[f64; 3]> {
            let state = FocusState {
                camera: q.camera.coords.into(),
                nbv: q.nbv,
                view_position: q.view.position.coords.into(),
                view_direction: q.view.optical_axis().into(),
                time_s: ctx.time_s,
                origin: occupancy.origin,
                resolution: occupancy.resolution,
                occupancy: grid_to_numpy(py, occupancy)?.unbind(),
                log_odds: grid_to_numpy(py, log_odds)?.unbind(),
            };
            let p = self.callable.bind(py).call1((state,))?;
            point3("the focus policy's return value", &p)
        });
        match out {
            Ok(p) => Ok(Point3::from(p)),
            Err(e) => {
                let msg = e.to_string();
                self.raised.set(e);
                Err(Error::Runtime(format!("the focus policy raised {msg}")))
            }
        }
    }
}

/// What a focus policy is called with: the camera, the segment's view and
/// the map (copies, valid after the call).
#[pyclass(module = "focusnbv._focusnbv", frozen, get_all)]
struct FocusState {
    /// The camera's position (x, y, z), m.
    camera: [f64; 3],
    /// The segment's NBV number (1-based).
    nbv: usize,
    /// Where the segment goes: the view's position (m)...
    view_position: [f64; 3],
    /// ... and its optical axis (unit).
    view_direction: [f64; 3],
    /// Simulated time (s).
    time_s: f64,
    /// Centre of the grids' first cell (m).
    origin: [f64; 3],
    /// Edge of a cell (m).
    resolution: f64,
    /// The metrics box, shape (nz, ny, nx), int8: -1 unknown, 0 free, 1 occupied.
    occupancy: Py<PyAny>,
    /// The same cells' log-odds, float32 (NaN: unknown).
    log_odds: Py<PyAny>,
}

#[pymethods]
impl FocusState {
    fn __repr__(&self) -> String {
        format!("FocusState(nbv={}, camera={:?}, time_s={:.2})", self.nbv, self.camera, self.time_s)
    }
}

/// One episode of focusnbv, driven step by step from Python: the CLI's set-up,
/// sensing, map, NBV gains, methods and records (the same Rust code).
#[pyclass(module = "focusnbv._focusnbv", subclass, unsendable)]
struct Episode {
    /// Dropped only in the process that made it (see `Drop`).
    inner: std::mem::ManuallyDrop<StepwiseEpisode>,
    stop: Arc<AtomicBool>,
    raised: Raised,
    /// The process that made it: a forked child has its memory but not its
    /// threads (the map's, Mesa's), with which nothing can be done.
    pid: u32,
}

impl Drop for Episode {
    fn drop(&mut self) {
        if self.pid == std::process::id() {
            // SAFETY: dropped once, here, and never used after.
            unsafe { std::mem::ManuallyDrop::drop(&mut self.inner) };
        }
        // in a forked child the episode is leaked: dropping it would join
        // threads that do not exist there (an abort)
    }
}

impl Episode {
    /// An error in a forked child (the episode belongs to its parent).
    fn alive(&self) -> PyResult<()> {
        if self.pid == std::process::id() {
            Ok(())
        } else {
            Err(PyRuntimeError::new_err(format!(
                "this Episode was made in process {} and this process ({}) is a fork of it: an episode cannot \
                 cross a fork (its threads and renderer stay in the parent); make a new one here, in a process \
                 started with the 'spawn' or 'forkserver' context",
                self.pid,
                std::process::id()
            )))
        }
    }
}

fn method_of(method: &Bound<'_, PyAny>, raised: &Raised) -> PyResult<Method> {
    if let Ok(name) = method.extract::<String>() {
        return Method::parse(&name).map_err(py_err);
    }
    if !method.is_callable() {
        return Err(PyTypeError::new_err(format!(
            "method: expected a method's name ({}) or a focus policy (a callable taking a FocusState), got {}",
            Method::NAMES.join(", "),
            describe(method)
        )));
    }
    let module: String = method.getattr("__module__").and_then(|m| m.extract()).unwrap_or_else(|_| "?".into());
    let qualname: String = method.getattr("__qualname__").and_then(|m| m.extract()).unwrap_or_else(|_| "policy".into());
    let name = format!("python:{module}:{qualname}");
    let callable = method.clone().unbind();
    let raised = raised.clone();
    Method::custom(name, move || {
        let callable = Python::attach(|py| callable.clone_ref(py));
        Box::new(FocusMethod::new(FocusSource::Policy(Box::new(PyFocus { callable, raised: raised.clone() })), true))
    })
    .map_err(py_err)
}

#[pymethods]
impl Episode {
    /// Sets an episode up as `focusnbv episode` does and senses its initial view.
    ///
    /// robot: a built-in's name (wheeled, b1_z1, spot_arm, tiago) or a
    /// description file (.toml). object: a built-in name, CATEGORY/N or a mesh
    /// path. method: focus, no_path, sampling, only_focus, only_visibility, or
    /// a focus policy (a callable taking a FocusState and returning a point;
    /// the focus method with its point). scene: free, cluttered, cluttered:N or
    /// a scene file. config: a settings TOML file; sets: {"map.resolution_m":
    /// 0.1, ...} (as --set); profile: paper or authors; nbvs, seed: as the CLI's.
    /// out: the output folder (result.json after every step, steps.csv,
    /// episode.mcap; map.bt when closed). video: a .gif or .mp4 time-lapse.
    /// threads: cores to use (default: all, at most 8). cache_dir: the ground
    /// truths' cache (default: the CLI's). method_name: what results call the
    /// method (default: its name, or python:MODULE:QUALNAME for a policy);
    /// set_args: ["KEY=VALUE", ...] as the CLI's --set takes them.
    #[new]
    #[pyo3(signature = (*, robot, object, method = None, scene = "free".to_string(), seed = None, nbvs = None,
                        config = None, sets = None, profile = "paper".to_string(), out, video = None,
                        threads = None, cache_dir = None, method_name = None, set_args = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        robot: String,
        object: String,
        method: Option<Bound<'_, PyAny>>,
        scene: String,
        seed: Option<u64>,
        nbvs: Option<usize>,
        config: Option<PathBuf>,
        sets: Option<Bound<'_, PyDict>>,
        profile: String,
        out: PathBuf,
        video: Option<PathBuf>,
        threads: Option<usize>,
        cache_dir: Option<PathBuf>,
        method_name: Option<String>,
        set_args: Option<Vec<String>>,
    ) -> PyResult<Self> {
        let raised = Raised::default();
        let method = match &method {
            None => Method::Focus,
            Some(m) => method_of(m, &raised)?,
        };
        // a Python method's own name (a planner's, a campaign's python:MODULE:NAME)
        let method = match method_name {
            None => method,
            Some(name) => {
                let inner = method.clone();
                Method::custom(name, move || inner.strategy()).map_err(py_err)?
            }
        };
        if threads == Some(0) || threads.is_some_and(|t| t > 64) {
            return Err(PyValueError::new_err(format!("threads: expected 1 to 64, got {}", threads.unwrap_or(0))));
        }
        let (spec, config) = load_config(&robot, config, sets, set_args.unwrap_or_default(), &profile, nbvs, seed)?;
        if FORKED_AFTER_RENDERING.load(Ordering::Relaxed) {
            return Err(PyRuntimeError::new_err(
                "this process was forked from one that had rendered a focusnbv episode, and the renderer \
                 (EGL, Mesa) does not survive a fork: start worker processes with the 'spawn' or 'forkserver' \
                 context (multiprocessing.get_context, AsyncVectorEnv(..., context=\"spawn\")), or make no \
                 Episode before forking",
            ));
        }
        RENDERED.store(true, Ordering::Relaxed);
        let opts = EpisodeOptions {
            robot: spec,
            object,
            method,
            scene,
            config,
            cache_dir: cache_dir.or_else(focusnbv::evaluation::ground_truth::default_cache_dir),
            out,
            video,
            threads: threads.unwrap_or_else(ep::default_threads),
        };
        let stop = Arc::new(AtomicBool::new(false));
        let mut signals = Signals::new(stop.clone(), raised.clone());
        let inner = without_gil(py, || StepwiseEpisode::start(&opts, &mut signals, &stop));
        // what Python raised (a Ctrl-C, even one polled at the very end of
        // step 0) comes first
        if let Some(e) = raised.take() {
            return Err(e);
        }
        match inner {
            Ok(inner) => Ok(Self { inner: std::mem::ManuallyDrop::new(inner), stop, raised, pid: std::process::id() }),
            Err(e) => Err(py_err(e)),
        }
    }

    /// Goes to the next NBV and returns its step's record (a dict, as in
    /// result.json's "steps"), or None when no view is left.
    ///
    /// view: a candidate's id (0..views), or None for the one of highest RSV
    /// gain (the paper's NBV, the CLI's choice). pose: instead of a view, a
    /// (position, direction) pair of the caller's own (the candidates stay).
    /// A motion stopped by Ctrl-C or a policy's exception ends the episode:
    /// the steps done stay readable and written (result.json incomplete).
    #[pyo3(signature = (view = None, *, pose = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        view: Option<Bound<'py, PyAny>>,
        pose: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.alive()?;
        let pick = match (&view, &pose) {
            (Some(_), Some(_)) => return Err(PyValueError::new_err("step: give a view or a pose, not both")),
            (None, None) => NbvPick::Best,
            (Some(v), None) => {
                let n = self.inner.views().len();
                let is_bool = v.cast::<pyo3::types::PyBool>().is_ok() || describe(v) == "bool";
                let int = match v.cast::<pyo3::types::PyInt>() {
                    Ok(i) if !is_bool => i.clone().into_any(),
                    // numpy's integers (their __index__), not its floats
                    _ if !is_bool && v.cast::<pyo3::types::PyFloat>().is_err() && v.hasattr("__index__")? => {
                        py.import("operator")?.call_method1("index", (v,))?
                    }
                    _ => {
                        return Err(PyTypeError::new_err(format!(
                            "view: expected an int (a candidate's id, 0..{n}) or None, got {}",
                            describe(v)
                        )))
                    }
                };
                let id = int
                    .extract::<i64>()
                    .ok()
                    .and_then(|i| usize::try_from(i).ok())
                    .ok_or_else(|| PyValueError::new_err(format!("view: expected an id in 0..{n}, got {int}")))?;
                NbvPick::View(id)
            }
            (None, Some(p)) => {
                let (pos, dir): (Bound<'py, PyAny>, Bound<'py, PyAny>) = p.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "pose: expected (position, direction), two sequences of 3 floats, got {}",
                        describe(p)
                    ))
                })?;
                let (pos, dir) = (point3("pose's position", &pos)?, point3("pose's direction", &dir)?);
                let d = unit(&Vector3::from(dir)).ok_or_else(|| {
                    PyValueError::new_err(format!("pose's direction: expected a finite non-zero vector, got {dir:?}"))
                })?;
                let up = if d.z.abs() > 0.999 { Vector3::x() } else { Vector3::z() };
                NbvPick::Pose(CameraPose { position: Point3::from(pos), rotation: look_rotation(&d, &up) })
            }
        };
        self.stop.store(false, Ordering::Relaxed);
        let mut signals = Signals::new(self.stop.clone(), self.raised.clone());
        let (inner, stop) = (&mut *self.inner, &*self.stop);
        let rec = without_gil(py, || inner.step(pick, &mut signals, stop));
        // a Ctrl-C polled after the motion's last check (its last frame, the
        // step's record) is raised once the step is recorded: the episode goes on
        if let Some(e) = self.raised.take() {
            return Err(e);
        }
        match rec {
            Ok(Some(r)) => Ok(Some(json_to_py(py, &r)?)),
            Ok(None) => Ok(None),
            Err(e) => Err(py_err(e)),
        }
    }

    /// The views not visited yet and their RSV gains on the map now: a dict of
    /// numpy arrays "id" (int64), "gain" (int64), "position" (n, 3) and
    /// "direction" (n, 3). The next step's choice reuses this evaluation.
    fn candidates<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.alive()?;
        let inner = &mut *self.inner;
        let c = without_gil(py, || inner.candidates()).map_err(py_err)?;
        let d = PyDict::new(py);
        d.set_item("id", c.iter().map(|c| c.id as i64).collect::<Vec<_>>().into_pyarray(py))?;
        d.set_item("gain", c.iter().map(|c| c.gain as i64).collect::<Vec<_>>().into_pyarray(py))?;
        let pos: Vec<f64> = c.iter().flat_map(|c| c.pose.position.coords.iter().copied().collect::<Vec<_>>()).collect();
        let dir: Vec<f64> = c.iter().flat_map(|c| c.pose.optical_axis().iter().copied().collect::<Vec<_>>()).collect();
        d.set_item("position", pos.into_pyarray(py).reshape([c.len(), 3])?)?;
        d.set_item("direction", dir.into_pyarray(py).reshape([c.len(), 3])?)?;
        Ok(d)
    }

    /// Every view of the view space, visited or not (row = id): positions (n, 3).
    fn view_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.alive()?;
        let v: Vec<f64> = self
            .inner
            .views()
            .iter()
            .flat_map(|v| v.pose.position.coords.iter().copied().collect::<Vec<_>>())
            .collect();
        v.into_pyarray(py).reshape([self.inner.views().len(), 3])
    }

    /// Every view's optical axis (n, 3), row = id.
    fn view_directions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.alive()?;
        let v: Vec<f64> =
            self.inner.views().iter().flat_map(|v| v.pose.optical_axis().iter().copied().collect::<Vec<_>>()).collect();
        v.into_pyarray(py).reshape([self.inner.views().len(), 3])
    }

    /// Per view id: visited already (bool array).
    fn visited<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        self.alive()?;
        Ok(self.inner.visited().map_err(py_err)?.into_pyarray(py))
    }

    /// The camera's pose now: a 4 x 4 world-from-camera transform (MuJoCo's
    /// camera frame: x right, y up, looking along -z).
    fn camera_pose<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.alive()?;
        let p = self.inner.camera_pose().map_err(py_err)?;
        let m = p.rotation.to_homogeneous();
        let mut out = vec![0.0; 16];
        for r in 0..4 {
            for c in 0..4 {
                out[r * 4 + c] = if c == 3 && r < 3 { p.position[r] } else { m[(r, c)] };
            }
        }
        out.into_pyarray(py).reshape([4, 4])
    }

    /// The last integrated frame's depth image, float32 (height, width):
    /// metres along the optical axis, 0 where nothing was seen.
    fn depth_image<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.alive()?;
        let img = self.inner.depth_image().map_err(py_err)?;
        let far = img.far_m as f32;
        let d: Vec<f32> = img.depth.iter().map(|&z| if z >= far { 0.0 } else { z }).collect();
        Ok(d.into_pyarray(py).reshape([img.height, img.width])?.into_any())
    }

    /// The map over the metrics box, int8 (nz, ny, nx): -1 unknown, 0 free, 1 occupied.
    fn occupancy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.alive()?;
        grid_to_numpy(py, self.inner.occupancy().map_err(py_err)?)
    }

    /// The map's log-odds over the metrics box, float32 (nz, ny, nx), NaN unknown.
    fn log_odds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.alive()?;
        grid_to_numpy(py, self.inner.log_odds().map_err(py_err)?)
    }

    /// The ground truth over the metrics box, int8 (nz, ny, nx): -1 no voxel
    /// coverage counts, 0 not covered yet, 1 covered (coverage_voxels() has
    /// the few outside the box too).
    fn coverage_mask<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.alive()?;
        grid_to_numpy(py, self.inner.coverage().map_err(py_err)?)
    }

    /// Every surface voxel of the ground truth (the grid leaves out those
    /// outside the metrics box): (centres (n, 3), counted (n,) bool: coverage
    /// counts it, covered (n,) bool). Coverage = covered & counted over counted.
    fn coverage_voxels<'py>(&self, py: Python<'py>) -> PyResult<(Arr2<'py, f64>, Arr1<'py, bool>, Arr1<'py, bool>)> {
        self.alive()?;
        let v = self.inner.coverage_voxels().map_err(py_err)?;
        let c: Vec<f64> = v.iter().flat_map(|(p, _, _)| [p.x, p.y, p.z]).collect();
        let counted: Vec<bool> = v.iter().map(|x| x.1).collect();
        let covered: Vec<bool> = v.iter().map(|x| x.2).collect();
        Ok((c.into_pyarray(py).reshape([v.len(), 3])?, counted.into_pyarray(py), covered.into_pyarray(py)))
    }

    /// The grids' geometry: (origin of the first cell's centre (x, y, z), cell edge).
    fn grid_geometry(&self) -> PyResult<([f64; 3], f64)> {
        self.alive()?;
        let g = self.inner.occupancy().map_err(py_err)?;
        Ok((g.origin, g.resolution))
    }

    /// Casts rays through the map as the planners do: origins and directions
    /// (n, 3) float64; returns (entropy (n,), hit (n, 3) with NaN where a ray
    /// met no occupied voxel, rear_side (n,) bool).
    fn cast_rays<'py>(
        &self,
        py: Python<'py>,
        origins: PyReadonlyArray2<'py, f64>,
        directions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<(Arr1<'py, f64>, Arr2<'py, f64>, Arr1<'py, bool>)> {
        self.alive()?;
        let rows = |a: &PyReadonlyArray2<'py, f64>, name: &str| -> PyResult<Vec<[f64; 3]>> {
            if a.shape()[1] != 3 {
                return Err(PyValueError::new_err(format!("{name}: expected shape (n, 3), got {:?}", a.shape())));
            }
            let v = a.as_array();
            Ok(v.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect())
        };
        let o: Vec<Point3<f64>> = rows(&origins, "origins")?.into_iter().map(Point3::from).collect();
        let d: Vec<Vector3<f64>> = rows(&directions, "directions")?.into_iter().map(Vector3::from).collect();
        let inner = &*self.inner;
        let hits = without_gil(py, || inner.cast_rays(&o, &d)).map_err(py_err)?;
        let ent: Vec<f64> = hits.iter().map(|h| h.entropy).collect();
        let hit: Vec<f64> = hits.iter().flat_map(|h| h.hit.map_or([f64::NAN; 3], |p| [p.x, p.y, p.z])).collect();
        let rear: Vec<bool> = hits.iter().map(|h| h.rear_side).collect();
        Ok((ent.into_pyarray(py), hit.into_pyarray(py).reshape([hits.len(), 3])?, rear.into_pyarray(py)))
    }

    /// The controlled joints: (names, q, qdot) (base x, y, yaw, then the arm).
    fn joints<'py>(&self, py: Python<'py>) -> PyResult<(Vec<String>, Arr1<'py, f64>, Arr1<'py, f64>)> {
        self.alive()?;
        let j = self.inner.joints().map_err(py_err)?;
        Ok((j.names, j.q.into_pyarray(py), j.qdot.into_pyarray(py)))
    }

    /// Simulated time now (s).
    #[getter]
    fn sim_time_s(&self) -> PyResult<f64> {
        self.alive()?;
        self.inner.sim_time_s().map_err(py_err)
    }

    /// The steps recorded so far (dicts, step 0 first), as result.json has them.
    #[getter]
    fn steps<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.alive()?;
        json_to_py(py, self.inner.steps())
    }

    /// The whole result so far (result.json's content, as a dict).
    fn result<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.alive()?;
        json_to_py(py, self.inner.result())
    }

    /// NBV steps done (0 after the initial view).
    #[getter]
    fn nbvs_done(&self) -> PyResult<usize> {
        self.alive()?;
        Ok(self.inner.nbvs_done())
    }

    /// The episode's NBV steps (its nbvs setting).
    #[getter]
    fn nbvs(&self) -> PyResult<usize> {
        self.alive()?;
        Ok(self.inner.nbvs())
    }

    /// Number of candidate views in the view space.
    #[getter]
    fn n_views(&self) -> PyResult<usize> {
        self.alive()?;
        Ok(self.inner.views().len())
    }

    /// The method's name (as results call it).
    #[getter]
    fn method(&self) -> PyResult<String> {
        self.alive()?;
        Ok(self.inner.result().method.name().to_string())
    }

    /// True until close() (or a failed step) ended the episode.
    #[getter]
    fn running(&self) -> PyResult<bool> {
        self.alive()?;
        Ok(self.inner.is_running())
    }

    /// The output folder.
    #[getter]
    fn out(&self) -> PyResult<PathBuf> {
        self.alive()?;
        Ok(self.inner.out_dir().to_path_buf())
    }

    /// Ends the episode: writes map.bt, closes the log, writes result.json
    /// (complete when every NBV step was done); returns the result (a dict).
    /// Closing again does nothing.
    fn close<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.alive()?;
        let inner = &mut *self.inner;
        let r = without_gil(py, || inner.close().map(serde_json::to_string));
        match r {
            Ok(Ok(s)) => loads(py, &s),
            Ok(Err(e)) => Err(PyRuntimeError::new_err(e.to_string())),
            Err(e) => Err(py_err(e)),
        }
    }

    fn __repr__(&self) -> PyResult<String> {
        self.alive()?;
        let r = self.inner.result();
        Ok(format!(
            "Episode(robot={:?}, object={:?}, method={:?}, nbvs_done={}/{}, running={})",
            r.robot,
            r.object,
            r.method.name(),
            self.inner.nbvs_done(),
            self.inner.nbvs(),
            self.inner.is_running()
        ))
    }
}

/// The robot and the settings, loaded and checked as the CLI does.
fn load_config(
    robot: &str,
    config: Option<PathBuf>,
    sets: Option<Bound<'_, PyDict>>,
    set_args: Vec<String>,
    profile: &str,
    nbvs: Option<usize>,
    seed: Option<u64>,
) -> PyResult<(focusnbv::robot::RobotRef, focusnbv::episode::EpisodeConfig)> {
    // --set's KEY=VALUE strings first, the dict's after them
    let mut set_list = set_args;
    if let Some(d) = &sets {
        for (k, v) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("sets: keys must be str, got {}", describe(&k))))?;
            set_list.push(format!("{key}={}", toml_value(&key, &v)?));
        }
    }
    if let Some(n) = nbvs {
        set_list.push(format!("nbvs={n}"));
    }
    if let Some(s) = seed {
        set_list.push(format!("seed={s}"));
    }
    let spec = RobotSpec::load(robot).map_err(py_err)?;
    let profile = Profile::parse(profile).map_err(py_err)?;
    let loaded = LoadedConfig::load_profile(profile, config.as_deref(), &set_list)
        .and_then(|l| l.for_robot(&spec))
        .map_err(py_err)?;
    loaded.config.validate().map_err(py_err)?;
    Ok((spec, loaded.config))
}

/// What an episode of these settings observes, without making one (no
/// scene, no renderer: a parent process may call it before forking workers):
/// {"n_views": views in the view space, "grid_shape": (nz, ny, nx) of the
/// metrics box's grids, "resolution": their cell edge (m)}.
#[pyfunction]
#[pyo3(signature = (*, robot, config = None, sets = None, profile = "paper".to_string(), nbvs = None))]
fn episode_shapes<'py>(
    py: Python<'py>,
    robot: String,
    config: Option<PathBuf>,
    sets: Option<Bound<'py, PyDict>>,
    profile: String,
    nbvs: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let (_, cfg) = load_config(&robot, config, sets, vec![], &profile, nbvs, None)?;
    let b = focusnbv::map::grid::KeyBox::from_config(&cfg.map);
    let d = [0, 1, 2].map(|i| (b.max[i] - b.min[i] + 1).max(0) as usize);
    let out = PyDict::new(py);
    out.set_item("n_views", cfg.views.positions as usize * focusnbv::planning::view_space::ORIENTATIONS_PER_POSITION)?;
    out.set_item("grid_shape", (d[2], d[1], d[0]))?;
    out.set_item("resolution", cfg.map.resolution_m)?;
    out.set_item("nbvs", cfg.nbvs)?;
    Ok(out)
}

/// An episode was made (and rendered) in this process.
static RENDERED: AtomicBool = AtomicBool::new(false);
/// This process is a fork of one that had rendered: its renderer would hang.
static FORKED_AFTER_RENDERING: AtomicBool = AtomicBool::new(false);

extern "C" fn after_fork_in_child() {
    if RENDERED.load(Ordering::Relaxed) {
        FORKED_AFTER_RENDERING.store(true, Ordering::Relaxed);
    }
}

fn loads<'py>(py: Python<'py>, s: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (s,))
}

fn json_to_py<'py, T: serde::Serialize + ?Sized>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    let s = serde_json::to_string(v).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    loads(py, &s)
}

/// The built-in methods' names.
#[pyfunction]
fn methods() -> Vec<&'static str> {
    Method::NAMES.to_vec()
}

/// Panics in Rust with `message`: for the tests that a panic reaches Python
/// as an exception (pyo3's PanicException), never as an abort.
#[pyfunction]
fn _panic(message: &str) {
    panic!("{message}");
}

#[pymodule]
fn _focusnbv(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<Episode>()?;
    m.add_class::<FocusState>()?;
    m.add_function(wrap_pyfunction!(methods, m)?)?;
    m.add_function(wrap_pyfunction!(episode_shapes, m)?)?;
    m.add_function(wrap_pyfunction!(_panic, m)?)?;
    // SAFETY: the handler only stores to an atomic (async-signal-safe).
    unsafe { libc::pthread_atfork(None, None, Some(after_fork_in_child)) };
    Ok(())
}
