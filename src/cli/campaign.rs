//! `focusnbv campaign`: the paper's experiments (many episodes, in parallel,
//! resumable, here or as a Slurm job array), a campaign's status, and one run
//! of it.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Subcommand;
use focusnbv::campaign::{exec, slurm, Campaign, CampaignSpec, RunState};
use focusnbv::stop::StopRequests;

use super::common::{hms, stop_requests};

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct CampaignArgs {
    #[command(subcommand)]
    action: Option<CampaignAction>,
    /// The campaign spec (TOML; `--preset NAME --print` shows one).
    spec: Option<PathBuf>,
    /// A preset instead of a spec: table2, table3, table4, table5, legged.
    #[arg(long)]
    preset: Option<String>,
    /// Print the spec (resolved) as TOML and exit.
    #[arg(long)]
    print: bool,
    /// The campaign folder.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Episodes at once (default: one per core; docs/campaigns.md has the
    /// rates measured at 1, 2 and 3 on 2 cores).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
    jobs: Option<u64>,
    /// Replace the spec of an existing folder that holds another one.
    #[arg(long)]
    force: bool,
    /// Run failed runs again.
    #[arg(long)]
    retry_failed: bool,
    /// Submit as a Slurm job array instead of running here.
    #[arg(long)]
    slurm: bool,
    /// Slurm partition.
    #[arg(long, requires = "slurm")]
    partition: Option<String>,
    /// Slurm time limit per run.
    #[arg(long, default_value = "02:00:00", requires = "slurm")]
    time: String,
    /// Slurm CPUs per run.
    #[arg(long, default_value_t = 2, requires = "slurm")]
    cpus_per_task: u32,
    /// At most this many Slurm tasks at once.
    #[arg(long, requires = "slurm")]
    max_parallel: Option<u32>,
    /// Write the batch script without submitting it.
    #[arg(long, requires = "slurm")]
    dry_run: bool,
}

#[derive(Subcommand)]
enum CampaignAction {
    /// Counts by state, the failures, time used and left.
    Status {
        /// The campaign folder.
        dir: PathBuf,
        /// One JSON object instead of the text.
        #[arg(long)]
        json: bool,
    },
    /// Run one run of a campaign folder (what a Slurm array task does);
    /// a complete run is skipped.
    Run {
        /// The campaign folder.
        dir: PathBuf,
        /// The run's position in the run list (Slurm's array index).
        #[arg(long, conflicts_with = "chunk")]
        index: Option<usize>,
        /// With --chunk/--chunks: the pending list of a chunked array.
        #[arg(long, requires = "chunk")]
        pending: Option<PathBuf>,
        /// This task's chunk of the pending runs (0-based; Slurm's array index).
        #[arg(long, requires = "chunks")]
        chunk: Option<usize>,
        /// How many chunks the pending runs are split into.
        #[arg(long)]
        chunks: Option<usize>,
    },
}

/// The campaign's progress: one bar, the running runs' NBV steps, a line per finished run.
struct CampaignBar(indicatif::ProgressBar);

impl CampaignBar {
    fn line(&self, s: String) {
        if self.0.is_hidden() {
            // a closed pipe (`| tee` stopped by the same Ctrl-C) must not end
            // the campaign while its episodes stop
            let _ = writeln!(std::io::stderr(), "{s}");
        } else {
            self.0.println(s);
        }
    }
}

impl focusnbv::campaign::Monitor for CampaignBar {
    fn update(&mut self, p: &focusnbv::campaign::Progress) {
        self.0.set_length(p.total as u64);
        self.0.set_position((p.done + p.failed) as u64);
        let running: Vec<String> = p.running.iter().map(|(n, k, t)| format!("{n} {k}/{t}")).collect();
        self.0.set_message(format!(
            "running {} failed {} ETA {} | {}",
            p.running.len(),
            p.failed,
            p.eta_s.map(hms).unwrap_or_else(|| "?".into()),
            running.join(", ")
        ));
    }
    fn finished(&mut self, run: &focusnbv::campaign::Run, o: &focusnbv::campaign::Outcome) {
        use focusnbv::campaign::Outcome;
        self.0.inc(1);
        match o {
            Outcome::Complete { wall_s, coverage } => self.line(format!(
                "done   {} seed {}: coverage {coverage:.4} in {}",
                run.short(),
                run.seed,
                hms(*wall_s)
            )),
            Outcome::Failed(f) => self.line(format!(
                "FAILED {} seed {}: {}: {}",
                run.short(),
                run.seed,
                f.reason,
                f.last_lines.last().cloned().unwrap_or_default()
            )),
            Outcome::Interrupted => self.line(format!("stopped {} seed {}", run.short(), run.seed)),
        }
    }
}

fn print_status(dir: &std::path::Path, st: &focusnbv::campaign::Status) {
    let mut out = std::io::stdout();
    let counts: Vec<String> = st.counts.iter().map(|(k, n)| format!("{k} {n}")).collect();
    let _ = writeln!(out, "{}: {}", dir.display(), counts.join(", "));
    let _ = writeln!(
        out,
        "time used {} (complete runs){}",
        hms(st.used_s),
        st.left_s.map(|l| format!(", left about {} one at a time", hms(l))).unwrap_or_default()
    );
    for (run, f) in &st.failures {
        let _ = writeln!(out, "failed {run}: {}", f.reason);
        for l in &f.last_lines {
            let _ = writeln!(out, "    {l}");
        }
    }
}

