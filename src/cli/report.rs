//! `focusnbv report`: the paper's tables, curves and Bayesian comparison from
//! campaign or episode folders.

use std::path::PathBuf;

#[derive(clap::Args)]
pub struct ReportArgs {
    /// Campaign folders or any folders with episodes' result.json files
    /// (several are read as one: Table IV takes focus and no_path from
    /// Table II's campaign).
    #[arg(required = true, num_args = 1..)]
    dirs: Vec<PathBuf>,
    /// Where the report goes (default: the first folder's report/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Only these methods (comma-separated; default: every method found).
    #[arg(long, value_delimiter = ',')]
    methods: Vec<String>,
    /// Only the objects that this folder has episodes of, or that this
    /// campaign spec file names (e.g. Table II's ideal-camera runs of the
    /// noise campaign's objects; Table III's stated subset,
    /// scripts/table3_subset.toml).
    #[arg(long, value_name = "DIR|SPEC")]
    objects_of: Option<PathBuf>,
    /// The NBV the tables are read at (default: the episodes' NBV count).
    #[arg(long)]
    nbv: Option<usize>,
    /// The method the others are compared with.
    #[arg(long, default_value = "no_path")]
    baseline: String,
    /// MCMC: chains, and draws kept per chain (after 1000 warm-up draws).
    #[arg(long, default_value_t = 4)]
    chains: usize,
    #[arg(long, default_value_t = 5000)]
    draws: usize,
    /// MCMC seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

pub fn run(args: ReportArgs) -> anyhow::Result<()> {
    let ReportArgs { dirs, out, methods, objects_of, nbv, baseline, chains, draws, seed } = args;
    if chains < 2 || draws < 100 {
        return Err(focusnbv::Error::Input("--chains must be >= 2 and --draws >= 100 (R-hat needs them)".into()).into());
    }
    let out = out.unwrap_or_else(|| dirs[0].join("report"));
    let opts = focusnbv::report::ReportOptions {
        nbv,
        baseline,
        methods,
        objects_of,
        sampler: focusnbv::stats::mcmc::SamplerConfig { chains, draws, seed, ..Default::default() },
    };
    let w = focusnbv::report::write(&dirs, &out, &opts)?;
    print!("{}", w.terminal);
    for p in &w.problems {
        println!("left out: {p}");
    }
    println!(
        "analysis {:.1} s; wrote {}/{{report.md, report.html, summary.csv, summary.json, figures/}}",
        w.took_s,
        out.display()
    );
    Ok(())
}
