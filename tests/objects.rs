//! Mesh import (OBJ, STL) and its errors.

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
    let spec = SceneSpec { object: &o, robot: None, obstacles: vec![], camera: Default::default(), scan_rig: true };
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