pub fn run(args: CampaignArgs) -> anyhow::Result<()> {
    // writes to a closed pipe fail instead of killing the campaign (and,
    // through PR_SET_PDEATHSIG, its episodes in the middle of their stop)
    // SAFETY: setting a signal's disposition; no handler runs Rust code.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_IGN);
    }
    let exe = std::env::current_exe().context("locating the focusnbv binary")?;
    // the first request stops the running episodes cleanly, the second makes
    // them exit at once, a third exits the campaign
    let stop = stop_requests(3);
    match args.action {
        Some(CampaignAction::Status { dir, json }) => return status(&dir, json),
        Some(CampaignAction::Run { dir, index, pending, chunk, chunks }) => {
            let c = Campaign::open(&dir)?;
            let indices = match (index, pending, chunk, chunks) {
                (Some(i), None, None, None) => vec![i],
                (None, Some(p), Some(k), Some(n)) => slurm::chunk_of(&p, k, n)?,
                _ => {
                    return Err(focusnbv::Error::Input(
                        "expected --index I, or --pending FILE --chunk K --chunks N".into(),
                    )
                    .into())
                }
            };
            return run_some(&c, &indices, &exe, &stop);
        }
        None => {}
    }
    let (spec, notes) = match (&args.spec, &args.preset) {
        (Some(p), None) => CampaignSpec::load_resolved(p)?,
        (None, Some(name)) => CampaignSpec::preset(name)?.resolve_with_notes()?,
        _ => return Err(focusnbv::Error::Input("campaign: give a SPEC.toml or --preset NAME (not both)".into()).into()),
    };
    for n in &notes {
        eprintln!("note: {n}");
    }
    if args.print {
        print!("{}", spec.to_toml()?);
        return Ok(());
    }
    let Some(out) = args.out.clone() else {
        return Err(focusnbv::Error::Input("campaign: --out DIR is required".into()).into());
    };
    let c = Campaign::create(&out, &spec, args.force)?;
    let todo = c.todo(args.retry_failed);
    let skipped_failed = c.runs.iter().filter(|r| c.state(r) == RunState::Failed).count();
    println!(
        "campaign {}: {} runs, {} to run{}",
        out.display(),
        c.runs.len(),
        todo.len(),
        if skipped_failed > 0 && !args.retry_failed {
            format!(" ({skipped_failed} failed ones skipped: --retry-failed runs them)")
        } else {
            String::new()
        }
    );
    if args.slurm && todo.is_empty() {
        println!("nothing to submit: no job array written");
        return Ok(());
    }
    if args.slurm {
        return submit(&c, &todo, &exe, args);
    }
    run_here(&c, &todo, &exe, args.jobs, &stop)
}

/// `campaign status DIR`.
fn status(dir: &Path, json: bool) -> anyhow::Result<()> {
    let st = Campaign::open(dir)?.status();
    if json {
        println!("{}", serde_json::to_string_pretty(&st).context("serialising the status")?);
    } else {
        print_status(dir, &st);
    }
    Ok(())
}

/// `campaign run`: the runs `indices` one after another (a Slurm array task).
fn run_some(c: &Campaign, indices: &[usize], exe: &Path, stop: &StopRequests) -> anyhow::Result<()> {
    let mut failed = 0;
    for &i in indices {
        if stop.count() > 0 {
            anyhow::bail!("stopped before run {i}");
        }
        match exec::run_one(c, i, exe, stop)? {
            None => println!("run {i} ({}) is complete", c.run(i)?.short()),
            Some(focusnbv::campaign::Outcome::Complete { coverage, .. }) => {
                println!("run {i} ({}) complete: coverage {coverage:.4}", c.run(i)?.short())
            }
            Some(o) => {
                failed += 1;
                eprintln!("run {i} ({}) did not complete: {o:?}", c.run(i)?.short());
            }
        }
    }
    if failed > 0 {
        anyhow::bail!("{failed} run(s) did not complete");
    }
    Ok(())
}

/// `campaign --slurm`: the runs `todo` as a job array.
fn submit(c: &Campaign, todo: &[usize], exe: &Path, args: CampaignArgs) -> anyhow::Result<()> {
    let opts = slurm::SlurmOptions {
        partition: args.partition,
        time: args.time,
        cpus_per_task: args.cpus_per_task,
        max_parallel: args.max_parallel,
        dry_run: args.dry_run,
        ..Default::default()
    };
    let s = slurm::submit(c, todo, exe, &opts)?;
    match &s.job_id {
        Some(id) => {
            println!("submitted job {id}: {} array tasks for {} runs ({})", s.tasks, s.runs, s.script.display())
        }
        None => println!("wrote {} ({} tasks for {} runs; not submitted)", s.script.display(), s.tasks, s.runs),
    }
    Ok(())
}

/// The runs `todo` on this machine, `jobs` episodes at once, with a progress bar.
fn run_here(c: &Campaign, todo: &[usize], exe: &Path, jobs: Option<u64>, stop: &StopRequests) -> anyhow::Result<()> {
    let jobs = jobs.map_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()).max(1), |j| j as usize);
    let bar = indicatif::ProgressBar::new(todo.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("campaign [{bar:30}] {pos}/{len} runs {msg} ({elapsed})")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let mut monitor = CampaignBar(bar);
    let outcomes = exec::execute(c, exe, todo, jobs, stop, &mut monitor)?;
    monitor.0.finish_and_clear();
    print_status(&c.root, &c.status());
    let failed = outcomes.iter().filter(|o| matches!(o.1, focusnbv::campaign::Outcome::Failed(_))).count();
    if stop.count() > 0 {
        anyhow::bail!("campaign stopped; rerun the same command to go on");
    }
    if failed > 0 {
        anyhow::bail!("{failed} run(s) failed (see above; --retry-failed runs them again)");
    }
    Ok(())
}
