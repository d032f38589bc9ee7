#![warn(missing_docs)]
//! focusnbv: reconstruction-aware whole-body control of mobile manipulators.
//!
//! A mobile manipulator reconstructs an object with its depth camera: each
//! next-best view is chosen by the rear-side-voxel gain, and a whole-body QP
//! drives the camera there, keeping an informative focus point in view.
//!
//! The pipeline, one module per stage (sim -> map -> planning -> control -> motion -> episode -> log):
//!
//! - [`sim`]: the MuJoCo scene (robot, object, obstacles), the objects, the depth camera.
//! - [`map`]: the OctoMap fed with depth clouds, its mirror and grid.
//! - [`evaluation`]: the coverage ground truth and the metrics measured on the map.
//! - [`planning`]: the view space, RSV next-best view, the focus point and view entropy, RRT*.
//! - [`control`]: the whole-body QP controller (clarabel).
//! - [`motion`]: executes the controller on MuJoCo until a motion converges, stalls or times out.
//! - [`episode`]: the episode loop, NBV by NBV; the methods in [`episode::methods`].
//! - [`log`]: the episode's MCAP log (Foxglove schemas).
//!
//! Around it:
//!
//! - [`campaign`]: many episodes (the paper's experiments) as child processes or a Slurm job array.
//! - [`report`]: the paper's tables, curves and Bayesian comparison from a folder of episodes.
//! - [`stats`]: Kruschke's BEST on a slice sampler, with R-hat and ESS.
//! - [`goto`]: the `goto` command: drive the camera to one target.
//! - [`scan`]: the `scan` command (teleported views, no robot).
//! - [`bench`](mod@bench): the `bench` command: median timings of the hot paths, and reaching sweeps.
//! - [`config`]: camera, map and view-space parameters with the paper's defaults.
//! - [`geometry`]: the camera-frame convention, poses, smooth min / max, distances.
//! - [`robot`]: the robot descriptions and the kinematic state read from MuJoCo.
//! - [`error`]: the library's [`Error`]: bad input or runtime failure.
//! - [`provenance`]: the program's commit and results epoch, the machine, for every result.
//! - [`stop`]: Ctrl-C, SIGTERM and SIGHUP as counted stop requests.
//! - [`font`]: the text font of figures and previews.
//! - [`video`]: JPEG overview images, `--video` GIF and MP4 files.
//! - [`rng`]: the seeded random streams.
//! - [`util`]: atomic file writes, medians, order-keeping vectors.
//!
//! The architecture note is `docs/architecture.md`.

pub mod bench;
pub mod campaign;
pub mod config;
pub mod control;
pub mod episode;
pub mod error;
pub mod evaluation;
pub mod font;
pub mod geometry;
pub mod goto;
pub mod log;
pub mod map;
pub mod motion;
pub mod planning;
pub mod provenance;
pub mod report;
pub mod rng;
pub mod robot;
pub mod scan;
pub mod sim;
pub mod stats;
pub mod stop;
pub mod util;
pub mod video;

pub use error::{Error, Result};
