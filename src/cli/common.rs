//! What more than one command uses: the object flags, "X,Y,Z" values, stop
//! requests, durations, the video line and the episode's progress bar.

use std::path::PathBuf;
use std::sync::Arc;

use focusnbv::episode::Progress;
use focusnbv::stop::StopRequests;
use nalgebra::Vector3;

/// Parses "X,Y,Z".
pub fn parse_vec3(flag: &str, s: &str) -> Result<Vector3<f64>, focusnbv::Error> {
    let v: Vec<f64> =
        s.split(',').map(|t| t.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| {
            focusnbv::Error::Input(format!("{flag} '{s}': expected three comma-separated numbers X,Y,Z"))
        })?;
    if v.len() != 3 || v.iter().any(|x| !x.is_finite()) {
        return Err(focusnbv::Error::Input(format!("{flag} '{s}': expected three finite numbers X,Y,Z")));
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// `--object-scale`'s value, checked where it is given (the settings
/// would name it `object.scale`).
fn object_scale(s: &str) -> Result<String, focusnbv::Error> {
    focusnbv::sim::objects::ObjectScale::parse(s).map(|_| s.to_string())
}

/// How the object is sized (for commands without a ground truth).
#[derive(clap::Args, Clone)]
pub struct ShapeArgs {
    /// diagonal:METRES (bounding-box diagonal, default 5.8 as the authors'),
    /// longest:METRES or factor:F; diagonal and longest shrink to fit inside
    /// the forbidden cylinder and under the metrics box.
    #[arg(long, value_parser = object_scale)]
    object_scale: Option<String>,
    /// Up axis of an imported mesh: auto (the default: y for meshes in a
    /// ShapeNet folder layout, z for others), y or z.
    #[arg(long, value_parser = ["auto", "y", "z"])]
    up: Option<String>,
}

impl ShapeArgs {
    pub fn sets(&self) -> Vec<String> {
        ObjectArgs { object_scale: self.object_scale.clone(), up: self.up.clone(), cache_dir: None }.sets()
    }
}

/// How the object is sized and where the ground truth is cached.
#[derive(clap::Args, Clone)]
pub struct ObjectArgs {
    /// diagonal:METRES (bounding-box diagonal, default 5.8 as the authors'),
    /// longest:METRES or factor:F; diagonal and longest shrink to fit inside
    /// the forbidden cylinder and under the metrics box.
    #[arg(long, value_parser = object_scale)]
    object_scale: Option<String>,
    /// Up axis of an imported mesh: auto (the default: y for meshes in a
    /// ShapeNet folder layout, z for others), y or z.
    #[arg(long, value_parser = ["auto", "y", "z"])]
    up: Option<String>,
    /// Folder of cached ground truths (default: $FOCUSNBV_CACHE_DIR,
    /// $XDG_CACHE_HOME/focusnbv or ~/.cache/focusnbv).
    #[arg(long)]
    cache_dir: Option<PathBuf>,
}

impl ObjectArgs {
    pub fn sets(&self) -> Vec<String> {
        let mut v = vec![];
        if let Some(s) = &self.object_scale {
            v.push(format!("object.scale=\"{s}\""));
        }
        if let Some(u) = &self.up {
            v.push(format!("object.up=\"{u}\""));
        }
        v
    }

    pub fn cache_dir(&self) -> Option<PathBuf> {
        self.cache_dir.clone().or_else(focusnbv::evaluation::ground_truth::default_cache_dir)
    }
}

/// Seconds as H:MM:SS.
pub fn hms(s: f64) -> String {
    let s = s.max(0.0) as u64;
    format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}

pub fn print_video(v: &focusnbv::video::VideoStats) {
    println!("wrote {}: {} frames, {:.1} s, {:.2} MB", v.path.display(), v.frames, v.duration_s, v.bytes as f64 / 1e6);
}

/// Ctrl-C, SIGTERM and SIGHUP (a terminal closed, `timeout`, Slurm's time
/// limit, `scancel`, systemd) as counted stop requests; request `exit_at`
/// exits at once.
pub fn stop_requests(exit_at: usize) -> Arc<StopRequests> {
    let stop = Arc::new(StopRequests::default());
    let s = stop.clone();
    let _ = ctrlc::set_handler(move || {
        if s.request() >= exit_at {
            // _exit, not exit: the other threads are still running, and exit's
            // C++ static destructors (MuJoCo, OctoMap) could crash under them
            // SAFETY: _exit(2) ends the process; it touches no Rust state.
            unsafe { libc::_exit(130) };
        }
    });
    stop
}

/// The episode's progress bar (hidden when stderr is not a terminal).
pub struct Bar(indicatif::ProgressBar);

impl Bar {
    pub fn new() -> Self {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template("{prefix} [{bar:30}] NBV {pos}/{len} {msg} ({elapsed})")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        b.set_prefix("episode");
        Self(b)
    }
    pub fn finish(&self) {
        self.0.finish();
    }
}

impl Progress for Bar {
    fn ground_truth(&mut self, done: usize, total: usize) {
        self.0.set_message(format!("ground truth: reference view {done}/{total}"));
        self.0.tick();
    }
    fn start(&mut self, total: usize) {
        self.0.set_length(total as u64);
    }
    fn step(&mut self, done: usize, coverage: f64, sim: f64) {
        self.0.set_position(done as u64);
        self.0.set_message(format!("coverage {coverage:.3}, sim {sim:.0} s"));
    }
    fn tick(&mut self, sim: f64) {
        if let Some(m) = self.0.message().split(", sim").next().map(String::from) {
            self.0.set_message(format!("{m}, sim {sim:.0} s"));
        }
    }
}
