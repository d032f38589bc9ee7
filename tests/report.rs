//! Reports from folders of episodes: the tables' numbers, pairing by object,
//! the messages for what is missing or odd, and every output file. The
//! episodes are written here with known metrics (no simulation needed).

use std::path::Path;
use std::process::Command;

use serde_json::json;

/// Writes an episode whose coverage rises linearly to `final_cov` over `nbvs` steps.
fn episode(dir: &Path, object: &str, method: &str, final_cov: f64, t_exec: f64, config: serde_json::Value) {
    let nbvs = config["nbvs"].as_u64().unwrap() as usize;
    let steps: Vec<serde_json::Value> = (0..=nbvs)
        .map(|k| {
            let f = k as f64 / nbvs as f64;
            json!({"nbv": k, "coverage": final_cov * f, "entropy": 1000.0 * (1.0 - 0.5 * f),
                   "t_comp_s": if k == 0 { 0.0 } else { 0.1 }, "t_exec_s": if k == 0 { 0.0 } else { t_exec },
                   "occupied": 10, "free": 90, "unknown": 900})
        })
        .collect();
    let d = dir.join(format!("{object}_{method}"));
    std::fs::create_dir_all(&d).unwrap();
    let r = json!({"robot": "wheeled", "object": object, "method": method, "seed": 0, "scene": "free",
                   "complete": true, "steps": steps, "config": config});
    std::fs::write(d.join("result.json"), r.to_string()).unwrap();
}

fn report(dir: &Path, extra: &[&str]) -> (i32, String) {
    let mut args = vec!["report", dir.to_str().unwrap(), "--draws", "1000"];
    args.extend_from_slice(extra);
    let o = Command::new(env!("CARGO_BIN_EXE_focusnbv")).args(&args).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr)),
    )
}

#[test]
fn tables_pair_objects_and_the_comparison_finds_a_clear_difference() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = json!({"nbvs": 4, "map": {"resolution_m": 0.03}, "seed": 0});
    for i in 0..12 {
        let obj = format!("obj{i}");
        let wobble = 0.01 * ((i * 7 % 5) as f64 - 2.0);
        episode(dir.path(), &obj, "focus", 0.9 + wobble, 10.0, cfg.clone());
        episode(dir.path(), &obj, "no_path", 0.8 + 0.5 * wobble, 8.0, cfg.clone());
    }
    // an object only one method has: left out of the tables, and said so
    episode(dir.path(), "lonely", "focus", 0.5, 10.0, cfg.clone());
    let (code, out) = report(dir.path(), &[]);
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("12 paired objects"), "{out}");
    assert!(out.contains("lonely seed 0: no usable episode of no_path"), "{out}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("report/summary.json")).unwrap()).unwrap();
    let g = &s["groups"][0];
    let rows = g["rows"].as_array().unwrap();
    let focus = rows.iter().find(|r| r["method"] == "focus").unwrap();
    let cov = focus["metrics"]["coverage"].as_array().unwrap();
    assert!((cov[0].as_f64().unwrap() - 0.9).abs() < 0.005, "{cov:?}");
    // T_total over NBVs 1..4: 4 x (10 + 0.1)
    assert!((focus["metrics"]["t_total"][0].as_f64().unwrap() - 40.4).abs() < 1e-9);
    // AUC of a linear rise to c over 4 steps: c / 2
    assert!((focus["metrics"]["auc"][0].as_f64().unwrap() - 0.45).abs() < 0.003);
    let c = g["comparisons"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["metric"] == "coverage" && c["method"] == "focus")
        .unwrap();
    assert_eq!(c["against"], "no_path");
    assert_eq!(c["result"]["verdict"], "different", "{c}");
    assert!((c["result"]["median"].as_f64().unwrap() - 0.1).abs() < 0.01);
    assert!(c["result"]["rhat"].as_array().unwrap().iter().all(|r| r.as_f64().unwrap() < 1.05));
    for f in [
        "report.md",
        "report.html",
        "summary.csv",
        "figures/curves_default_wheeled_free.svg",
        "figures/curves_default_wheeled_free.png",
        "figures/posteriors_default_wheeled_free.png",
        "figures/coverage_default_wheeled_free.svg",
    ] {
        assert!(dir.path().join("report").join(f).exists(), "{f}");
    }
    let md = std::fs::read_to_string(dir.path().join("report/report.md")).unwrap();
    assert!(
        md.contains("| focus | 12 | **0.89") || md.contains("| focus | 12 | **0.90"),
        "the best coverage is bold: {md}"
    );
    let html = std::fs::read_to_string(dir.path().join("report/report.html")).unwrap();
    assert!(html.contains("<svg") && !html.contains("<?xml"), "figures inline");
    let csv = std::fs::read_to_string(dir.path().join("report/summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3);
}

#[test]
fn odd_folders_give_messages_not_panics() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out) = report(dir.path(), &[]);
    assert_eq!(code, 2);
    assert!(out.contains("no result.json"), "{out}");
    // a folder whose only result.json is cut short: the file and the parse error are named
    let cut = tempfile::tempdir().unwrap();
    episode(cut.path(), "a", "focus", 0.9, 10.0, json!({"nbvs": 2, "map": {"resolution_m": 0.03}}));
    let f = cut.path().join("a_focus/result.json");
    let text = std::fs::read_to_string(&f).unwrap();
    std::fs::write(&f, &text[..text.len() / 2]).unwrap();
    let (code, out) = report(cut.path(), &[]);
    assert_eq!(code, 2, "{out}");
    assert!(out.contains("a_focus/result.json") && out.contains("EOF"), "{out}");
    let cfg = json!({"nbvs": 2, "map": {"resolution_m": 0.03}});
    // one method, one object, a NaN, mixed settings
    episode(dir.path(), "a", "focus", 0.9, 10.0, cfg.clone());
    episode(dir.path(), "b", "focus", 0.8, 10.0, json!({"nbvs": 2, "map": {"resolution_m": 0.05}}));
    let bad = dir.path().join("c_focus/result.json");
    episode(dir.path(), "c", "focus", 0.8, 10.0, cfg.clone());
    let text = std::fs::read_to_string(&bad).unwrap().replacen("\"coverage\":0.0", "\"coverage\":null", 1);
    std::fs::write(&bad, text).unwrap();
    let (code, out) = report(dir.path(), &[]);
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("only one method (focus)"), "{out}");
    assert!(out.contains("map.resolution_m differ"), "{out}");
    assert!(out.contains("field 'coverage' is not a number"), "{out}");
    // a baseline nobody ran
    episode(dir.path(), "a", "sampling", 0.9, 10.0, cfg.clone());
    let (_, out) = report(dir.path(), &["--baseline", "no_path"]);
    assert!(out.contains("no no_path episodes"), "{out}");
    // the NBV past the episodes' end
    let (_, out) = report(dir.path(), &["--nbv", "5"]);
    assert!(out.contains("fewer than NBV 5"), "{out}");
}

