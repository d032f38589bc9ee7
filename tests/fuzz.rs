//! Seeded mutation fuzzing of every parser a user's file or value reaches:
//! OBJ, STL (ASCII and binary), PLY (ASCII and binary), configuration TOML,
//! `--set` values, campaign specs and scene files (`.bt` files are fuzzed in
//! `sys/octomap-sys/tests/edges.rs`). Each case is a valid input with a few
//! random edits; the parser must return a value that holds up (finite
//! vertices, indices in range, finite obstacles) or an error that names the
//! file, and never panic.

mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use focusnbv::campaign::CampaignSpec;
use focusnbv::episode::LoadedConfig;
use focusnbv::sim::mesh_io;
use focusnbv::sim::scene::{load_obstacles, Obstacle};

/// Cases per parser (each a fresh mutation of one of its seeds).
const CASES: usize = 2000;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545F4914F6CDD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Tokens that parsers trip on: numbers at their limits, separators, keywords.
const DICT: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e308",
    "-1e308",
    "4294967296",
    "99999999999999999999",
    "1e-320",
    "\n",
    " ",
    "/",
    "//",
    "#",
    "=",
    "[",
    "]",
    "{",
    "}",
    "\"",
    ",",
    ".",
    "-",
    "f ",
    "v ",
    "vertex",
    "face",
    "element",
    "property",
    "list",
    "uchar",
    "int",
    "float",
    "end_header",
    "solid",
    "facet",
    "endloop",
    "outer loop",
    "true",
    "\u{0}",
    "\u{feff}",
    "é",
];

fn mutate(rng: &mut Rng, seed: &[u8]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let len = b.len();
        match rng.below(8) {
            0 if len > 0 => {
                let i = rng.below(len);
                b[i] ^= 1 << rng.below(8);
            }
            1 if len > 0 => {
                let i = rng.below(len);
                b[i] = rng.next() as u8;
            }
            2 if len > 0 => {
                let i = rng.below(len);
                let n = 1 + rng.below(16.min(len - i));
                b.drain(i..i + n);
            }
            3 if len > 0 => {
                let i = rng.below(len);
                let n = 1 + rng.below(32.min(len - i));
                let piece: Vec<u8> = b[i..i + n].to_vec();
                let at = rng.below(len);
                b.splice(at..at, piece);
            }
            4 => {
                let at = rng.below(len + 1);
                let t = DICT[rng.below(DICT.len())].as_bytes();
                b.splice(at..at, t.iter().copied());
            }
            5 => b.truncate(rng.below(len + 1)),
            6 => {
                // a number replaced by a token at its limits
                let digits: Vec<usize> = (0..len).filter(|&i| b[i].is_ascii_digit()).collect();
                if !digits.is_empty() {
                    let i = digits[rng.below(digits.len())];
                    let mut j = i;
                    while j < len && (b[j].is_ascii_digit() || b[j] == b'.') {
                        j += 1;
                    }
                    let t = DICT[rng.below(9)].as_bytes();
                    b.splice(i..j, t.iter().copied());
                }
            }
            _ => {
                // a 4-byte field (binary formats' counts and floats) set to an extreme
                if len >= 4 {
                    let i = rng.below(len - 3);
                    let v: u32 = [0, u32::MAX, 0x7fc0_0000, 0x7f80_0000, 0x8000_0000, 1 << 31 | 7][rng.below(6)];
                    b[i..i + 4].copy_from_slice(&v.to_le_bytes());
                }
            }
        }
    }
    b
}

/// Runs `parse` on `CASES` mutations of each seed written to `dir/name`;
/// `check` sees each value (Ok) and each error's message (Err). Returns (ok, err).
fn fuzz(name: &str, seeds: &[Vec<u8>], seed: u64, parse: impl FnMut(&Path) -> Result<(), String>) -> (usize, usize) {
    fuzz_n(name, seeds, seed, CASES, parse)
}

