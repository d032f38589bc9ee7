//! Seeing an episode: the overview camera in the log and in a `--video`
//! GIF (the results unchanged by it), the Foxglove layout's topics in real
//! episodes' logs, and the exported scene loaded and stepped by MuJoCo's
//! own Python package. Small settings, as in `tests/episode.rs`.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::AtomicBool;

use focusnbv::episode::{self, EpisodeOptions, EpisodeResult, LoadedConfig, Method, Quiet};

mod common;
use common::{b1_z1, result_without_wall_times, small_options, wheeled};

fn options(method: Method, out: &Path, extra: &[&str], video: Option<PathBuf>) -> EpisodeOptions {
    let sets: Vec<String> = ["nbvs=2"].iter().chain(extra).map(|s| s.to_string()).collect();
    EpisodeOptions { video, ..small_options(wheeled(), method, out, &sets) }
}

fn run(opts: &EpisodeOptions) -> EpisodeResult {
    episode::run(opts, &mut Quiet, &AtomicBool::new(false)).unwrap()
}

/// `result.json` without wall times and the log's settings.
fn results(dir: &Path) -> serde_json::Value {
    result_without_wall_times(dir, &[&["config", "log"]])
}

/// Topic -> (schema, messages, the payloads of the first few).
fn channels(mcap_file: &Path) -> std::collections::BTreeMap<String, (String, usize, Vec<Vec<u8>>)> {
    let bytes = std::fs::read(mcap_file).unwrap();
    let mut out = std::collections::BTreeMap::<String, (String, usize, Vec<Vec<u8>>)>::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let schema = m.channel.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default();
        let e = out.entry(m.channel.topic.clone()).or_insert((schema, 0, vec![]));
        e.1 += 1;
        if e.2.len() < 3 {
            e.2.push(m.data.to_vec());
        }
    }
    out
}

/// Width and height of a baseline JPEG (its SOF0 segment), None if it is not one.
fn jpeg_size(b: &[u8]) -> Option<(u16, u16)> {
    if !(b.starts_with(&[0xFF, 0xD8]) && b.ends_with(&[0xFF, 0xD9])) {
        return None;
    }
    let mut i = 2;
    while i + 9 < b.len() {
        if b[i] != 0xFF {
            return None;
        }
        let (marker, len) = (b[i + 1], u16::from_be_bytes([b[i + 2], b[i + 3]]) as usize);
        if marker == 0xC0 {
            return Some((u16::from_be_bytes([b[i + 7], b[i + 8]]), u16::from_be_bytes([b[i + 5], b[i + 6]])));
        }
        i += 2 + len;
    }
    None
}

/// The JPEG inside a foxglove.CompressedImage message (protobuf field 2, bytes).
fn image_data(msg: &[u8]) -> Vec<u8> {
    let mut i = 0;
    let varint = |i: &mut usize| {
        let mut v = 0u64;
        let mut s = 0;
        loop {
            let b = msg[*i];
            *i += 1;
            v |= ((b & 0x7f) as u64) << s;
            if b & 0x80 == 0 {
                return v;
            }
            s += 7;
        }
    };
    while i < msg.len() {
        let key = varint(&mut i);
        match key & 7 {
            2 => {
                let n = varint(&mut i) as usize;
                if key >> 3 == 2 {
                    return msg[i..i + n].to_vec();
                }
                i += n;
            }
            0 => {
                varint(&mut i);
            }
            _ => panic!("unexpected protobuf wire type in {key}"),
        }
    }
    panic!("no data field")
}