/// Writes an episode with a per-step T_comp and the program that made it.
fn episode_by(dir: &Path, object: &str, method: &str, t_comp: f64, program: serde_json::Value) {
    let steps: Vec<serde_json::Value> = (0..=3)
        .map(|k| {
            json!({"nbv": k, "coverage": 0.2 * k as f64, "entropy": 1000.0 - 10.0 * k as f64,
                   "t_comp_s": if k == 0 { 0.0 } else { t_comp }, "t_exec_s": if k == 0 { 0.0 } else { 10.0 },
                   "occupied": 10, "free": 90, "unknown": 900})
        })
        .collect();
    let d = dir.join(format!("{object}_{method}"));
    std::fs::create_dir_all(&d).unwrap();
    let r = json!({"robot": "wheeled", "object": object, "method": method, "seed": 0, "scene": "free",
                   "complete": true, "steps": steps, "config": {"nbvs": 3}, "program": program});
    std::fs::write(d.join("result.json"), r.to_string()).unwrap();
}

/// T_comp is compared as the paper states it, a factor (BEST on the paired
/// log ratio), and not at all against a method that plans nothing; each
/// group says which commits computed it and flags mixed results epochs.
#[test]
fn t_comp_is_a_factor_and_groups_name_their_commits() {
    let dir = tempfile::tempdir().unwrap();
    let program = |commit: &str, epoch: u32| json!({"version": "0.1.0", "commit": commit.repeat(40), "dirty": false, "results_epoch": epoch});
    for i in 0..10 {
        let obj = format!("obj{i}");
        let wobble = 1.0 + 0.05 * ((i * 7 % 5) as f64 - 2.0);
        let commit = if i < 5 { "a" } else { "b" };
        episode_by(dir.path(), &obj, "focus", 0.1 * wobble, program(commit, 1));
        episode_by(dir.path(), &obj, "sampling", 1.0, program(commit, 1));
        episode_by(dir.path(), &obj, "no_path", 0.0, program(commit, 1));
    }
    let (code, out) = report(dir.path(), &[]);
    assert_eq!(code, 0, "{out}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("report/summary.json")).unwrap()).unwrap();
    let g = &s["groups"][0];
    let tc = g["comparisons"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["metric"] == "t_comp" && c["method"] == "focus" && c["against"] == "sampling")
        .unwrap();
    assert_eq!(tc["ratio"], true);
    // focus plans in a tenth of sampling's time: ln(0.1) = -2.30
    let median = tc["result"]["median"].as_f64().unwrap();
    assert!((median.exp() - 0.1).abs() < 0.01, "factor {}", median.exp());
    assert_eq!(tc["result"]["verdict"], "different");
    let notes: Vec<&str> = g["notes"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
    assert!(notes.iter().any(|n| n.contains("T_comp of focus against no_path") && n.contains("no ratio")), "{notes:?}");
    assert!(!notes.iter().any(|n| n.contains("epochs")), "{notes:?}");
    let md = std::fs::read_to_string(dir.path().join("report/report.md")).unwrap();
    assert!(md.contains("computed by commits aaaaaaaaaa (15 episodes), bbbbbbbbbb (15 episodes)."), "{md}");
    assert!(!md.contains("processor"), "no result records one: {md}");
    assert!(md.contains("| focus / sampling | T_comp | ×0.1"), "{md}");
    // a run of another results epoch in the group is flagged
    episode_by(dir.path(), "obj0", "focus", 0.1, program("c", 2));
    let (_, out) = report(dir.path(), &[]);
    assert!(out.contains("mixed results epochs in focus's episodes: epoch 1 (9), epoch 2 (1)"), "{out}");
    assert!(!out.contains("of different results epochs"), "{out}");
    // each method of one epoch, the methods of two: said, without the warning
    for i in 1..10 {
        episode_by(dir.path(), &format!("obj{i}"), "focus", 0.1, program("c", 2));
    }
    let (_, out) = report(dir.path(), &[]);
    assert!(!out.contains("mixed results epochs"), "{out}");
    assert!(out.contains("of different results epochs: focus epoch 2, no_path epoch 1, sampling epoch 1"), "{out}");
    for i in 1..10 {
        let wobble = 1.0 + 0.05 * ((i * 7 % 5) as f64 - 2.0);
        episode_by(dir.path(), &format!("obj{i}"), "focus", 0.1 * wobble, program(if i < 5 { "a" } else { "b" }, 1));
    }
    assert!(!out.contains("processors"), "{out}");
    // episodes that say their processor: one processor is no note, two are
    let with_cpu = |d: &Path, cpu: &str| {
        let f = d.join("result.json");
        let mut r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&f).unwrap()).unwrap();
        r["machine"] = json!({"host": "h", "cores": 2, "cpu": cpu});
        std::fs::write(&f, r.to_string()).unwrap();
    };
    for i in 0..10 {
        with_cpu(&dir.path().join(format!("obj{i}_focus")), "A");
    }
    let (_, out) = report(dir.path(), &[]);
    assert!(!out.contains("processors"), "{out}");
    let md = std::fs::read_to_string(dir.path().join("report/report.md")).unwrap();
    assert!(md.contains("(1 episodes) on processor A (10 episodes)."), "{md}");
    with_cpu(&dir.path().join("obj3_sampling"), "B");
    let (_, out) = report(dir.path(), &[]);
    assert!(out.contains("episodes of this group ran on 2 processors: A (10), B (1)"), "{out}");
}

