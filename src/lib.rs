//! focusnbv: reconstruction-aware whole-body control of mobile manipulators.
//!
//! The pipeline, one module per stage: [`sim`] (MuJoCo scene, objects, depth
//! camera) -> [`map`] (OctoMap and metrics) -> [`planning`] (view space) ->
//! [`scan`] and [`bench`] drive them. Geometry shared by stages is in
//! [`geometry`], parameters in [`config`].

pub mod bench;
pub mod campaign;
pub mod config;
pub mod control;
pub mod episode;
pub mod error;
pub mod geometry;
pub mod goto;
pub mod log;
pub mod map;
pub mod motion;
pub mod planning;
pub mod robot;
pub mod scan;
pub mod sim;
pub mod util;

pub use error::{Error, Result};

/// mimalloc replaces malloc for the whole process (its `override` feature):
/// OctoMap allocates a node per voxel, and glibc's allocator was a tenth of
/// the integration time.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;