#[test]
fn the_overview_camera_fills_the_log_and_a_gif_and_changes_no_result() {
    let dir = tempfile::tempdir().unwrap();
    let (plain, seen) = (dir.path().join("plain"), dir.path().join("seen"));
    let gif = dir.path().join("episode.gif");
    run(&options(Method::Focus, &plain, &["log.overview=\"off\""], None));
    let t0 = std::time::Instant::now();
    let r =
        run(&options(Method::Focus, &seen, &["log.overview_width=160", "log.overview_height=120"], Some(gif.clone())));
    eprintln!("with the overview camera and a GIF: {:.1} s", t0.elapsed().as_secs_f64());
    // the same episode: every metric, the map byte for byte
    assert_eq!(results(&plain), results(&seen));
    assert_eq!(std::fs::read(plain.join("map.bt")).unwrap(), std::fs::read(seen.join("map.bt")).unwrap());
    // one JPEG a simulated second on /camera/overview, none without it
    assert!(!channels(&plain.join("episode.mcap")).contains_key(focusnbv::log::topics::OVERVIEW));
    let ch = channels(&seen.join("episode.mcap"));
    let (schema, n, first) = &ch[focusnbv::log::topics::OVERVIEW];
    assert_eq!(schema, "foxglove.CompressedImage");
    let expected = r.t_exec_s.floor() as usize;
    assert!(n.abs_diff(expected) <= 2 + r.steps.len(), "{n} images in {:.1} s simulated", r.t_exec_s);
    for m in first {
        assert_eq!(jpeg_size(&image_data(m)), Some((160, 120)));
    }
    // the GIF: one frame per image (unchanged ones merged), 10x real time
    let v = r.video.as_ref().expect("video stats");
    assert_eq!(v.frames, *n);
    assert!((v.duration_s - *n as f64 / 10.0).abs() < 1e-9);
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::Indexed);
    let mut d = opts.read_info(std::fs::File::open(&gif).unwrap()).unwrap();
    assert_eq!((d.width(), d.height()), (160, 120));
    let (mut frames, mut cs) = (0, 0u64);
    while let Some(f) = d.read_next_frame().unwrap() {
        frames += 1;
        cs += f.delay as u64;
    }
    assert!(frames >= 2 && frames <= *n, "{frames} GIF frames for {n} images");
    assert!(cs.abs_diff((*n as u64) * 10) <= 1, "{cs} cs for {n} frames at 10 fps");
}

