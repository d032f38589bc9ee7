//! Mesh import (OBJ, STL, PLY), its robustness and errors, export, and the
//! procedural library as MuJoCo and the ground truth see it.

use focusnbv::sim::objects::{self, Fit, ObjectConfig, ObjectScale, Up};

fn fit() -> Fit {
    Fit { max_radius_m: 2.5, max_height_m: 4.05, resolution_m: 0.03 }
}

/// Imports a mesh scaled to `longest` m, without the grid offset.
fn import_mesh(p: &std::path::Path, longest: f64) -> focusnbv::Result<objects::Object> {
    let cfg = ObjectConfig { scale: ObjectScale::Longest(longest), grid_offset: false, ..ObjectConfig::default() };
    objects::place(objects::import_mesh(p, Up::Z)?, &cfg, &fit())
}

fn resolve(spec: &str, _longest: f64) -> focusnbv::Result<objects::Object> {
    objects::resolve(spec, &ObjectConfig::default(), &fit())
}
use focusnbv::sim::scene::{Scene, SceneSpec};

const CUBE_OBJ: &str = "# a unit cube, 2 x 1 x 0.5 after scaling by the test\n\
v 0 0 0\nv 4 0 0\nv 4 2 0\nv 0 2 0\nv 0 0 1\nv 4 0 1\nv 4 2 1\nv 0 2 1\n\
f 1 2 3 4\nf 5/1 6/2 7/3 8/4\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf -4 -8 -5 -1\n";

#[test]
fn obj_meshes_are_scaled_centred_and_on_the_floor() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("box.obj");
    std::fs::write(&p, CUBE_OBJ).unwrap();
    let o = import_mesh(&p, 3.0).unwrap();
    let (lo, hi) = o.extent();
    assert!((hi.x - lo.x - 3.0).abs() < 1e-9, "longest side scaled to 3 m");
    assert!((hi.y - lo.y - 1.5).abs() < 1e-9 && (hi.z - 0.75).abs() < 1e-9 && lo.z.abs() < 1e-9);
    assert!((hi.x + lo.x).abs() < 1e-9 && (hi.y + lo.y).abs() < 1e-9, "centred on the axis");
    assert_eq!(o.name, "box");
    // it loads into MuJoCo as a mesh geom
    let spec = SceneSpec {
        object: &o,
        robot: None,
        obstacles: vec![],
        camera: Default::default(),
        scan_rig: true,
        robot_visuals: false,
    };
    Scene::build(&spec).unwrap();
}

fn stl_binary(tris: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        b.extend_from_slice(&[0u8; 12]);
        for v in t {
            for c in v {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        b.extend_from_slice(&[0u8; 2]);
    }
    b
}

#[test]
fn stl_meshes_binary_and_ascii() {
    let dir = tempfile::tempdir().unwrap();
    // a tetrahedron
    let v = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0]];
    let tris = [[v[0], v[2], v[1]], [v[0], v[1], v[3]], [v[1], v[2], v[3]], [v[2], v[0], v[3]]];
    let p = dir.path().join("tet.stl");
    std::fs::write(&p, stl_binary(&tris)).unwrap();
    let o = import_mesh(&p, 2.5).unwrap();
    let (lo, hi) = o.extent();
    assert!((hi.z - lo.z - 2.5).abs() < 1e-6);
    let mut ascii = String::from("solid tet\n");
    for t in &tris {
        ascii.push_str(" facet normal 0 0 0\n  outer loop\n");
        for v in t {
            ascii.push_str(&format!("   vertex {} {} {}\n", v[0], v[1], v[2]));
        }
        ascii.push_str("  endloop\n endfacet\n");
    }
    ascii.push_str("endsolid tet\n");
    let q = dir.path().join("tet_ascii.STL");
    std::fs::write(&q, ascii).unwrap();
    let oa = import_mesh(&q, 2.5).unwrap();
    assert_eq!(oa.extent(), o.extent());
    // a binary file whose header starts with "solid" (as many CAD tools write) is still binary
    let mut b = stl_binary(&tris);
    b[..11].copy_from_slice(b"solid model");
    let r = dir.path().join("cad.stl");
    std::fs::write(&r, b).unwrap();
    assert_eq!(import_mesh(&r, 2.5).unwrap().extent(), o.extent());
}

