//! Simulation: scene assembly (MuJoCo), objects, and the depth camera.

pub mod camera;
pub mod objects;
pub mod scan_rig;
pub mod scene;
pub mod shapenet;
