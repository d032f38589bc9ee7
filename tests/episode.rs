//! Episodes end to end: the five methods, determinism, interruption, bad
//! input, and the MCAP log read back. Small settings: 3 NBVs, a coarse map,
//! a small depth image.

use std::path::Path;
use std::process::Command;
use std::sync::atomic::AtomicBool;

use focusnbv::episode::{self, EpisodeOptions, EpisodeResult, LoadedConfig, Method, Quiet};
use focusnbv::robot::RobotRef;

mod common;
use common::{b1_z1, result_without_wall_times, small_options, wheeled};

/// Tight skip-if-still thresholds beside the shared small settings: the
/// frame at each view is taken unless the last one was within 1 mm and
/// 0.05 deg of it.
const STILL: [&str; 2] = ["camera.min_motion_m=0.001", "camera.min_rotation_deg=0.05"];

/// The table: its parts are thick enough that later rays do not free the
/// voxels earlier views occupied (with thin parts OctoMap's misses can lower
/// coverage between steps, as they do for the barrier with sampling).
fn small(kind: RobotRef, method: Method, nbvs: usize, out: &Path, mcap: bool) -> EpisodeResult {
    small_with(kind, method, nbvs, out, mcap, &[])
}

fn small_with(kind: RobotRef, method: Method, nbvs: usize, out: &Path, mcap: bool, extra: &[&str]) -> EpisodeResult {
    small_on(kind, method, nbvs, out, mcap, extra, 1)
}

/// `small_with` on `threads` cores (frames traced in that many shares).
fn small_on(
    kind: RobotRef,
    method: Method,
    nbvs: usize,
    out: &Path,
    mcap: bool,
    extra: &[&str],
    threads: usize,
) -> EpisodeResult {
    let mut sets: Vec<String> = STILL.iter().chain(extra).map(|s| s.to_string()).collect();
    sets.push(format!("nbvs={nbvs}"));
    sets.push(format!("log.mcap={mcap}"));
    let opts = EpisodeOptions { threads, ..small_options(kind, method, out, &sets) };
    episode::run(&opts, &mut Quiet, &AtomicBool::new(false)).unwrap()
}

fn check_steps(r: &EpisodeResult, nbvs: usize) {
    assert!(r.complete);
    assert_eq!(r.steps.len(), nbvs + 1);
    for w in r.steps.windows(2) {
        // cumulative: exactly non-decreasing, whatever the map loses
        assert!(
            w[1].coverage >= w[0].coverage && w[1].surface_coverage >= w[0].surface_coverage,
            "{:?}: coverage fell {} -> {}",
            r.method,
            w[0].coverage,
            w[1].coverage
        );
        // (entropy may rise a little at a step: OctoMap's misses can turn an
        // occupied voxel back towards unknown, tests/mapping.rs)
        assert!(w[1].map_coverage <= w[1].coverage + 1e-12);
    }
    assert!(r.entropy < r.steps[0].entropy, "{:?}: the episode left the map as uncertain as it found it", r.method);
    // every step's metrics (and the next NBV) read a map with the frame taken
    // where the step's motion ended
    for s in &r.steps {
        assert!(
            s.frame_offset_m <= 0.001 && s.frame_offset_deg <= 0.05,
            "{:?} step {}: the last frame was {:.4} m and {:.3} deg from where the step ended",
            r.method,
            s.nbv,
            s.frame_offset_m,
            s.frame_offset_deg
        );
    }
    for s in &r.steps[1..] {
        assert!(s.t_comp_s.is_finite() && s.t_exec_s.is_finite() && s.t_exec_s > 0.0 && s.t_nbv_s.is_finite());
        assert!(s.view.is_some() && s.termination.is_some());
    }
    assert_eq!(r.robot_obstacle_contacts, 0);
    assert!(r.coverage > r.steps[0].coverage);
    assert!(r.auc > 0.0 && r.auc <= 1.0);
}

/// What an episode must reproduce exactly: per step the view, the map's
/// counts, coverage, entropy, the segment's simulated time and how it ended.
fn fingerprint(r: &EpisodeResult) -> Vec<String> {
    r.steps
        .iter()
        .map(|s| {
            format!(
                "view={:?} occupied={} free={} coverage={:.9} entropy={:.3} t_exec={:.4} focus_points={} views_evaluated={} termination={:?}",
                s.view,
                s.occupied,
                s.free,
                s.coverage,
                s.entropy,
                s.t_exec_s,
                s.focus_points,
                s.views_evaluated,
                s.termination.map(|t| t.name())
            )
        })
        .collect()
}

