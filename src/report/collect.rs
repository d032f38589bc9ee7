//! Reading a folder of episodes: every `result.json` under it (a campaign's
//! runs or any episodes), with the variant from the run's `run.json`, and the
//! runs that failed or did not finish.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Error, Result};

/// One step of an episode, as a report reads it.
#[derive(Debug, Clone, Deserialize)]
pub struct StepRow {
    /// NBV step (0: the initial view).
    pub nbv: usize,
    /// Cumulative coverage.
    pub coverage: f64,
    /// Map entropy (nats).
    pub entropy: f64,
    /// Planning wall time of the step (s).
    pub t_comp_s: f64,
    /// Simulated motion time of the step (s).
    pub t_exec_s: f64,
    /// Voxels of the metrics box by state (their sum is the box's cells).
    pub occupied: u64,
    /// Free voxels.
    pub free: u64,
    /// Unknown voxels.
    pub unknown: u64,
    /// Fraction of the occupied cells at the true surface (None in results
    /// before the sensors issue, or with no occupied cell).
    #[serde(default)]
    pub accuracy: Option<f64>,
}

/// One episode's results.
#[derive(Debug, Clone)]
pub struct EpisodeRun {
    /// Its `result.json`.
    pub path: PathBuf,
    /// The campaign variant (`default` outside a campaign).
    pub variant: String,
    /// Robot, scene, object, method and seed.
    pub robot: String,
    /// Scene.
    pub scene: String,
    /// Object name.
    pub object: String,
    /// Method name.
    pub method: String,
    /// Episode seed.
    pub seed: u64,
    /// Whether the episode finished every NBV.
    pub complete: bool,
    /// Steps 0..N.
    pub steps: Vec<StepRow>,
    /// The episode's settings.
    pub config: serde_json::Value,
    /// The program that computed it (None: a result written before results
    /// recorded it).
    pub program: Option<crate::provenance::Program>,
    /// The machine it ran on (None: a result written before results recorded it).
    pub machine: Option<crate::provenance::Machine>,
}

#[derive(Deserialize)]
struct ResultFile {
    robot: String,
    object: String,
    method: String,
    seed: u64,
    scene: String,
    complete: bool,
    steps: Vec<serde_json::Value>,
    config: serde_json::Value,
    #[serde(default)]
    program: Option<crate::provenance::Program>,
    #[serde(default)]
    machine: Option<crate::provenance::Machine>,
}

#[derive(Deserialize)]
struct RunFile {
    variant: String,
}

/// What a folder holds.
#[derive(Debug, Default)]
pub struct Collection {
    /// Episodes read.
    pub runs: Vec<EpisodeRun>,
    /// Runs that could not be used, and why (failed, unreadable, NaN fields).
    pub problems: Vec<String>,
}

/// Every episode under `dir`.
pub fn collect(dir: &Path) -> Result<Collection> {
    if !dir.is_dir() {
        return Err(Error::input_file(dir, "not a folder"));
    }
    let mut files = vec![];
    let is_record = |p: &Path| p.file_name().is_some_and(|n| n == "result.json" || n == "failed.json");
    crate::util::files_under(dir, &is_record, &mut files)?;
    files.sort();
    let mut c = Collection::default();
    for path in files {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let run_dir = path.parent().unwrap_or(dir);
        if name == "failed.json" {
            if !run_dir.join("result.json").exists() {
                c.problems.push(format!("{}: failed before its first step", rel(dir, run_dir)));
            }
            continue;
        }
        match read_one(&path, run_dir) {
            Ok(r) => {
                if run_dir.join("failed.json").exists() {
                    c.problems.push(format!("{}: failed after {} steps", rel(dir, run_dir), r.steps.len()));
                }
                c.runs.push(r)
            }
            Err(e) => c.problems.push(format!("{}: {e}", rel(dir, &path))),
        }
    }
    if c.runs.is_empty() {
        if !c.problems.is_empty() {
            // say what is wrong with the files that are there
            return Err(Error::input_file(dir, format!("no usable result.json under it: {}", c.problems.join("; "))));
        }
        return Err(Error::input_file(dir, "no result.json under it: expected episodes or a campaign folder"));
    }
    Ok(c)
}

fn rel(root: &Path, p: &Path) -> String {
    p.strip_prefix(root).unwrap_or(p).display().to_string()
}

fn read_one(path: &Path, run_dir: &Path) -> Result<EpisodeRun> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let f: ResultFile =
        serde_json::from_str(&text).map_err(|e| Error::input_file(path, format!("not an episode result: {e}")))?;
    let mut steps = vec![];
    for (i, s) in f.steps.into_iter().enumerate() {
        // serde_json writes NaN as null: say which field of which step
        let row: StepRow = serde_json::from_value(s.clone()).map_err(|e| {
            let null = s.as_object().and_then(|o| o.iter().find(|(_, v)| v.is_null()).map(|(k, _)| k.clone()));
            match null {
                Some(k) => Error::input_file(path, format!("step {i}: field '{k}' is not a number")),
                None => Error::input_file(path, format!("step {i}: {e}")),
            }
        })?;
        if [row.coverage, row.entropy, row.t_comp_s, row.t_exec_s].iter().any(|v| !v.is_finite()) {
            return Err(Error::input_file(path, format!("step {i}: a metric is not finite")));
        }
        steps.push(row);
    }
    let variant = std::fs::read_to_string(run_dir.join("run.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<RunFile>(&t).ok())
        .map_or_else(|| "default".to_string(), |r| r.variant);
    Ok(EpisodeRun {
        path: path.to_path_buf(),
        variant,
        robot: f.robot,
        scene: f.scene,
        object: f.object,
        method: f.method,
        seed: f.seed,
        complete: f.complete,
        steps,
        config: f.config,
        program: f.program,
        machine: f.machine,
    })
}

/// The dotted keys whose values differ between two settings documents
/// (`differ`), and those only one of them has (`one_sided`: a setting added
/// to the program after the other episode ran).
pub fn config_differences(
    a: &serde_json::Value,
    b: &serde_json::Value,
    prefix: &str,
    differ: &mut Vec<String>,
    one_sided: &mut Vec<String>,
) {
    match (a, b) {
        (serde_json::Value::Object(x), serde_json::Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                let p = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                match (x.get(k), y.get(k)) {
                    (Some(u), Some(v)) => config_differences(u, v, &p, differ, one_sided),
                    _ => one_sided.push(p),
                }
            }
        }
        _ if a != b => differ.push(prefix.to_string()),
        _ => {}
    }
}