#[test]
fn every_topic_the_foxglove_layout_shows_is_in_real_episode_logs() {
    let dir = tempfile::tempdir().unwrap();
    let mut seen = BTreeSet::new();
    for (m, name) in [(Method::Focus, "focus"), (Method::Sampling, "sampling")] {
        let out = dir.path().join(name);
        run(&options(m, &out, &["log.overview_width=96", "log.overview_height=72"], None));
        seen.extend(channels(&out.join("episode.mcap")).into_keys());
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let o = Command::new("python3")
        .arg(root.join("scripts/layout_topics.py"))
        .arg(root.join("foxglove/layout.json"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let wanted: BTreeSet<String> = String::from_utf8_lossy(&o.stdout).lines().map(str::to_string).collect();
    assert!(wanted.len() >= 8, "{wanted:?}");
    let missing: Vec<&String> = wanted.difference(&seen).collect();
    assert!(missing.is_empty(), "the layout names {missing:?}, not in the logs' {seen:?}");
}

#[test]
fn an_mp4_needs_ffmpeg_and_says_which_package() {
    let dir = tempfile::tempdir().unwrap();
    let has_ffmpeg = Command::new("ffmpeg").arg("-version").output().is_ok_and(|o| o.status.success());
    let r = focusnbv::video::Video::create(&dir.path().join("v.mp4"), 64, 48, 10.0);
    match (has_ffmpeg, r) {
        (false, Err(e)) => {
            assert!(e.is_input() && e.to_string().contains("apt-get install ffmpeg"), "{e}");
        }
        (true, Ok(mut v)) => {
            let img = focusnbv::sim::preview::Rgb { width: 64, height: 48, pixels: vec![128; 64 * 48 * 3] };
            for _ in 0..5 {
                v.push(&img).unwrap();
            }
            assert!(v.finish().unwrap().bytes > 0);
        }
        (has, r) => panic!("ffmpeg installed: {has}, but {:?}", r.err()),
    }
    let e = focusnbv::video::Video::create(&dir.path().join("v.avi"), 64, 48, 10.0).err().unwrap();
    assert!(e.to_string().contains(".gif or .mp4"), "{e}");
    // yuv420p halves the chroma: an odd size is refused before ffmpeg would fail on it
    let e = focusnbv::video::Video::create(&dir.path().join("v.mp4"), 65, 48, 10.0).err().unwrap();
    assert!(e.is_input() && e.to_string().contains("even"), "{e}");
    // a GIF plays at most 50 frames a second; images at least a control period apart
    for sets in
        [["log.video_speed=100", "log.overview_period_s=1"], ["log.video_speed=1", "log.overview_period_s=0.05"]]
    {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let e = LoadedConfig::load(None, &sets).and_then(|c| c.for_robot(&wheeled())).err().unwrap();
        assert!(e.to_string().contains("log."), "{e}");
    }
}

/// A video is written beside its name and moved into place when finished: one
/// given up (an error on the way) leaves nothing, not a truncated file.
#[test]
fn a_video_is_in_place_only_once_finished() {
    let dir = tempfile::tempdir().unwrap();
    let img = focusnbv::sim::preview::Rgb { width: 64, height: 48, pixels: vec![128; 64 * 48 * 3] };
    let p = dir.path().join("v.gif");
    let names = || {
        let mut n: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        n.sort();
        n
    };
    let mut v = focusnbv::video::Video::create(&p, 64, 48, 10.0).unwrap();
    v.push(&img).unwrap();
    assert!(!p.exists());
    drop(v);
    assert!(names().is_empty(), "{:?}", names());
    let mut v = focusnbv::video::Video::create(&p, 64, 48, 10.0).unwrap();
    for _ in 0..3 {
        v.push(&img).unwrap();
    }
    assert!(v.finish().unwrap().bytes > 0);
    assert_eq!(names(), ["v.gif"]);
}

/// The Python interpreter with the `mujoco` package (`make setup` makes
/// `.venv`), or None.
fn mujoco_python() -> Option<PathBuf> {
    let p = std::env::var_os("FOCUSNBV_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python"));
    let ok = Command::new(&p).args(["-c", "import mujoco"]).output().is_ok_and(|o| o.status.success());
    ok.then_some(p)
}

#[test]
fn an_exported_scene_loads_and_steps_in_mujocos_python_package() {
    let Some(python) = mujoco_python() else {
        // `make test` sets this: there the package must be there
        assert!(std::env::var_os("FOCUSNBV_REQUIRE_PYTHON").is_none(), "no .venv with mujoco (make setup)");
        eprintln!("skipped: no Python with the mujoco package (make setup makes .venv)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    for (robot, object, scene) in [(wheeled(), "table", "cluttered"), (b1_z1(), "airplane/0", "free")] {
        let mut opts = options(Method::Focus, &dir.path().join("ep"), &[], None);
        opts.robot = robot.clone();
        opts.object = object.into();
        opts.scene = scene.into();
        opts.config = LoadedConfig::load(None, &[]).unwrap().for_robot(&robot).unwrap().config;
        let out = dir.path().join(format!("{}-{}", robot.name, object.replace('/', "-")));
        let path = episode::export_scene(&opts, &out).unwrap();
        // the scene the episode itself runs in, the robot at home
        let own = episode::EpisodeScene::build(&opts).unwrap();
        let model = &own.scene.model;
        let names = |kind, n: usize| -> Vec<String> {
            (0..n).map(|i| model.id_to_name(kind, i).unwrap_or_default().to_string()).collect()
        };
        let bodies = names(mujoco_rs::prelude::MjtObjBase::mjOBJ_BODY, model.ffi().nbody as usize);
        let geoms = names(mujoco_rs::prelude::MjtObjBase::mjOBJ_GEOM, model.ffi().ngeom as usize);
        let script = r#"
import json, sys, mujoco, numpy as np
m = mujoco.MjModel.from_xml_path(sys.argv[1])
d = mujoco.MjData(m)
mujoco.mj_resetDataKeyframe(m, d, mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "start"))
q0 = d.qpos.copy()
for _ in range(200):
    mujoco.mj_step(m, d)
names = lambda kind, n: [mujoco.mj_id2name(m, kind, i) or "" for i in range(n)]
print(json.dumps({"bodies": names(mujoco.mjtObj.mjOBJ_BODY, m.nbody), "geoms": names(mujoco.mjtObj.mjOBJ_GEOM, m.ngeom),
                  "cameras": names(mujoco.mjtObj.mjOBJ_CAMERA, m.ncam), "meshes": m.nmesh, "time": d.time,
                  "finite": bool(np.isfinite(d.qpos).all()), "start_moved": float(np.abs(q0).max()),
                  "start": q0.tolist(), "geom_size": m.geom_size.flatten().tolist(), "body_mass": m.body_mass.tolist()}))
"#;
        let o = Command::new(&python).args(["-c", script]).arg(&path).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let strings = |k: &str| -> Vec<String> {
            v[k].as_array().unwrap().iter().map(|s| s.as_str().unwrap().to_string()).collect()
        };
        assert_eq!(strings("bodies"), bodies, "{object}");
        assert_eq!(strings("geoms"), geoms, "{object}");
        let floats = |k: &str| -> Vec<f64> { v[k].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect() };
        let close =
            |a: &[f64], b: &[f64], tol: f64| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol);
        // the keyframe is the episode's start; geoms and masses are the episode's
        assert!(close(&floats("start"), own.scene.data.qpos(), 1e-12), "{object}: start qpos");
        // SAFETY: the model's arrays have ngeom x 3 and nbody entries
        let (sizes, masses) = unsafe {
            let f = model.ffi();
            (
                std::slice::from_raw_parts(f.geom_size, 3 * f.ngeom as usize).to_vec(),
                std::slice::from_raw_parts(f.body_mass, f.nbody as usize).to_vec(),
            )
        };
        // the robot's model is saved by MuJoCo's XML writer, which writes 6
        // significant digits (a capsule's fromto becomes its size and pose)
        let relative = |a: &[f64], b: &[f64]| {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-5 * y.abs().max(1e-3))
        };
        assert!(relative(&floats("geom_size"), &sizes), "{object}: geom sizes");
        assert!(relative(&floats("body_mass"), &masses), "{object}: body masses");
        // the robot's depth camera: the model's own, or the one focusnbv adds
        assert!(strings("cameras").contains(&robot.camera_name().to_string()), "{:?}", strings("cameras"));
        assert!(v["finite"].as_bool().unwrap() && (v["time"].as_f64().unwrap() - 1.0).abs() < 1e-6, "{v}");
        // the keyframe holds the robot at home, not at the model's zero
        assert!(v["start_moved"].as_f64().unwrap() > 0.1, "{v}");
        let meshes = std::fs::read_dir(&out)
            .unwrap()
            .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "obj"));
        // the object's meshes are written beside scene.xml, one file each; a
        // robot's own (robot.xml) stay where its model has them, by absolute path
        let object_meshes = std::fs::read_to_string(&path).unwrap().matches("<mesh ").count();
        assert_eq!(meshes.count(), object_meshes, "one file per object mesh");
        let robot_meshes = std::fs::read_to_string(out.join("robot.xml")).unwrap().matches("<mesh ").count();
        assert_eq!((object_meshes + robot_meshes) as u64, v["meshes"].as_u64().unwrap(), "the model's meshes");
        assert!(geoms.iter().any(|g| g.starts_with("object_")));
    }
}