const PINS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/episode_pins.json");

/// Compares with the pinned metrics. `FOCUSNBV_REPIN=1` rewrites them after a
/// change meant to move results, and only after that change bumped
/// `focusnbv::provenance::RESULTS_EPOCH` (results of one epoch are the same
/// episodes whatever the commit): say what moved in the commit.
fn check_pins(got: &std::collections::BTreeMap<String, Vec<String>>) {
    const EPOCH: &str = "results_epoch";
    let mut got = got.clone();
    got.insert(EPOCH.into(), vec![focusnbv::provenance::RESULTS_EPOCH.to_string()]);
    let want: std::collections::BTreeMap<String, Vec<String>> =
        serde_json::from_str(&std::fs::read_to_string(PINS).unwrap()).unwrap();
    // a method added since the pins were written moves no pinned result
    let moved = want.iter().any(|(k, v)| k != EPOCH && got.get(k) != Some(v));
    let unpinned: Vec<&String> = got.keys().filter(|k| !want.contains_key(*k)).collect();
    if !unpinned.is_empty() {
        eprintln!("methods without pinned results (FOCUSNBV_REPIN=1 pins them): {unpinned:?}");
    }
    if std::env::var_os("FOCUSNBV_REPIN").is_some() {
        assert!(
            !moved || want.get(EPOCH) != got.get(EPOCH),
            "the results moved: bump RESULTS_EPOCH in src/provenance.rs, then re-pin"
        );
        std::fs::write(PINS, serde_json::to_string_pretty(&got).unwrap() + "\n").unwrap();
        return;
    }
    for (method, steps) in &want {
        assert_eq!(
            got.get(method),
            Some(steps),
            "{method}: the pinned results changed (if meant: bump RESULTS_EPOCH, re-pin with FOCUSNBV_REPIN=1)"
        );
    }
}

#[test]
fn the_built_in_methods_complete_short_episodes() {
    let dir = tempfile::tempdir().unwrap();
    let mut comp = std::collections::BTreeMap::new();
    let mut pins = std::collections::BTreeMap::new();
    for m in Method::ALL {
        let r = small(wheeled(), m.clone(), 3, &dir.path().join(m.name()), false);
        check_steps(&r, 3);
        comp.insert(
            m.name(),
            (
                r.t_comp_s,
                r.steps.iter().map(|s| s.views_evaluated).sum::<u32>(),
                r.steps.iter().map(|s| s.focus_points).sum::<u32>(),
            ),
        );
        for f in ["result.json", "steps.csv", "map.bt"] {
            assert!(dir.path().join(m.name()).join(f).exists(), "{f}");
        }
        pins.insert(m.name().to_string(), fingerprint(&r));
    }
    check_pins(&pins);
    assert_eq!(comp["no_path"].0, 0.0, "no_path computes nothing");
    assert_eq!(comp["only_visibility"].0, 0.0);
    assert!(comp["focus"].2 > 0 && comp["only_focus"].2 > 0, "focus points computed");
    // only_focus computes focus points that constrain nothing: it moves, maps
    // and measures exactly as no_path (Table IV reuses no_path's episodes)
    let motion = |m: &str| -> Vec<String> {
        pins[m]
            .iter()
            .map(|l| l.split(' ').filter(|f| !f.starts_with("focus_points=")).collect::<Vec<_>>().join(" "))
            .collect()
    };
    assert_eq!(motion("only_focus"), motion("no_path"));
    assert!(comp["sampling"].1 > 0, "sampling evaluated views");
    assert!(
        comp["sampling"].0 > comp["focus"].0,
        "T_comp: sampling {} vs focus {}",
        comp["sampling"].0,
        comp["focus"].0
    );
}

#[test]
fn the_legged_robot_completes_a_short_focus_episode() {
    let dir = tempfile::tempdir().unwrap();
    let r = small(b1_z1(), Method::Focus, 2, dir.path(), true);
    check_steps(&r, 2);
    assert_eq!(r.robot, "b1_z1");
    // a rerun into the same folder replaces every output
    let again = small(b1_z1(), Method::Focus, 1, dir.path(), true);
    check_steps(&again, 1);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("result.json")).unwrap()).unwrap();
    assert_eq!(v["steps"].as_array().unwrap().len(), 2);
}

