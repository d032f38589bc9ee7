//! The view-space generator against the authors' 200 views (reference data).

use focusnbv::config::ViewSpaceConfig;
use focusnbv::planning::view_space::generate;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

#[test]
fn matches_the_reference_view_space() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/view_space_200.txt")).unwrap();
    let views = generate(&ViewSpaceConfig::default());
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 200);
    assert_eq!(views.len(), 200);
    for (v, r) in views.iter().zip(&rows) {
        let p = v.pose.position;
        assert!((p.x - r[0]).abs() < 1e-9 && (p.y - r[1]).abs() < 1e-9 && (p.z - r[2]).abs() < 1e-9, "view {}", v.id);
        // reference: optical axis is the local +z of its rotation
        let q = UnitQuaternion::from_quaternion(Quaternion::new(r[3], r[4], r[5], r[6]));
        let axis_ref = q * Vector3::z();
        assert!((v.pose.optical_axis() - axis_ref).norm() < 1e-9, "view {} axis", v.id);
        // and its local +y is image up: ours too (MuJoCo cameras: +y up)
        let up_ref = q * Vector3::y();
        assert!((v.pose.rotation * Vector3::y() - up_ref).norm() < 1e-9, "view {} up", v.id);
    }
}

#[test]
fn the_view_space_is_configurable() {
    let cfg = ViewSpaceConfig { positions: 8, radius_m: 2.0, height_m: 0.8, offset_deg: 20.0 };
    let views = generate(&cfg);
    assert_eq!(views.len(), 40);
    for v in &views {
        let p = v.pose.position;
        assert!((p.x.hypot(p.y) - 2.0).abs() < 1e-12 && (p.z - 0.8).abs() < 1e-12);
        let horizontal = Vector3::new(-p.x, -p.y, 0.0).normalize();
        let angle = v.pose.optical_axis().dot(&horizontal).clamp(-1.0, 1.0).acos().to_degrees();
        assert!(angle < 1e-6 || (angle - 20.0).abs() < 1e-6, "view {}: {angle} deg off the axis", v.id);
    }
}
