//! Candidate views on a vertical cylinder around the object axis (Isler et al.;
//! the paper's 200-view space): `positions` positions evenly spaced by angle
//! from +x counter-clockwise, each with five orientations in this order:
//! forward (horizontal, towards the axis), yaw -offset and +offset about the
//! world z axis, pitch up and pitch down by the offset.

use nalgebra::{Point3, Rotation3, Vector3};

use crate::config::ViewSpaceConfig;
use crate::geometry::{look_rotation, CameraPose};

/// Orientations at each position: forward, yaw -/+ offset, pitch up / down.
pub const ORIENTATIONS_PER_POSITION: usize = 5;

/// A candidate view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Index in the full view space (stable when views are removed).
    pub id: usize,
    /// The camera pose of the view.
    pub pose: CameraPose,
}

/// All candidate views of the configuration.
pub fn generate(cfg: &ViewSpaceConfig) -> Vec<View> {
    let n = cfg.positions as usize;
    let off = cfg.offset_deg.to_radians();
    let mut views = Vec::with_capacity(n * ORIENTATIONS_PER_POSITION);
    for i in 0..n {
        let th = std::f64::consts::TAU * i as f64 / n as f64;
        let position = Point3::new(cfg.radius_m * th.cos(), cfg.radius_m * th.sin(), cfg.height_m);
        let fwd = Vector3::new(-th.cos(), -th.sin(), 0.0);
        let yaw = |a: f64| Rotation3::from_axis_angle(&Vector3::z_axis(), a) * fwd;
        let pitch = |a: f64| fwd * a.cos() + Vector3::z() * a.sin();
        for dir in [fwd, yaw(-off), yaw(off), pitch(off), pitch(-off)] {
            let rotation = look_rotation(&dir, &Vector3::z());
            views.push(View { id: views.len(), pose: CameraPose { position, rotation } });
        }
    }
    views
}