#[test]
fn the_same_seed_gives_the_same_metrics_and_the_log_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let a = small(wheeled(), Method::Focus, 2, &dir.path().join("a"), true);
    let b = small(wheeled(), Method::Focus, 2, &dir.path().join("b"), false);
    let key = |r: &EpisodeResult| -> Vec<(Option<usize>, u64, u64, String, String)> {
        r.steps
            .iter()
            .map(|s| {
                (
                    s.view,
                    s.occupied,
                    s.free,
                    format!("{:.9}", s.coverage),
                    format!("{:.3} {:.6}", s.entropy, s.t_exec_s),
                )
            })
            .collect()
    };
    assert_eq!(key(&a), key(&b));
    // the MCAP log: Foxglove schemas and messages on every topic
    let bytes = std::fs::read(dir.path().join("a/episode.mcap")).unwrap();
    let mut counts = std::collections::BTreeMap::<String, (String, usize)>::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let schema = m.channel.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default();
        counts.entry(m.channel.topic.clone()).or_insert((schema, 0)).1 += 1;
    }
    let frames: u32 = a.steps.iter().map(|s| s.frames).sum();
    use focusnbv::log::topics::*;
    for (topic, schema, n) in [
        (TF, "foxglove.FrameTransforms", frames as usize),
        (ROBOT, "foxglove.SceneUpdate", frames as usize),
        (DEPTH, "foxglove.RawImage", frames as usize),
        (CLOUD, "foxglove.PointCloud", frames as usize),
        (FRUSTUM, "foxglove.SceneUpdate", frames as usize),
        (OCCUPIED, "foxglove.SceneUpdate", 2),
        (VIEWS, "foxglove.SceneUpdate", 2),
        (METRICS, "focusnbv.Metrics", 3),
    ] {
        let got = counts.get(topic).unwrap_or_else(|| panic!("no {topic} in {counts:?}"));
        assert_eq!(got.0, schema, "{topic}");
        assert_eq!(got.1, n, "{topic} messages");
    }
    assert!(counts[FOCUS].1 >= 2, "focus points logged");
}

fn focusnbv(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_focusnbv"))
        .env("FOCUSNBV_CACHE_DIR", common::cache_dir())
        .args(args)
        .output()
        .unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn bad_input_exits_with_code_2_and_names_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let base = ["episode", "--robot", "wheeled", "--out", out];
    let run = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        focusnbv(&a)
    };
    let (c, e) = run(&["--object", "chair", "--method", "teleport"]);
    assert!(c == 2 && e.contains("teleport"), "{c} {e}");
    let (c, e) = run(&["--object", "sofa", "--method", "focus"]);
    assert!(c == 2 && e.contains("sofa"), "{c} {e}");
    let (c, e) = run(&["--object", "chair", "--method", "focus", "--set", "controller.lamda=3"]);
    assert!(c == 2 && e.contains("controller.lamda"), "{c} {e}");
    let (c, e) = run(&["--object", "chair", "--method", "focus", "--set", "map.resolution_m=fine"]);
    assert!(c == 2 && e.contains("resolution_m"), "{c} {e}");
    let (c, e) = run(&["--object", "chair", "--method", "focus", "--set", "map.resolution_m=-1"]);
    assert!(c == 2 && e.contains("map.resolution_m"), "{c} {e}");
    let (c, e) = run(&["--object", "chair", "--method", "focus", "--set", "nbvs"]);
    assert!(c == 2 && e.contains("KEY=VALUE"), "{c} {e}");
    let (c, e) = run(&["--object", "chair", "--method", "focus", "--config", "/nonexistent/run.toml"]);
    assert!(c == 2 && e.contains("/nonexistent/run.toml"), "{c} {e}");
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[controller]\nlambda = 5\nspeed = 3\n").unwrap();
    let (c, e) = run(&["--object", "chair", "--method", "focus", "--config", bad.to_str().unwrap()]);
    assert!(c == 2 && e.contains("controller.speed"), "{c} {e}");
}