/// Table IV's report reads two campaign folders as one, keeping the methods asked for.
#[test]
fn a_report_reads_several_folders_and_keeps_the_methods_asked_for() {
    let (t2, t4) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let cfg = json!({"nbvs": 4, "map": {"resolution_m": 0.03}, "seed": 0});
    for i in 0..6 {
        let obj = format!("obj{i}");
        episode(t2.path(), &obj, "focus", 0.9, 10.0, cfg.clone());
        episode(t2.path(), &obj, "sampling", 0.9, 12.0, cfg.clone());
        episode(t2.path(), &obj, "no_path", 0.8, 8.0, cfg.clone());
        episode(t4.path(), &obj, "only_visibility", 0.82, 8.0, cfg.clone());
    }
    let out = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_focusnbv"))
        .args(["report", t2.path().to_str().unwrap(), t4.path().to_str().unwrap(), "--draws", "1000"])
        .args(["--methods", "focus,only_visibility,no_path", "--out", out.path().to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("summary.json")).unwrap()).unwrap();
    let methods: Vec<&str> =
        s["groups"][0]["rows"].as_array().unwrap().iter().map(|r| r["method"].as_str().unwrap()).collect();
    assert_eq!(methods, ["focus", "no_path", "only_visibility"]);
    assert_eq!(s["groups"][0]["paired"].as_array().unwrap().len(), 6);
}

