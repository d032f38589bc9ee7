//! Simulation: scene assembly (MuJoCo), objects, and the depth camera.

pub mod camera;
pub mod depth_noise;
pub mod mesh_io;
pub mod objects;
pub mod overview;
pub mod preview;
pub mod procedural;
pub mod robot_model;
pub mod scan_rig;
pub mod scene;
pub mod shapenet;