#[test]
fn an_episode_killed_after_its_second_nbv_leaves_a_valid_result() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("killed");
    let mut args = vec!["episode", "--robot", "wheeled", "--object", "barrier", "--method", "no_path", "--nbvs", "6"];
    let sets: Vec<String> = common::SMALL.iter().chain(&STILL).map(|s| s.to_string()).collect();
    for s in &sets {
        args.push("--set");
        args.push(s);
    }
    let out_s = out.to_str().unwrap().to_string();
    args.push("--out");
    args.push(&out_s);
    let mut child = Command::new(env!("CARGO_BIN_EXE_focusnbv"))
        .env("FOCUSNBV_CACHE_DIR", common::cache_dir())
        .args(&args)
        .spawn()
        .unwrap();
    let path = out.join("result.json");
    let t0 = std::time::Instant::now();
    loop {
        if let Ok(text) = std::fs::read_to_string(&path) {
            let v: serde_json::Value = serde_json::from_str(&text).expect("result.json is always valid JSON");
            if v["steps"].as_array().map_or(0, |s| s.len()) >= 3 {
                break;
            }
        }
        assert!(t0.elapsed().as_secs() < 300, "no second NBV in 300 s");
        assert!(child.try_wait().unwrap().is_none(), "the episode ended before it was killed");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let steps = v["steps"].as_array().unwrap();
    assert!(steps.len() >= 3 && steps.len() < 7);
    assert_eq!(v["complete"], false);
    for (i, s) in steps.iter().enumerate() {
        assert_eq!(s["nbv"].as_u64().unwrap() as usize, i);
        assert!(s["coverage"].as_f64().is_some());
    }
    let csv = std::fs::read_to_string(out.join("steps.csv")).unwrap();
    assert!(csv.lines().count() > steps.len(), "steps.csv has the header and every finished step");
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header = reader.headers().unwrap().clone();
    let q_col = header.iter().position(|h| h == "final_q").unwrap();
    for row in reader.records() {
        let row = row.unwrap();
        assert_eq!(row.len(), header.len(), "{row:?}");
        // the wheeled robot's 8 controlled joints, as `goto --start` takes them
        let q: Vec<f64> = row[q_col].split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(q.len(), 8, "{row:?}");
    }
    for k in ["coverage", "map_coverage", "surface_coverage", "termination", "final_position_error_m", "residual"] {
        assert!(header.iter().any(|h| h == k), "{k} in {header:?}");
    }
    assert!(v["terminations"].as_object().is_some_and(|t| !t.is_empty()), "{}", v["terminations"]);
}

#[test]
fn robot_defaults_apply_where_the_user_set_nothing() {
    let set = |s: &[&str]| s.iter().map(|v| v.to_string()).collect::<Vec<_>>();
    // the legged robot's views sit at 0.8 m: a band from 0.75 m is valid for it
    let leg = LoadedConfig::load(None, &set(&["rrt.z_min_m=0.75"])).unwrap().for_robot(&b1_z1()).unwrap();
    assert_eq!(leg.config.views.height_m, 0.8);
    assert_eq!(leg.config.rrt.z_min_m, 0.75);
    assert!(leg.config.rrt.z_max_m > 0.75);
    // the legged trunk circulates round obstacles, not round the forbidden cylinder
    assert!(leg.config.controller.constraints.circulation);
    assert!(!leg.config.controller.circulate_forbidden);
    // and not for the wheeled one (0.45 m views: the band ends at 0.5 m)
    let e = LoadedConfig::load(None, &set(&["rrt.z_min_m=0.75"])).unwrap().for_robot(&wheeled()).unwrap_err();
    assert!(e.is_input() && e.to_string().contains("z_min_m"), "{e}");
    // user values win over robot defaults
    let w = LoadedConfig::load(
        None,
        &set(&["rrt.clearance_m=0.3", "views.height_m=0.5", "controller.constraints.circulation=false"]),
    )
    .unwrap()
    .for_robot(&wheeled())
    .unwrap();
    assert_eq!(w.config.rrt.clearance_m, 0.3);
    assert_eq!(w.config.views.height_m, 0.5);
    assert!(!w.config.controller.constraints.circulation);
    let w = LoadedConfig::load(None, &[]).unwrap().for_robot(&wheeled()).unwrap();
    assert_eq!(w.config.rrt.clearance_m, wheeled().ee_sphere.radius);
    assert!(w.config.controller.constraints.circulation);
    assert!(w.config.controller.circulate_forbidden);
    // a user's value wins for the legged robot too
    let l =
        LoadedConfig::load(None, &set(&["controller.circulate_forbidden=true"])).unwrap().for_robot(&b1_z1()).unwrap();
    assert!(l.config.controller.circulate_forbidden);
}