/// Accuracy is a column (and a curve) of a group whose episodes all record
/// it, absent from a group of older results; `--objects-of` keeps the
/// objects of one folder (the noise campaign's, of Table II's runs).
#[test]
fn accuracy_is_a_column_where_every_episode_has_it_and_objects_of_filters() {
    let (old, noisy) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let cfg = json!({"nbvs": 4, "map": {"resolution_m": 0.03}, "seed": 0});
    for i in 0..8 {
        let obj = format!("obj{i}");
        episode(old.path(), &obj, "focus", 0.9, 10.0, cfg.clone());
        episode(old.path(), &obj, "no_path", 0.8, 8.0, cfg.clone());
        if i >= 5 {
            continue;
        }
        // the noisy folder: objects 0..5, variant tof, accuracy per step
        for (method, acc) in [("focus", 0.9), ("no_path", 0.95)] {
            episode(noisy.path(), &obj, method, 0.85, 9.0, cfg.clone());
            let d = noisy.path().join(format!("{obj}_{method}"));
            let mut r: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(d.join("result.json")).unwrap()).unwrap();
            for s in r["steps"].as_array_mut().unwrap() {
                s["accuracy"] = json!(acc);
            }
            std::fs::write(d.join("result.json"), r.to_string()).unwrap();
            std::fs::write(d.join("run.json"), json!({"variant": "tof"}).to_string()).unwrap();
        }
    }
    let out = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_focusnbv"))
        .args(["report", old.path().to_str().unwrap(), noisy.path().to_str().unwrap(), "--draws", "1000"])
        .args(["--objects-of", noisy.path().to_str().unwrap(), "--out", out.path().to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("summary.json")).unwrap()).unwrap();
    let group = |v: &str| s["groups"].as_array().unwrap().iter().find(|g| g["key"]["variant"] == v).unwrap().clone();
    let (ideal, tof) = (group("default"), group("tof"));
    // the old folder's 8 objects cut to the noisy folder's 5
    assert_eq!(ideal["paired"].as_array().unwrap().len(), 5);
    assert!(ideal["rows"][0]["metrics"].get("accuracy").is_none(), "{}", ideal["rows"][0]);
    assert!(ideal["rows"][0].get("accuracy_curve").is_none());
    let focus = tof["rows"].as_array().unwrap().iter().find(|r| r["method"] == "focus").unwrap();
    assert!((focus["metrics"]["accuracy"][0].as_f64().unwrap() - 0.9).abs() < 1e-12);
    assert_eq!(focus["accuracy_curve"].as_array().unwrap().len(), 5);
    let md = std::fs::read_to_string(out.path().join("report.md")).unwrap();
    let tables: Vec<&str> = md.lines().filter(|l| l.starts_with("| method")).collect();
    assert_eq!(tables.len(), 2, "{md}");
    assert_eq!(tables.iter().filter(|l| l.contains("accuracy")).count(), 1, "only tof's table: {tables:?}");
    assert!(
        md.contains("| no_path | 5 |") && md.contains("**0.9500 ± 0.0000** |\n"),
        "the higher accuracy is the best: {md}"
    );
    let csv = std::fs::read_to_string(out.path().join("summary.csv")).unwrap();
    assert!(csv.lines().next().unwrap().ends_with("accuracy_mean,accuracy_sd"), "{csv}");
    // a folder with no episodes is an error that names it
    let empty = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_focusnbv"))
        .args(["report", old.path().to_str().unwrap(), "--objects-of", empty.path().to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("--objects-of") && err.contains("no result.json"), "{err}");
}

/// `--objects-of` takes a campaign spec file too: Table III's stated subset
/// (scripts/table3_subset.toml) cut from the whole library's runs; a spec
/// that does not load is an error naming the option and the file.
#[test]
fn objects_of_a_spec_file_keeps_the_objects_it_names() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = json!({"nbvs": 4, "map": {"resolution_m": 0.03}, "seed": 0});
    // airplane/0 and bag/0 are in the subset, bus/1 and chair/1 are not
    for obj in ["airplane/0", "bag/0", "bus/1", "chair/1"] {
        episode(dir.path(), obj, "focus", 0.9, 10.0, cfg.clone());
        episode(dir.path(), obj, "no_path", 0.8, 8.0, cfg.clone());
    }
    let subset = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/table3_subset.toml");
    let out = tempfile::tempdir().unwrap();
    let (code, text) = report(dir.path(), &["--objects-of", subset, "--out", out.path().to_str().unwrap()]);
    assert_eq!(code, 0, "{text}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("summary.json")).unwrap()).unwrap();
    let paired: Vec<&str> = s["groups"][0]["paired"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_str().or_else(|| p["object"].as_str()).unwrap())
        .collect();
    assert_eq!(paired.len(), 2, "{paired:?}");
    assert!(paired.iter().all(|p| p.starts_with("airplane/0") || p.starts_with("bag/0")), "{paired:?}");
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "objects = [\"no_such_object/7\"]\n").unwrap();
    let (code, text) = report(dir.path(), &["--objects-of", bad.to_str().unwrap()]);
    assert!(code != 0 && text.contains("--objects-of") && text.contains("bad.toml"), "{text}");
}
