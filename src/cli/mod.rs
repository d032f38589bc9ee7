//! The command line: the top-level parser, one module per command (its
//! arguments, its handler, its output) and the dispatch between them.

use clap::{Parser, Subcommand};

mod bench;
mod campaign;
mod common;
mod config;
mod episode;
mod goto;
mod objects;
mod report;
mod robot;
mod scan;
mod scene;

#[derive(Parser)]
#[command(
    name = "focusnbv",
    version,
    about = "Reconstruction-aware whole-body control of mobile manipulators (MuJoCo + OctoMap)"
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The paper's tables, curves and Bayesian comparison from a campaign or
    /// any folder of episodes: writes report.md, report.html, summary.csv,
    /// summary.json and figures/ into --out (default DIR/report).
    Report(report::ReportArgs),
    /// Run the paper's experiments: many episodes, in parallel, resumable,
    /// on this machine or as a Slurm job array (`campaign SPEC.toml --out DIR`,
    /// `campaign --preset table2 --out DIR`, `campaign status DIR`).
    Campaign(campaign::CampaignArgs),
    /// Teleport the camera to candidate views, integrate one depth frame at
    /// each; writes DIR/map.bt and DIR/scan.json.
    Scan(scan::ScanArgs),
    /// Drive a robot's camera to a target position and direction; writes DIR/goto.json.
    Goto(goto::GotoArgs),
    /// Reconstruct an object: NBVs by RSV, motion by the method; writes
    /// DIR/result.json, steps.csv, map.bt and episode.mcap.
    Episode(episode::EpisodeArgs),
    /// Write an episode's scene as MJCF with its meshes (for MuJoCo's own
    /// tools) without running it.
    Scene(scene::SceneArgs),
    /// Print the episode configuration of a profile (TOML).
    Config(config::ConfigArgs),
    /// The object library: list, export, preview.
    Objects(objects::ObjectsArgs),
    /// The robots: list the built-ins, check a description against its
    /// model, propose collision spheres from a model's geoms.
    Robot(robot::RobotArgs),
    /// Benchmarks of the hot paths (medians in milliseconds).
    Bench(bench::BenchArgs),
}

/// Runs the parsed command.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Report(args) => report::run(args),
        Command::Campaign(args) => campaign::run(args),
        Command::Scan(args) => scan::run(args),
        Command::Goto(args) => goto::run(args),
        Command::Episode(args) => episode::run(args),
        Command::Scene(args) => scene::run(args),
        Command::Config(args) => config::run(args),
        Command::Objects(args) => objects::run(args),
        Command::Robot(args) => robot::run(args),
        Command::Bench(args) => bench::run(args),
    }
}

/// docs/commands.md's flag reference, generated from these definitions so
/// that it cannot drift from them: every command's `--help`, in the order
/// `focusnbv --help` lists them.
#[cfg(test)]
mod reference {
    use clap::CommandFactory;

    const BEGIN: &str = "<!-- begin: generated from the clap definitions by src/cli/mod.rs; FOCUSNBV_REPIN=1 cargo test --release --bin focusnbv rewrites it -->\n";
    const END: &str = "<!-- end: generated -->\n";

    fn section(cmd: &mut clap::Command, out: &mut String) {
        let name = cmd.get_bin_name().unwrap_or(cmd.get_name()).to_string();
        out.push_str(&format!("### `{name}`\n\n```text\n"));
        out.push_str(cmd.render_help().to_string().trim_end());
        out.push_str("\n```\n\n");
        for sub in cmd.get_subcommands_mut() {
            if sub.get_name() != "help" {
                section(sub, out);
            }
        }
    }

    fn generated() -> String {
        let mut cli = super::Cli::command();
        cli.build();
        let mut out = String::new();
        for sub in cli.get_subcommands_mut() {
            if sub.get_name() != "help" {
                section(sub, &mut out);
            }
        }
        out.trim_end().to_string() + "\n"
    }

    #[test]
    fn the_command_reference_matches_the_definitions() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/commands.md");
        let doc = std::fs::read_to_string(&path).expect("docs/commands.md");
        let (head, rest) = doc.split_once(BEGIN).expect("docs/commands.md has the generated section's first line");
        let (_, tail) = rest.split_once(END).expect("docs/commands.md has the generated section's last line");
        let want = format!("{head}{BEGIN}{}{END}{tail}", generated());
        if std::env::var_os("FOCUSNBV_REPIN").is_some() {
            std::fs::write(&path, &want).expect("write docs/commands.md");
        } else {
            assert!(
                doc == want,
                "docs/commands.md's flag reference differs from the clap definitions: \
                 rewrite it with FOCUSNBV_REPIN=1 cargo test --release --bin focusnbv"
            );
        }
    }
}