#[test]
fn missing_or_malformed_meshes_are_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nothing.stl");
    let e = resolve(missing.to_str().unwrap(), 3.0).unwrap_err();
    assert!(e.is_input() && e.to_string().contains("nothing.stl"), "{e}");
    for (name, content) in [
        ("empty.obj", "# nothing\n"),
        ("bad_vertex.obj", "v 1 two 3\n"),
        ("no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"),
        ("flat.obj", "v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n"),
        ("junk.stl", "this is not an stl file at all, not even close"),
    ] {
        let p = dir.path().join(name);
        std::fs::write(&p, content).unwrap();
        let e = import_mesh(&p, 3.0).unwrap_err();
        assert!(e.is_input() && e.to_string().contains(name), "{name}: {e}");
    }
    // the message says what and where
    for (name, says) in [("bad_vertex.obj", "line 1: 'v 1 two 3'"), ("no_faces.obj", "no faces")] {
        let e = import_mesh(&dir.path().join(name), 3.0).unwrap_err().to_string();
        assert!(e.contains(says), "{name}: {e}");
    }
}

#[test]
fn y_up_meshes_are_turned_z_up_and_diagonal_scaling_fits_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    // 4 long (x), 2 tall in y (its up), 1 deep (z)
    let p = dir.path().join("yup.obj");
    std::fs::write(&p, CUBE_OBJ).unwrap();
    let cfg =
        ObjectConfig { up: Up::Y, scale: ObjectScale::Factor(1.0), grid_offset: false, ..ObjectConfig::default() };
    let o = objects::place(objects::import_mesh(&p, Up::Y).unwrap(), &cfg, &fit()).unwrap();
    let (lo, hi) = o.extent();
    assert!((hi.z - lo.z - 2.0).abs() < 1e-9 && (hi.y - lo.y - 1.0).abs() < 1e-9, "{lo:?} {hi:?}");
    // a 5.8 m diagonal would make it 5.1 m long: shrunk to the 2.5 m radius
    let cfg = ObjectConfig { grid_offset: false, ..ObjectConfig::default() };
    let o = objects::place(objects::import_mesh(&p, Up::Z).unwrap(), &cfg, &fit()).unwrap();
    assert!((o.extreme_radius() - 2.5).abs() < 1e-9);
    // a small object reaches the 5.8 m diagonal
    let small = Fit { max_radius_m: 10.0, max_height_m: 10.0, resolution_m: 0.03 };
    let o = objects::place(objects::import_mesh(&p, Up::Z).unwrap(), &cfg, &small).unwrap();
    let (lo, hi) = o.extent();
    assert!(((hi - lo).norm() - 5.8).abs() < 1e-9);
}

#[test]
fn shapenet_folders_are_named_by_category_turned_z_up_and_listed_against_the_authors() {
    use focusnbv::sim::shapenet;
    let dir = tempfile::tempdir().unwrap();
    // v2 layout for the authors' chair, v1 for another table, a stray folder
    let chair = dir.path().join("03001627/87afe5137d675efb73418f9a8c25ad1a/models");
    let table = dir.path().join("04379243/t1");
    std::fs::create_dir_all(&chair).unwrap();
    std::fs::create_dir_all(&table).unwrap();
    std::fs::create_dir_all(dir.path().join("notes")).unwrap();
    std::fs::write(chair.join("model_normalized.obj"), CUBE_OBJ).unwrap();
    std::fs::write(table.join("model.obj"), CUBE_OBJ).unwrap();
    let all = shapenet::scan(dir.path()).unwrap();
    let names: Vec<&str> = all.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["chair/87afe5137d675efb73418f9a8c25ad1a", "table/t1"]);
    let (found, missing) = shapenet::authors(dir.path()).unwrap();
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(missing.len(), 56);
    assert!(missing.iter().any(|m| m.starts_with("airplane/")));
    // --up auto: a ShapeNet mesh is y-up, its name its category and id
    let cfg = ObjectConfig { scale: ObjectScale::Factor(1.0), grid_offset: false, ..ObjectConfig::default() };
    let o = objects::resolve(all[1].1.to_str().unwrap(), &cfg, &fit()).unwrap();
    assert_eq!(o.name, "table/t1");
    let (lo, hi) = o.extent();
    assert!((hi.z - lo.z - 2.0).abs() < 1e-9, "y became z: {lo:?} {hi:?}");
    assert!(shapenet::scan(&dir.path().join("notes")).unwrap_err().is_input());
    // a campaign takes the folder, all or the authors' list
    use focusnbv::campaign::CampaignSpec;
    let src = format!("shapenet:{}", dir.path().display());
    let spec = CampaignSpec { objects: vec![src.clone()], ..Default::default() };
    let (r, notes) = spec.resolve_with_notes().unwrap();
    assert_eq!(r.objects.len(), 2);
    assert!(notes.is_empty());
    let labels: Vec<String> = r.objects.iter().map(|o| focusnbv::campaign::spec::label(o)).collect();
    assert_eq!(labels, ["chair-87afe5137d675efb73418f9a8c25ad1a", "table-t1"]);
    let spec = CampaignSpec { objects: vec![src], list: "authors".into(), ..Default::default() };
    let (r, notes) = spec.resolve_with_notes().unwrap();
    assert_eq!(r.objects.len(), 1);
    assert!(notes[0].contains("56 of the authors' 57 objects"), "{notes:?}");
}