/// [`fuzz`] with `per_seed` cases a seed.
fn fuzz_n(
    name: &str,
    seeds: &[Vec<u8>],
    seed: u64,
    per_seed: usize,
    mut parse: impl FnMut(&Path) -> Result<(), String>,
) -> (usize, usize) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    let mut rng = Rng(seed);
    let (mut ok, mut err) = (0, 0);
    for s in seeds {
        std::fs::write(&path, s).unwrap();
        assert_eq!(parse(&path), Ok(()), "{name}: a seed is valid");
    }
    let cases = per_seed * seeds.len();
    for case in 0..cases {
        let bytes = mutate(&mut rng, &seeds[case % seeds.len()]);
        std::fs::write(&path, &bytes).unwrap();
        match catch_unwind(AssertUnwindSafe(|| parse(&path))) {
            Ok(Ok(())) => ok += 1,
            Ok(Err(m)) => {
                assert!(!m.is_empty());
                err += 1;
            }
            Err(_) => panic!("{name}: case {case} panicked on {:?}", String::from_utf8_lossy(&bytes)),
        }
    }
    eprintln!("{name}: {cases} cases ({} seeds), {ok} parsed, {err} refused", seeds.len());
    (ok, err)
}

/// An error that must name the file it is about.
fn names_file(e: focusnbv::Error, path: &Path) -> String {
    let m = e.to_string();
    let name = path.file_name().unwrap().to_string_lossy().into_owned();
    assert!(m.contains(&name), "the error does not name {name}: {m}");
    m
}

fn check_mesh(path: &Path) -> Result<(), String> {
    match mesh_io::read(path) {
        Ok((m, _)) => {
            assert!(!m.triangles.is_empty(), "a mesh without triangles was accepted");
            assert!(m.vertices.iter().all(|v| v.coords.iter().all(|c| c.is_finite())), "a vertex is not finite");
            let n = m.vertices.len() as u32;
            assert!(m.triangles.iter().flatten().all(|&i| i < n), "an index out of range");
            Ok(())
        }
        Err(e) => Err(names_file(e, path)),
    }
}

fn cube() -> mesh_io::Mesh {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("cube.obj");
    let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
               f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
    std::fs::write(&p, obj).unwrap();
    mesh_io::read(&p).unwrap().0
}

#[test]
fn mesh_files_parse_or_name_the_file_never_panic() {
    let m = cube();
    let dir = tempfile::tempdir().unwrap();
    let written = |name: &str| {
        let p = dir.path().join(name);
        mesh_io::write(&p, &m, "fuzz seed").unwrap();
        std::fs::read(p).unwrap()
    };
    let obj = written("seed.obj");
    let stl_binary = written("seed.stl");
    let mut stl_ascii = String::from("solid cube\n");
    let mut ply_ascii = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
         element face {}\nproperty list uchar int vertex_indices\nend_header\n",
        m.vertices.len(),
        m.triangles.len()
    );
    let mut ply_binary = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\nproperty float y\n\
         property float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        m.vertices.len(),
        m.triangles.len()
    )
    .into_bytes();
    for v in &m.vertices {
        ply_ascii += &format!("{} {} {}\n", v.x, v.y, v.z);
        for c in [v.x, v.y, v.z] {
            ply_binary.extend((c as f32).to_le_bytes());
        }
    }
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.vertices[i as usize]);
        stl_ascii += &format!(
            "facet normal 0 0 0\nouter loop\nvertex {} {} {}\nvertex {} {} {}\nvertex {} {} {}\nendloop\nendfacet\n",
            a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z
        );
        ply_ascii += &format!("3 {} {} {}\n", t[0], t[1], t[2]);
        ply_binary.push(3);
        for i in t {
            ply_binary.extend((*i as i32).to_le_bytes());
        }
    }
    stl_ascii += "endsolid cube\n";
    let mut total_err = 0;
    for (name, seeds, seed) in [
        ("case.obj", vec![obj], 1),
        ("case.stl", vec![stl_binary, stl_ascii.into_bytes()], 2),
        ("case.ply", vec![ply_ascii.into_bytes(), ply_binary], 3),
    ] {
        let (ok, err) = fuzz(name, &seeds, seed, check_mesh);
        assert!(ok > 0 && err > 0, "{name}: {ok} parsed, {err} refused: the mutations reach both outcomes");
        total_err += err;
    }
    assert!(total_err > 1000);
}

