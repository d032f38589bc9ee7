//! Campaigns: the paper's experiments as many episodes, run as child
//! processes on this machine ([`exec`]) or as a Slurm job array ([`slurm`]),
//! resumable from what their folders hold. The spec and presets are in [`spec`].
//!
//! Layout: `DIR/campaign.toml` (the resolved spec, written first), and per run
//! `DIR/runs/<variant>/<robot>/<scene>/<object>/<method>/seed-<s>/` with the
//! episode's outputs, `run.json` (the run), `episode.log` (what it printed)
//! and, when it failed, `failed.json`.

pub mod exec;
pub mod slurm;
mod spawner;
pub mod spec;

pub use exec::{Campaign, Monitor, Outcome, Progress, RunState, Status};
pub use spec::{CampaignSpec, Run, PRESETS};