/// A closed cube (8 vertices, 12 triangles) as PLY text, with an optional extra element.
fn cube_ply_ascii() -> String {
    let mut s = String::from(
        "ply\nformat ascii 1.0\ncomment a cube\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n\
         element face 6\nproperty list uchar int vertex_indices\nend_header\n",
    );
    for i in 0..8 {
        s.push_str(&format!("{} {} {}\n", i & 1, (i >> 1) & 1, (i >> 2) & 1));
    }
    for f in [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
        s.push_str(&format!("4 {} {} {} {}\n", f[0], f[1], f[2], f[3]));
    }
    s
}

#[test]
fn ply_meshes_ascii_and_binary_load_like_the_others() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("cube.ply");
    std::fs::write(&p, cube_ply_ascii()).unwrap();
    let (mesh, cleaned) = focusnbv::sim::mesh_io::read(&p).unwrap();
    assert_eq!((mesh.vertices.len(), mesh.triangles.len()), (8, 12));
    assert_eq!(cleaned, Default::default());
    assert!(focusnbv::sim::procedural::signed_volume(&mesh.vertices, &mesh.triangles) > 0.99);
    // binary little endian, double coordinates, uint indices, and a normal per vertex
    let mut b = b"ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty double x\nproperty double y\n\
property double z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face 6\n\
property list uchar uint vertex_indices\nend_header\n"
        .to_vec();
    for i in 0..8u32 {
        for c in [i & 1, (i >> 1) & 1, (i >> 2) & 1] {
            b.extend_from_slice(&(c as f64).to_le_bytes());
        }
        b.extend_from_slice(&[0u8; 12]);
    }
    for f in [[0u32, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
        b.push(4);
        for i in f {
            b.extend_from_slice(&i.to_le_bytes());
        }
    }
    let q = dir.path().join("cube_bin.PLY");
    std::fs::write(&q, b).unwrap();
    let (bin, _) = focusnbv::sim::mesh_io::read(&q).unwrap();
    assert_eq!(bin, mesh);
    let o = import_mesh(&q, 2.0).unwrap();
    let spec = SceneSpec {
        object: &o,
        robot: None,
        obstacles: vec![],
        camera: Default::default(),
        scan_rig: true,
        robot_visuals: false,
    };
    Scene::build(&spec).unwrap();
    // broken PLY files name the file and what is wrong
    for (name, text, says) in [
        ("no_header.ply", "not a ply\n".to_string(), "invalid PLY"),
        ("bad_index.ply", cube_ply_ascii().replace("4 1 3 7 5", "4 1 3 7 9"), "vertex index 9 out of range"),
        (
            "no_z.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nelement face 1\n\
             property list uchar int vertex_indices\nend_header\n0 0\n1 0\n0 1\n3 0 1 2\n"
                .to_string(),
            "no numeric 'z'",
        ),
    ] {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let e = import_mesh(&p, 3.0).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains(says), "{name}: {e}");
    }
}