fn finite_obstacle(o: &Obstacle) -> bool {
    match o {
        Obstacle::Box { center, half, yaw_rad } => {
            center.iter().chain(half.iter()).all(|v| v.is_finite()) && yaw_rad.is_finite()
        }
        Obstacle::Cylinder { center_xy, radius, height } => {
            center_xy.iter().all(|v| v.is_finite()) && radius.is_finite() && height.is_finite()
        }
    }
}

#[test]
fn scene_files_parse_to_finite_obstacles_or_name_the_file() {
    let seed = "[[box]]\ncenter = [1.5, 0.5]\nsize = [0.4, 0.3, 0.8]\nyaw_deg = 30.0\n\n\
                [[cylinder]]\ncenter = [-1.2, 0.7]\nradius = 0.2\nheight = 1.1\n";
    let (ok, err) = fuzz("case.toml", &[seed.as_bytes().to_vec()], 4, |p| match load_obstacles(p.to_str().unwrap()) {
        Ok(obs) => {
            assert!(obs.iter().all(finite_obstacle), "{obs:?}");
            Ok(())
        }
        Err(e) => Err(names_file(e, p)),
    });
    assert!(ok > 0 && err > 0);
}

#[test]
fn configuration_files_and_set_values_parse_or_say_what_is_wrong() {
    let seed = "nbvs = 6\nseed = 3\n\n[camera]\nwidth = 320\nheight = 240\nmax_range_m = 4.5\n\n\
                [map]\nresolution_m = 0.05\n\n[motion]\ntime_limit_s = 40.0\n";
    let spec = &*wheeled();
    let (ok, err) = fuzz("case.toml", &[seed.as_bytes().to_vec()], 5, |p| {
        match LoadedConfig::load(Some(p), &[]).and_then(|c| c.for_robot(spec)) {
            Ok(_) => Ok(()),
            // every value the file gives is the file's: named by the file (and the key)
            Err(e) => Err(names_file(e, p)),
        }
    });
    assert!(ok > 0 && err > 0);
    // --set values: each a mutation of a valid one
    let sets =
        ["camera.width=320", "map.resolution_m=0.05", "nbvs=4", "motion.time_limit_s=30.5", "views.positions=20"];
    let mut rng = Rng(6);
    let (mut ok, mut err) = (0, 0);
    for case in 0..CASES {
        let s = String::from_utf8_lossy(&mutate(&mut rng, sets[case % sets.len()].as_bytes())).into_owned();
        match catch_unwind(|| LoadedConfig::load(None, std::slice::from_ref(&s)).and_then(|c| c.for_robot(spec))) {
            Ok(Ok(_)) => ok += 1,
            Ok(Err(e)) => {
                assert!(!e.to_string().is_empty());
                err += 1;
            }
            Err(_) => panic!("--set {s:?} panicked"),
        }
    }
    eprintln!("--set: {CASES} cases, {ok} parsed, {err} refused");
    assert!(ok > 0 && err > 0);
}

#[test]
fn campaign_specs_parse_or_name_the_file() {
    let seed = "robots = [\"wheeled\"]\nobjects = [\"builtin:table,barrier\"]\nmethods = [\"focus\", \"no_path\"]\n\
                scenes = [\"free\"]\nseeds = [0, 1]\nsets = [\"nbvs=2\", \"camera.width=96\"]\nlog = \"light\"\n";
    let (ok, err) = fuzz("case.toml", &[seed.as_bytes().to_vec()], 7, |p| match CampaignSpec::load_resolved(p) {
        Ok((r, _)) => {
            let _ = r.runs();
            Ok(())
        }
        Err(e) => Err(names_file(e, p)),
    });
    assert!(ok > 0 && err > 0);
}

