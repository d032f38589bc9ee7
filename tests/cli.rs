//! The command line: exit codes and messages for bad input, and a small scan.

use std::process::Command;

fn focusnbv(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_focusnbv"))
        .env("FOCUSNBV_CACHE_DIR", std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("cache"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn objects_list_prints_the_built_ins_and_a_library_category() {
    let (code, out, err) = focusnbv(&["objects", "list", "--category", "builtin", "--json", "--voxels"]);
    assert_eq!(code, 0, "{err}");
    let rows: serde_json::Value = serde_json::from_str(&out).unwrap();
    let names: Vec<&str> = rows.as_array().unwrap().iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(names, focusnbv::sim::objects::BUILTIN);
    for r in rows.as_array().unwrap() {
        let size: Vec<f64> = r["size_m"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        let diag = size.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!(diag > 3.0 && diag <= 5.8 + 1e-6, "{r}");
        assert!(r["surface_voxels"].as_u64().unwrap() > 1000, "{r}");
        assert!(r["triangles"].as_u64().unwrap() >= 12 && r["category"] == "builtin", "{r}");
    }
    let (code, table, err) = focusnbv(&["objects", "list", "--category", "lamp", "--voxels"]);
    assert_eq!(code, 0, "{err}");
    assert!(table.lines().next().unwrap().contains("observable"), "{table}");
    // without --voxels nothing is voxelized, and the listing says nothing of voxels
    let (code, plain, err) = focusnbv(&["objects", "list", "--category", "builtin", "--json"]);
    assert_eq!(code, 0, "{err}");
    let plain: serde_json::Value = serde_json::from_str(&plain).unwrap();
    assert!(plain
        .as_array()
        .unwrap()
        .iter()
        .all(|r| r.get("surface_voxels").is_none() && r["parts"].as_u64() > Some(0)));
    assert!(table.contains("lamp/0") && table.contains("lamp/1") && table.contains("2 objects"), "{table}");
    let (code, _, err) = focusnbv(&["objects", "list", "--category", "spaceship"]);
    assert_eq!(code, 2);
    assert!(err.contains("spaceship") && err.contains("airplane"), "{err}");
}

#[test]
fn objects_export_and_preview_write_their_files() {
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("car.obj");
    let (code, out, err) = focusnbv(&["objects", "export", "car/1", "--out", obj.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("triangles"), "{out}");
    let back = focusnbv::sim::objects::import_mesh(&obj, focusnbv::sim::objects::Up::Z).unwrap();
    let (lo, hi) = back.extent();
    // as placed: at most the 5.8 m diagonal, inside the 2.5 m radius, on the floor
    assert!((hi - lo).norm() <= 5.8 + 1e-3 && back.extreme_radius() <= 2.5 + 1e-3, "{lo} {hi}");
    assert!(lo.z > -0.031 && lo.z <= 0.0 && (hi.x + lo.x).abs() < 0.05, "{lo} {hi}");
    let png = dir.path().join("lamp.png");
    let (code, _, err) = focusnbv(&["objects", "preview", "lamp/0", "--size", "64", "--out", png.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    let (code, _, _) = focusnbv(&["objects", "preview", "lamp/0", "--columns", "3", "--out", png.to_str().unwrap()]);
    assert_eq!(code, 2, "--columns needs --all");
    let (code, _, err) =
        focusnbv(&["objects", "preview", "lamp/0", "--elevation", "120", "--out", png.to_str().unwrap()]);
    assert!(code == 2 && err.contains("--elevation 120"), "{code}: {err}");
}

#[test]
fn bad_input_exits_with_code_2_and_names_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let (code, _, err) = focusnbv(&["scan", "--object", "sofa", "--out", out]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("sofa") && err.contains("chair"), "{err}");

    let (code, _, err) = focusnbv(&["scan", "--object", "/nonexistent/bunny.obj", "--out", out]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("/nonexistent/bunny.obj"), "{err}");

    let bad = dir.path().join("broken.obj");
    std::fs::write(&bad, "v 0 0 0\nv 1 0 0\nf 1 2 9\n").unwrap();
    let (code, _, err) = focusnbv(&["scan", "--object", bad.to_str().unwrap(), "--out", out]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("broken.obj") && err.contains("line 3"), "{err}");

    for views in ["0", "201"] {
        let (code, _, err) = focusnbv(&["scan", "--object", "chair", "--views", views, "--out", out]);
        assert_eq!(code, 2, "--views {views}: {err}");
        assert!(err.contains("--views") && err.contains("200"), "{err}");
    }
    let (code, _, err) = focusnbv(&["scan", "--object", "chair", "--views", "many", "--out", out]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("many"), "{err}");

    let (code, _, err) = focusnbv(&["scan", "--object", "chair", "--resolution", "0", "--out", out]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("resolution"), "{err}");
}

#[test]
fn scan_writes_a_readable_map_and_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("scan");
    let (code, stdout, err) = focusnbv(&[
        "scan",
        "--object",
        "table",
        "--views",
        "3",
        "--resolution",
        "0.06",
        "--width",
        "96",
        "--height",
        "72",
        "--gt-width",
        "96",
        "--gt-height",
        "72",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("coverage"), "{stdout}");
    let tree = octomap_sys::OcTree::read_binary(&out.join("map.bt")).unwrap();
    assert!((tree.resolution() - 0.06).abs() < 1e-12);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("scan.json")).unwrap()).unwrap();
    assert_eq!(report["complete"], true);
    let steps = report["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 3);
    for s in steps {
        for k in ["coverage", "entropy", "covered_volume_m3", "integrate_ms", "render_ms"] {
            assert!(s[k].as_f64().unwrap().is_finite(), "{k}");
        }
    }
    let c = report["coverage"].as_f64().unwrap();
    assert!(c > 0.0 && c <= 1.0);
}

/// `--jobs 0` would run nothing: it is refused before anything starts.
#[test]
fn a_campaign_with_no_jobs_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c");
    let (code, _, err) = focusnbv(&["campaign", "--preset", "table2", "--out", out.to_str().unwrap(), "--jobs", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--jobs") && err.contains("0"), "{err}");
    assert!(!out.exists(), "nothing written");
}

/// The settings of a tiny episode: a coarse map, a small image, few views.
const TINY: [&str; 7] = [
    "map.resolution_m=0.06",
    "camera.width=96",
    "camera.height=74",
    "views.positions=20",
    "motion.time_limit_s=30",
    "gt.scan_width=160",
    "gt.scan_height=120",
];

/// A 4-NBV episode of the barrier with the [`TINY`] settings, into `out`.
fn tiny_episode(out: &std::path::Path) -> Vec<String> {
    let mut args: Vec<String> =
        ["episode", "--robot", "wheeled", "--object", "barrier", "--method", "no_path", "--nbvs", "4"]
            .map(String::from)
            .to_vec();
    for s in TINY {
        args.extend(["--set".to_string(), s.to_string()]);
    }
    args.extend(["--out".to_string(), out.display().to_string()]);
    args
}

/// SIGHUP (a closed terminal) and SIGTERM stop an episode as Ctrl-C does:
/// its finished steps, map and log stay written.
#[test]
fn a_hangup_stops_an_episode_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ep");
    let args = tiny_episode(&out);
    let child = Command::new(env!("CARGO_BIN_EXE_focusnbv"))
        .env("FOCUSNBV_CACHE_DIR", std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("cache"))
        .args(&args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let steps = |out: &std::path::Path| {
        std::fs::read_to_string(out.join("result.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .map_or(0, |v| v["steps"].as_array().map_or(0, |s| s.len()))
    };
    let t0 = std::time::Instant::now();
    while steps(&out) < 2 {
        assert!(t0.elapsed().as_secs() < 240, "no first NBV in 240 s");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(Command::new("kill").args(["-HUP", &child.id().to_string()]).status().unwrap().success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("episode stopped") && err.contains("interrupted"), "{err}");
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    assert_eq!(r["complete"], false);
    assert!((2..5).contains(&r["steps"].as_array().unwrap().len()), "{r}");
    octomap_sys::OcTree::read_binary(&out.join("map.bt")).expect("the map of the finished steps");
    assert!(std::fs::metadata(out.join("episode.mcap")).unwrap().len() > 0);
}

/// A request during the set-up (here the ground truth's reference scan at
/// its full 640 x 480 with an empty cache, tens of seconds) stops it at
/// once (Slurm's KillWait is 30 s), and nothing is written.
#[test]
fn a_termination_request_stops_the_set_up_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ep");
    let mut args = tiny_episode(&out);
    args.extend(["--set", "gt.scan_width=640", "--set", "gt.scan_height=480"].map(String::from));
    let child = Command::new(env!("CARGO_BIN_EXE_focusnbv"))
        .env("FOCUSNBV_CACHE_DIR", dir.path().join("empty-cache"))
        .args(&args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1000));
    assert!(Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap().success());
    let t0 = std::time::Instant::now();
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(t0.elapsed().as_secs_f64() < 3.0, "exited {:.1} s after the request", t0.elapsed().as_secs_f64());
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("set-up") && err.contains("nothing was written"), "{err}");
    assert!(!out.exists(), "no output folder");
}

/// `goto --video` with the camera following the robot writes a GIF of the
/// motion; `scene` writes the MJCF and its meshes.
#[test]
fn goto_makes_a_video_following_the_robot_and_scene_writes_mjcf() {
    let dir = tempfile::tempdir().unwrap();
    let gif = dir.path().join("goto.gif");
    let (code, out, err) = focusnbv(&[
        "goto",
        "--robot",
        "wheeled",
        "--target",
        "1.2,0.4,1.0",
        "--direction",
        "-1,0,0",
        "--time-limit",
        "6",
        "--set",
        "log.overview=\"follow\"",
        "--set",
        "log.overview_width=96",
        "--set",
        "log.overview_height=72",
        "--video",
        gif.to_str().unwrap(),
        "--out",
        dir.path().join("goto").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("goto.gif") && out.contains("frames"), "{out}");
    let mut d = gif::DecodeOptions::new().read_info(std::fs::File::open(&gif).unwrap()).unwrap();
    assert_eq!((d.width(), d.height()), (96, 72));
    let mut frames = 0;
    while d.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    assert!(frames >= 2, "{frames} frames");
    let scene = dir.path().join("scene");
    let (code, out, err) =
        focusnbv(&["scene", "--robot", "b1_z1", "--object", "lamp/0", "--out", scene.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("scene.xml"), "{out}");
    let xml = std::fs::read_to_string(scene.join("scene.xml")).unwrap();
    assert!(xml.contains("<key name=\"start\""), "{}", &xml[..200.min(xml.len())]);
    mujoco_rs::prelude::MjModel::from_xml(scene.join("scene.xml")).expect("MuJoCo loads the exported scene");
}

/// Unmounts its filesystem when dropped (also when the test fails).
struct Mounted(std::path::PathBuf);
impl Drop for Mounted {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

/// An output disk that fills: the episode ends with an error naming the
/// file and the cause once, its finished steps stay readable, and no
/// half-written or temporary file is left. Needs root to mount a 150 kB
/// tmpfs (skipped, saying so, where that is not allowed).
#[test]
fn a_full_output_disk_ends_an_episode_with_a_clear_error_and_readable_steps() {
    let dir = tempfile::tempdir().unwrap();
    let fs = dir.path().join("small");
    std::fs::create_dir_all(&fs).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=150k", "tmpfs", fs.to_str().unwrap()])
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        eprintln!("skipped: cannot mount a tmpfs here (needs root)");
        return;
    }
    let _guard = Mounted(fs.clone());
    let out = fs.join("ep");
    let args = tiny_episode(&out);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, _, err) = focusnbv(&args);
    assert_eq!(code, 1, "{err}");
    assert_eq!(err.matches("No space left on device").count(), 1, "the cause once: {err}");
    assert!(
        ["result.json", "map.bt", "episode.mcap", "steps.csv"].iter().any(|f| err.contains(&format!("/ep/{f}:"))),
        "the error names the user's file, not a temporary: {err}"
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    assert_eq!(r["complete"], false);
    assert!(!r["steps"].as_array().unwrap().is_empty());
    if out.join("map.bt").exists() {
        octomap_sys::OcTree::read_binary(&out.join("map.bt")).expect("a map.bt that is there is whole");
    }
    for e in std::fs::read_dir(&out).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.ends_with(".tmp"), "{name} left behind");
    }
}

/// Bad input found before anything ran: exit 2, the value named, no output
/// folder, and no "what was done is in DIR" (nothing was).
#[test]
fn an_episode_with_bad_input_exits_2_and_creates_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ep");
    let (code, _, err) = focusnbv(&[
        "episode",
        "--robot",
        "wheeled",
        "--object",
        "nonexistent",
        "--method",
        "focus",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("nonexistent") && !err.contains("what was done"), "{err}");
    assert!(!out.exists(), "no output folder for an episode that never started");

    let (code, _, err) = focusnbv(&[
        "episode",
        "--robot",
        "wheeled",
        "--object",
        "chair",
        "--method",
        "focus",
        "--set",
        "nbvs=-1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("nbvs"), "{err}");
    assert!(!out.exists());
}

/// What stderr holds when it is not a terminal (a log file, Slurm's output):
/// whole lines, no progress redrawn with carriage returns, nothing printed
/// by OctoMap's writer.
#[test]
fn an_episode_writes_lines_when_stderr_is_not_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ep");
    let args = tiny_episode(&out);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, _, err) = focusnbv(&args);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains('\r'), "{err:?}");
    assert!(err.is_empty() || err.ends_with('\n'), "{err:?}");
    assert!(!err.contains("done.") && !err.contains("Writing"), "OctoMap's debug prints: {err:?}");
}

/// Names the program does not know are input errors that name them.
#[test]
fn unknown_names_in_flags_and_specs_exit_2_and_say_what_is_expected() {
    let dir = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let table5 = root.join("results/table5");
    let (code, _, err) = focusnbv(&[
        "report",
        table5.to_str().unwrap(),
        "--methods",
        "focus,no-path",
        "--out",
        dir.path().join("r").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no-path") && err.contains("they hold"), "names the unknown one and what there is: {err}");

    let obj = dir.path().join("chair.obj");
    let (code, _, err) =
        focusnbv(&["objects", "export", "chair", "--object-scale", "bogus:2", "--out", obj.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--object-scale") && err.contains("bogus:2") && !err.contains("--set"), "{err}");

    let spec = dir.path().join("spec.toml");
    std::fs::write(&spec, "objects = [\"builtin:chair\"]\nmethods = [\"no_path\"]\nnbvs = 1\n").unwrap();
    let (code, _, err) = focusnbv(&["campaign", spec.to_str().unwrap(), "--print"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("nbvs") && err.contains("sets"), "says where an episode setting goes: {err}");
}

/// A finished campaign has nothing to submit: no empty `#SBATCH --array=`.
#[test]
fn a_finished_campaign_submits_no_empty_job_array() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("spec.toml");
    let sets: Vec<String> = std::iter::once("nbvs=1").chain(TINY).map(|s| format!("{s:?}")).collect();
    std::fs::write(
        &spec,
        format!(
            "objects = [\"builtin:barrier\"]\nmethods = [\"no_path\"]\nlog = \"none\"\nsets = [{}]\n",
            sets.join(", ")
        ),
    )
    .unwrap();
    let out = dir.path().join("c");
    let (code, _, err) = focusnbv(&["campaign", spec.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "1"]);
    assert_eq!(code, 0, "{err}");
    let (code, stdout, err) =
        focusnbv(&["campaign", spec.to_str().unwrap(), "--out", out.to_str().unwrap(), "--slurm", "--dry-run"]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("nothing to submit"), "{stdout}");
    assert!(!out.join("slurm").exists(), "no batch script");
}

/// `objects preview --all` into a log: a progress line every 10 objects and
/// the last, no carriage returns.
#[test]
fn a_preview_of_the_library_reports_progress_in_lines_when_not_on_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("all.png");
    let (code, _, err) = focusnbv(&["objects", "preview", "--all", "--size", "24", "--out", png.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains('\r') && err.ends_with('\n'), "{err:?}");
    let lines: Vec<&str> = err.lines().collect();
    assert!(lines.len() >= 11 && lines.last() == Some(&"rendered 114 of 114"), "{lines:?}");
}