#[test]
fn the_authors_profile_switches_what_their_code_does_and_user_values_win() {
    use focusnbv::episode::config::Profile;
    use focusnbv::planning::rays::{AngleRange, RsvGain};
    let a = LoadedConfig::load_profile(Profile::Authors, None, &[]).unwrap().config;
    assert_eq!(a.rays.rsv_gain, RsvGain::PastTheEnd);
    assert_eq!(a.rays.rsv_h_deg, AngleRange::Deg([-37.0, 33.0]));
    assert_eq!(a.rays.rsv_v_deg, AngleRange::Deg([-30.0, 25.0]));
    assert_eq!(a.focus.h_deg, AngleRange::Deg([-45.0, 40.0]));
    assert_eq!(a.focus.skip_lowest_deg, 15.0);
    assert!(a.rays.include_end_voxel && a.camera.floor_z_m < -100.0);
    let p = LoadedConfig::load_profile(Profile::Paper, None, &[]).unwrap().config;
    assert_eq!(p, focusnbv::episode::EpisodeConfig::default());
    let over = LoadedConfig::load_profile(Profile::Authors, None, &["rays.include_end_voxel=false".into()]).unwrap();
    assert!(!over.config.rays.include_end_voxel);
    assert!(Profile::parse("nobody").unwrap_err().is_input());
    let e = LoadedConfig::load(None, &["rays.rsv_h_deg=[10.0, -10.0]".into()]).unwrap_err();
    assert!(e.is_input() && e.to_string().contains("rsv_h_deg"), "{e}");
}

/// `result.json` without what may differ between runs of one episode: wall
/// times (and what sums them), the program, and the setting compared.
fn results_but_wall_times(dir: &Path) -> serde_json::Value {
    result_without_wall_times(dir, &[&["config", "map", "deferred_tree_updates"]])
}

/// Deferred tree updates are an implementation of the same map: whole
/// episodes (a focus one, whose focus point reads the map while it moves, and
/// a sampling one, whose views and RRT* read it) give a byte-identical
/// `map.bt` and the same metrics, step by step, with the tree updated at
/// every frame.
#[test]
fn deferred_tree_updates_and_threads_give_the_same_episodes() {
    let dir = tempfile::tempdir().unwrap();
    for m in [Method::Focus, Method::Sampling] {
        let mut got = vec![];
        for (deferred, threads) in [(false, 1), (true, 1), (true, 3)] {
            let out = dir.path().join(format!("{}-{deferred}-{threads}", m.name()));
            let set = format!("map.deferred_tree_updates={deferred}");
            let r = small_on(wheeled(), m.clone(), 2, &out, false, &[&set], threads);
            check_steps(&r, 2);
            assert_eq!(r.config.map.deferred_tree_updates, deferred);
            got.push((std::fs::read(out.join("map.bt")).unwrap(), results_but_wall_times(&out)));
        }
        for k in 1..got.len() {
            assert!(got[0].0 == got[k].0, "{} variant {k}: map.bt differs", m.name());
            assert_eq!(got[0].1, got[k].1, "{} variant {k}: result.json differs", m.name());
        }
    }
}

/// Table III's coarse planning map: the focus point and the sampling
/// method's views read a second map at `map.planning_resolution_m`, while the
/// map of record (`map.bt`) and the metrics keep the map's resolution; what
/// the methods plan on it differs from planning on the map itself.
#[test]
fn a_planning_resolution_moves_planning_and_keeps_the_map_of_record() {
    let dir = tempfile::tempdir().unwrap();
    for m in [Method::Focus, Method::Sampling] {
        let fine = small(wheeled(), m.clone(), 2, &dir.path().join(format!("{}-fine", m.name())), false);
        let out = dir.path().join(format!("{}-coarse", m.name()));
        let coarse = small_with(wheeled(), m.clone(), 2, &out, false, &["map.planning_resolution_m=0.24"]);
        check_steps(&coarse, 2);
        assert_eq!(coarse.config.map.planning_resolution_m, 0.24);
        let tree = octomap_sys::OcTree::read_binary(&out.join("map.bt")).unwrap();
        assert_eq!(tree.resolution(), 0.06, "the map of record keeps its resolution");
        assert_eq!(coarse.steps[0].coverage, fine.steps[0].coverage, "the same first view and metrics");
        assert_ne!(
            fingerprint(&coarse),
            fingerprint(&fine),
            "{}: planning on the coarse map changes nothing",
            m.name()
        );
    }
}