/// Found by the fuzzer above: an infinite or NaN yaw, radius or height was accepted;
/// and by reading the steering's grid: obstacles far away or huge.
#[test]
fn scene_values_at_their_limits_are_refused_with_the_entry_named() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("limits.toml");
    for (entry, what) in [
        ("[[box]]\ncenter = [1.5, 0.5]\nsize = [0.4, 0.3, 0.8]\nyaw_deg = -inf\n", "box 0"),
        ("[[box]]\ncenter = [1.5, 0.5]\nsize = [0.4, 0.3, 0.8]\nyaw_deg = nan\n", "box 0"),
        ("[[cylinder]]\ncenter = [-1.2, 0.7]\nradius = inf\nheight = 1.1\n", "cylinder 0"),
        ("[[cylinder]]\ncenter = [-1.2, 0.7]\nradius = 0.2\nheight = inf\n", "cylinder 0"),
        // far away or huge: the steering's grid would span it (gigabytes at 5 cm a cell)
        ("[[box]]\ncenter = [2000.0, 2000.0]\nsize = [0.4, 0.3, 0.8]\nyaw_deg = 0.0\n", "within 50 m"),
        ("[[box]]\ncenter = [1.5, 0.5]\nsize = [400.0, 0.3, 0.8]\nyaw_deg = 0.0\n", "box 0"),
        ("[[cylinder]]\ncenter = [-1.2, 1e7]\nradius = 0.2\nheight = 1.1\n", "cylinder 0"),
    ] {
        std::fs::write(&p, entry).unwrap();
        let e = load_obstacles(p.to_str().unwrap()).unwrap_err().to_string();
        assert!(e.contains("limits.toml") && e.contains(what), "{e}");
    }
}

fn wheeled() -> focusnbv::robot::RobotRef {
    focusnbv::robot::RobotSpec::load("wheeled").unwrap()
}

#[test]
fn robot_descriptions_load_or_name_the_file() {
    // the docs' robot and the built-in B1 + Z1 (a model with an attached arm), their models by absolute path
    let models = tempfile::tempdir().unwrap();
    let tiny = models.path().join("tiny_robot.xml");
    std::fs::write(&tiny, common::robots_docs_block("<!-- tiny_robot.xml -->")).unwrap();
    let docs = common::robots_docs_block("# tiny_robot.toml").replace("\"tiny_robot.xml\"", &format!("{:?}", tiny));
    let root = env!("CARGO_MANIFEST_DIR");
    let legged = std::fs::read_to_string(format!("{root}/models/robots/b1_z1.toml"))
        .unwrap()
        .replace("\"../thirdparty/", &format!("\"{root}/models/thirdparty/"));
    let camera = focusnbv::config::CameraConfig::default();
    let (ok, err) = fuzz("robot.toml", &[docs.into_bytes(), legged.into_bytes()], 7, |p| {
        let spec = match focusnbv::robot::RobotSpec::from_file(p) {
            Ok(s) => std::sync::Arc::new(s),
            Err(e) => return Err(names_file(e, p)),
        };
        match focusnbv::motion::robot_scene(&spec, &[], camera, None) {
            Ok(_) => Ok(()),
            // what the model refuses names the description too
            Err(e) => Err(names_file(e, p)),
        }
    });
    assert!(ok > 0 && err > 0, "{ok} accepted, {err} refused");
}

/// The paper's B1 + Z1 description (an attached model, a floating base, the
/// gait's servos) mutated: read, then assembled with MuJoCo's model-editing
/// API (not compiled: its meshes would take a second a case). Either is an
/// error naming the file, never a panic.
#[test]
fn composed_robot_descriptions_assemble_or_name_the_file() {
    let builtin = focusnbv::robot::description::builtin_dir();
    let b1_z1 = std::fs::read_to_string(builtin.join("b1_z1.toml"))
        .unwrap()
        .replace("\"../thirdparty/", &format!("\"{}/../thirdparty/", builtin.display()));
    let mut fuzzed = 0;
    let (ok, err) = fuzz_n("robot.toml", &[b1_z1.into_bytes()], 11, CASES / 4, |p| {
        let spec = focusnbv::robot::RobotSpec::from_file(p).map_err(|e| names_file(e, p))?;
        fuzzed += 1;
        match focusnbv::sim::robot_model::robot_spec(&spec, 45.0, false) {
            Ok(_) => Ok(()),
            Err(e) => Err(names_file(e, p)),
        }
    });
    assert!(ok > 0 && err > 0 && fuzzed > ok, "{ok} assembled, {err} refused, {fuzzed} read");
}