/// Meshes as they come: non-manifold, with degenerate and repeated faces,
/// without normals: they load (and into MuJoCo), the bad faces dropped and counted.
#[test]
fn untidy_meshes_load_with_their_bad_faces_dropped() {
    let dir = tempfile::tempdir().unwrap();
    // the cube of CUBE_OBJ plus: a fin sharing an edge with two faces (non-manifold),
    // a dangling triangle, a zero-area sliver, a repeated vertex, and two repeats of a face
    let untidy = format!(
        "{CUBE_OBJ}v 2 1 3\nv 9 9 9\nv 9 10 9\nv 10 9 9\nv 1 0 0\nv 3 0 0\n\
         f 1 2 9\nf 10 11 12\nf 1 13 14\nf 1 1 2\nf 1 2 3\nf 3 2 1\n"
    );
    let p = dir.path().join("untidy.obj");
    std::fs::write(&p, untidy).unwrap();
    let (mesh, cleaned) = focusnbv::sim::mesh_io::read(&p).unwrap();
    // vertices 13 and 14 (1 0 0, 3 0 0) belonged to the sliver only: dropped, or 14 would widen the bounds
    assert_eq!(
        cleaned,
        focusnbv::sim::mesh_io::Cleaned { degenerate: 2, duplicate: 2, unused_vertices: 2 },
        "{cleaned:?}"
    );
    assert_eq!(mesh.triangles.len(), 12 + 2);
    assert!(mesh.vertices.iter().all(|v| v.x <= 4.0 + 1e-12 || v.x >= 9.0), "the stray vertex is gone");
    let o = import_mesh(&p, 3.0).unwrap();
    let spec = SceneSpec {
        object: &o,
        robot: None,
        obstacles: vec![],
        camera: Default::default(),
        scan_rig: true,
        robot_visuals: false,
    };
    Scene::build(&spec).unwrap();
    assert!(!o.surface_samples(0.05).is_empty());
    // a mesh of nothing but degenerate faces is an error naming the file
    let p = dir.path().join("slivers.obj");
    std::fs::write(&p, "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n").unwrap();
    let e = import_mesh(&p, 3.0).unwrap_err();
    assert!(e.to_string().contains("slivers.obj") && e.to_string().contains("no triangles"), "{e}");
    // non-finite coordinates, and a face past the last vertex
    for (name, text) in
        [("nan.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), ("past.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")]
    {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let e = import_mesh(&p, 3.0).unwrap_err();
        assert!(e.is_input() && e.to_string().contains(name), "{name}: {e}");
    }
}

/// A million triangles (a binary STL of 50 MB) load and scale.
#[test]
fn a_million_triangle_mesh_loads() {
    let n = 708usize; // a wavy n x n grid: 2 (n - 1)^2 = 999 698 triangles
    let z = |i: usize, j: usize| ((i * 7 + j * 3) % 11) as f32 * 0.01;
    let mut tris = Vec::with_capacity(2 * (n - 1) * (n - 1));
    for i in 0..n - 1 {
        for j in 0..n - 1 {
            let p = |a: usize, b: usize| [a as f32 * 0.01, b as f32 * 0.01, z(a, b)];
            tris.push([p(i, j), p(i + 1, j), p(i + 1, j + 1)]);
            tris.push([p(i, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("big.stl");
    std::fs::write(&p, stl_binary(&tris)).unwrap();
    let o = import_mesh(&p, 3.0).unwrap();
    let objects::Shape::Mesh { vertices, triangles } = &o.parts[0].shape else { panic!("not a mesh") };
    assert_eq!((vertices.len(), triangles.len()), (n * n, tris.len()));
    let (lo, hi) = o.extent();
    assert!((hi.x - lo.x - 3.0).abs() < 1e-6);
}

#[test]
fn exported_meshes_read_back_as_the_same_closed_solid() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["table", "lamp/0", "car/1"] {
        let o = resolve(name, 0.0).unwrap();
        let mesh = o.to_mesh();
        let volume = focusnbv::sim::procedural::signed_volume(&mesh.vertices, &mesh.triangles);
        assert!(volume > 0.0, "{name}: every part outward, volume {volume}");
        for ext in ["obj", "stl"] {
            let p = dir.path().join(format!("out.{ext}"));
            focusnbv::sim::mesh_io::write(&p, &mesh, name).unwrap();
            let back = objects::import_mesh(&p, Up::Z).unwrap();
            let (a, b) = (o.extent(), back.extent());
            assert!((a.0 - b.0).norm() < 1e-4 && (a.1 - b.1).norm() < 1e-4, "{name}.{ext}: {a:?} vs {b:?}");
        }
    }
    // a box's mesh is its volume exactly
    let cube =
        objects::Object { name: "c".into(), parts: vec![objects::Part::cuboid([1.0, 2.0, 3.0], [1.0, 2.0, 3.0])] };
    let m = cube.to_mesh();
    assert!((focusnbv::sim::procedural::signed_volume(&m.vertices, &m.triangles) - 6.0).abs() < 1e-9);
}

/// Every library object (both instances of the 57 categories) builds into a
/// MuJoCo scene, fits the scene's limits, and has ground-truth surface voxels.
#[test]
fn every_library_object_loads_into_mujoco_and_has_a_ground_truth_surface() {
    let names = focusnbv::sim::procedural::library_names();
    assert_eq!(names.len(), 114);
    let cfg = ObjectConfig::default();
    let fit = Fit { max_radius_m: 2.5, max_height_m: 4.05, resolution_m: 0.03 };
    for name in &names {
        let o = objects::resolve(name, &cfg, &fit).unwrap();
        assert!(o.extreme_radius() <= 2.5 + 1e-9, "{name}: radius {}", o.extreme_radius());
        let (lo, hi) = o.extent();
        assert!(hi.z <= 4.05 + 1e-9 && lo.z > -0.03 - 1e-9, "{name}: z {} .. {}", lo.z, hi.z);
        let spec = SceneSpec {
            object: &o,
            robot: None,
            obstacles: vec![],
            camera: Default::default(),
            scan_rig: true,
            robot_visuals: false,
        };
        Scene::build(&spec).unwrap_or_else(|e| panic!("{name}: {e}"));
        let surface = focusnbv::evaluation::ground_truth::surface_keys(&o, 0.1, 0.0).len();
        assert!(surface > 200, "{name}: {surface} surface voxels at 0.1 m");
    }
}

/// The same name gives the same mesh on every machine: pinned hashes of the vertices.
#[test]
fn library_objects_are_pinned_by_a_hash_of_their_vertices() {
    let hash = |name: &str| {
        let mesh = objects::resolve(name, &ObjectConfig::default(), &fit()).unwrap().to_mesh();
        let mut h = objects::Fnv::new();
        for v in &mesh.vertices {
            // rounded to 1e-9 m: the same on every IEEE machine, and robust to the last bit of a libm
            h.f64s(&[(v.x * 1e9).round(), (v.y * 1e9).round(), (v.z * 1e9).round()]);
        }
        h.finish()
    };
    let pins: Vec<(String, u64)> =
        ["chair/0", "car/1", "lamp/0", "bottle/1", "airplane/0"].iter().map(|n| (n.to_string(), hash(n))).collect();
    let expected: &[(&str, u64)] = &[
        ("chair/0", 15683481486194327202),
        ("car/1", 4970474406367796026),
        ("lamp/0", 15830641256824810665),
        ("bottle/1", 3251835071181104624),
        ("airplane/0", 788463745972820854),
    ];
    for ((n, h), (en, eh)) in pins.iter().zip(expected) {
        assert_eq!((n.as_str(), *h), (*en, *eh), "{n}: its mesh changed");
    }
}

/// Every library object and built-in, pinned (vertices rounded to 1e-9 m,
/// and the triangles), so that a refactor of the generators can show it
/// changes no object: `FOCUSNBV_REPIN=1` rewrites the fixture, for a change
/// meant to move them (then bump the results epoch).
#[test]
fn every_object_is_pinned_so_a_generator_refactor_changes_none() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/object_geometry.json");
    let names: Vec<String> = ["chair", "table", "barrier", "shelf"]
        .iter()
        .map(|s| s.to_string())
        .chain(focusnbv::sim::procedural::library_names())
        .collect();
    let mut got = std::collections::BTreeMap::new();
    for name in &names {
        let mesh = objects::resolve(name, &ObjectConfig::default(), &fit()).unwrap().to_mesh();
        let mut h = objects::Fnv::new();
        for v in &mesh.vertices {
            h.f64s(&[(v.x * 1e9).round(), (v.y * 1e9).round(), (v.z * 1e9).round()]);
        }
        for t in &mesh.triangles {
            h.u64(((t[0] as u64) << 42) ^ ((t[1] as u64) << 21) ^ t[2] as u64);
        }
        got.insert(name.clone(), format!("{:016x} {} {}", h.finish(), mesh.vertices.len(), mesh.triangles.len()));
    }
    if std::env::var_os("FOCUSNBV_REPIN").is_some() {
        std::fs::write(&path, serde_json::to_string_pretty(&got).unwrap() + "\n").unwrap();
        return;
    }
    let pinned: std::collections::BTreeMap<String, String> =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let changed: Vec<&String> = names.iter().filter(|n| pinned.get(*n) != got.get(*n)).collect();
    assert!(changed.is_empty(), "objects changed (hash, vertices, triangles): {changed:?}");
    assert_eq!(pinned.len(), names.len(), "the fixture lists other objects");
}
