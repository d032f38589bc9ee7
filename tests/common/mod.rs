//! What the episode test files share: small settings, the ground-truth
//! cache, small episode options, and `result.json` without what may differ
//! between two runs of one episode.

// each test file uses a part
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use focusnbv::episode::{EpisodeOptions, LoadedConfig, Method};
use focusnbv::robot::RobotRef;

/// A coarse map, a small depth image, 20 view positions, a short time limit
/// and a small reference scan: episodes of a few seconds.
pub const SMALL: [&str; 7] = [
    "map.resolution_m=0.06",
    "camera.width=96",
    "camera.height=74",
    "views.positions=20",
    "motion.time_limit_s=60",
    "gt.scan_width=160",
    "gt.scan_height=120",
];

/// The ground-truth cache shared by the tests (and kept between runs).
pub fn cache_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cache")
}

/// The table with `robot` and `method` in the free scene, [`SMALL`] and
/// then `sets`, on one thread, no video.
pub fn small_options(robot: RobotRef, method: Method, out: &Path, sets: &[String]) -> EpisodeOptions {
    let sets: Vec<String> = SMALL.iter().map(|s| s.to_string()).chain(sets.iter().cloned()).collect();
    let config = LoadedConfig::load(None, &sets).unwrap().for_robot(&robot).unwrap().config;
    EpisodeOptions {
        robot,
        object: "table".into(),
        method,
        scene: "free".into(),
        config,
        cache_dir: Some(cache_dir()),
        out: out.to_path_buf(),
        video: None,
        threads: 1,
    }
}

/// `DIR/result.json` without wall times (and what sums them), the program
/// and the machine, and without the settings at `ignored` (paths of keys, e.g.
/// `&["config", "log"]`): what two runs of one episode may differ in.
pub fn result_without_wall_times(dir: &Path, ignored: &[&[&str]]) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        if let Some(o) = v.as_object_mut() {
            for k in [
                "wall_s",
                "setup_s",
                "t_comp_s",
                "t_nbv_s",
                "t_total_s",
                "real_time_factor",
                "wall_breakdown",
                "program",
                "machine",
            ] {
                o.remove(k);
            }
            o.values_mut().for_each(strip);
        } else if let Some(a) = v.as_array_mut() {
            a.iter_mut().for_each(strip);
        }
    }
    let path = dir.join("result.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    strip(&mut v);
    for keys in ignored {
        let (last, parents) = keys.split_last().expect("a key path");
        let parent = parents.iter().fold(&mut v, |v, k| &mut v[*k]);
        parent.as_object_mut().unwrap_or_else(|| panic!("no object at {parents:?}")).remove(*last);
    }
    v
}

pub fn wheeled() -> RobotRef {
    focusnbv::robot::RobotSpec::load("wheeled").unwrap()
}

pub fn b1_z1() -> RobotRef {
    focusnbv::robot::RobotSpec::load("b1_z1").unwrap()
}

/// The fenced block of `docs/robots.md` whose first line is `first` (the
/// docs' example robot: its MJCF and its description).
pub fn robots_docs_block(first: &str) -> String {
    let docs = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/robots.md")).unwrap();
    docs.split("```")
        .skip(1)
        .step_by(2)
        .find_map(|b| b.split_once('\n').map(|(_, body)| body).filter(|body| body.starts_with(first)))
        .unwrap_or_else(|| panic!("docs/robots.md has no block starting with {first}"))
        .to_string()
}
