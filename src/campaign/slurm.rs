//! A campaign as a Slurm job array: one array task per pending run (or per
//! chunk of runs when there are more than the cluster's array limit), each
//! `focusnbv campaign run DIR --index I`, which finds its run done or runs it.
//! Resubmitting after failures submits only what is left.

use std::path::{Path, PathBuf};
use std::process::Command;

use super::exec::Campaign;
use crate::error::{Error, Result};

/// How the job array is submitted.
#[derive(Debug, Clone)]
pub struct SlurmOptions {
    /// `--partition` (the cluster's default when None).
    pub partition: Option<String>,
    /// `--time` per task, HH:MM:SS.
    pub time: String,
    /// `--cpus-per-task` (an episode keeps two threads busy).
    pub cpus_per_task: u32,
    /// At most this many tasks at once (`%N`).
    pub max_parallel: Option<u32>,
    /// Array indices must stay below this (Slurm's MaxArraySize, 1001 by default).
    pub array_limit: usize,
    /// Write the script, do not submit it.
    pub dry_run: bool,
}

impl Default for SlurmOptions {
    fn default() -> Self {
        Self {
            partition: None,
            time: "02:00:00".into(),
            cpus_per_task: 2,
            max_parallel: None,
            array_limit: 1000,
            dry_run: false,
        }
    }
}

/// What was written (and submitted).
#[derive(Debug, Clone)]
pub struct Submission {
    /// The batch script.
    pub script: PathBuf,
    /// Array tasks.
    pub tasks: usize,
    /// Runs the tasks cover.
    pub runs: usize,
    /// The job id (None: dry run or nothing to do).
    pub job_id: Option<String>,
}

/// `0-3,7,9-10`: Slurm's array syntax for sorted indices.
pub fn ranges(indices: &[usize]) -> String {
    let mut out: Vec<String> = vec![];
    let mut i = 0;
    while i < indices.len() {
        let mut j = i;
        while j + 1 < indices.len() && indices[j + 1] == indices[j] + 1 {
            j += 1;
        }
        out.push(if i == j { indices[i].to_string() } else { format!("{}-{}", indices[i], indices[j]) });
        i = j + 1;
    }
    out.join(",")
}

/// Seconds of `HH:MM:SS` (None when it is not that, when minutes or seconds
/// are 60 or more, or when it is no time at all).
fn seconds(t: &str) -> Option<u64> {
    let parts: Vec<&str> = t.split(':').collect();
    if parts.len() != 3 || !parts.iter().all(|p| !p.is_empty() && p.chars().all(|c| c.is_ascii_digit())) {
        return None;
    }
    let v: Vec<u64> = parts.iter().map(|p| p.parse().ok()).collect::<Option<_>>()?;
    if v[1] >= 60 || v[2] >= 60 {
        return None;
    }
    let s = v[0].checked_mul(3600)?.checked_add(v[1] * 60 + v[2])?;
    (s > 0).then_some(s)
}

fn hms(s: u64) -> String {
    format!("{:02}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}

/// True while Slurm lists the job (pending or running); false when it does
/// not, or when `squeue` cannot be asked.
pub fn job_queued(job: &str) -> bool {
    Command::new("squeue")
        .args(["-h", "-o", "%i", "-j", job])
        .output()
        .is_ok_and(|o| o.status.success() && !String::from_utf8_lossy(&o.stdout).trim().is_empty())
}

/// Jobs of earlier submissions (`DIR/slurm/jobs.txt`) still in the queue.
pub fn queued_jobs(c: &Campaign) -> Vec<String> {
    let text = std::fs::read_to_string(c.root.join("slurm/jobs.txt")).unwrap_or_default();
    text.lines().filter_map(|l| l.split_whitespace().next()).filter(|j| job_queued(j)).map(String::from).collect()
}

/// Writes `DIR/slurm/campaign.sbatch` for the runs in `todo` and submits it
/// with `sbatch` (unless a dry run). `exe` is the focusnbv binary the tasks run.
pub fn submit(c: &Campaign, todo: &[usize], exe: &Path, opts: &SlurmOptions) -> Result<Submission> {
    let Some(per_run) = seconds(&opts.time) else {
        return Err(Error::Input(format!(
            "--time '{}': expected HH:MM:SS (minutes and seconds below 60, more than none)",
            opts.time
        )));
    };
    if !opts.dry_run {
        // a second array beside a running one would run the same runs twice at once
        let queued = queued_jobs(c);
        if !queued.is_empty() {
            return Err(Error::Input(format!(
                "job(s) {} of this campaign are still in the queue: wait for them or scancel them first",
                queued.join(", ")
            )));
        }
    }
    if opts.cpus_per_task == 0 {
        return Err(Error::Input("--cpus-per-task: expected at least 1".into()));
    }
    if todo.is_empty() {
        // an `#SBATCH --array=` of nothing is a script sbatch refuses
        return Err(Error::Input(format!("{}: no runs left to submit", c.root.display())));
    }
    let dir = c.root.join("slurm");
    std::fs::create_dir_all(dir.join("logs")).map_err(|e| Error::io(&dir, e))?;
    let root = std::path::absolute(&c.root).map_err(|e| Error::io(&c.root, e))?;
    let exe = std::path::absolute(exe).map_err(|e| Error::io(exe, e))?;
    let script = dir.join("campaign.sbatch");
    let chunked = todo.last().is_some_and(|&last| last >= opts.array_limit);
    let mut time = opts.time.clone();
    let (array, tasks, command) = if chunked {
        // more runs than array indices: each task takes every k-th pending run
        let k = opts.array_limit.min(todo.len());
        // a task runs its runs one after another: its time limit covers them all
        time = hms(per_run.saturating_mul(todo.len().div_ceil(k) as u64));
        let list: String = todo.iter().map(|i| format!("{i}\n")).collect();
        crate::util::write_atomic(&dir.join("pending.txt"), list.as_bytes())?;
        let cmd = format!(
            "exec {exe} campaign run {root} --pending {pending} --chunk \"$SLURM_ARRAY_TASK_ID\" --chunks {k}",
            exe = quote(&exe),
            root = quote(&root),
            pending = quote(&root.join("slurm/pending.txt")),
        );
        (format!("0-{}", k - 1), k, cmd)
    } else {
        let cmd = format!("exec {} campaign run {} --index \"$SLURM_ARRAY_TASK_ID\"", quote(&exe), quote(&root));
        (ranges(todo), todo.len(), cmd)
    };
    let name = root.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "campaign".into());
    let mut text = String::from("#!/bin/bash\n# Written by focusnbv campaign --slurm: one array task per run.\n");
    text += &format!("#SBATCH --job-name=focusnbv-{name}\n");
    text += &format!("#SBATCH --array={array}{}\n", opts.max_parallel.map(|m| format!("%{m}")).unwrap_or_default());
    text += &format!("#SBATCH --cpus-per-task={}\n", opts.cpus_per_task);
    text += &format!("#SBATCH --time={time}\n");
    if let Some(p) = &opts.partition {
        text += &format!("#SBATCH --partition={p}\n");
    }
    text += &format!("#SBATCH --output={}\n", root.join("slurm/logs/%A_%a.out").display());
    text += "#SBATCH --requeue\n";
    text += &format!("{command}\n");
    crate::util::write_atomic(&script, text.as_bytes())?;
    let mut sub = Submission { script: script.clone(), tasks, runs: todo.len(), job_id: None };
    if opts.dry_run {
        return Ok(sub);
    }
    let out = Command::new("sbatch")
        .arg("--parsable")
        .arg(&script)
        .output()
        .map_err(|e| Error::Runtime(format!("cannot run sbatch ({e}): is Slurm installed here?")))?;
    if !out.status.success() {
        return Err(Error::Runtime(format!("sbatch failed: {}", String::from_utf8_lossy(&out.stderr).trim())));
    }
    let id = String::from_utf8_lossy(&out.stdout).trim().split(';').next().unwrap_or("").to_string();
    let mut jobs = std::fs::read_to_string(dir.join("jobs.txt")).unwrap_or_default();
    jobs += &format!("{id} {array}\n");
    crate::util::write_atomic(&dir.join("jobs.txt"), jobs.as_bytes())?;
    sub.job_id = Some(id);
    Ok(sub)
}

/// Single-quoted for bash.
fn quote(p: &Path) -> String {
    format!("'{}'", p.to_string_lossy().replace('\'', "'\\''"))
}

/// The run indices of chunk `chunk` of `chunks` in a pending list.
pub fn chunk_of(pending: &Path, chunk: usize, chunks: usize) -> Result<Vec<usize>> {
    let text = std::fs::read_to_string(pending).map_err(|e| Error::io(pending, e))?;
    let all: Vec<usize> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.trim().parse::<usize>().map_err(|_| Error::input_file(pending, format!("bad line '{l}'"))))
        .collect::<Result<_>>()?;
    if chunks == 0 || chunk >= chunks {
        return Err(Error::Input(format!("--chunk {chunk} --chunks {chunks}: expected chunk < chunks")));
    }
    Ok(all.into_iter().skip(chunk).step_by(chunks).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn array_ranges_compress_runs_of_indices() {
        assert_eq!(ranges(&[0, 1, 2, 3, 7, 9, 10]), "0-3,7,9-10");
        assert_eq!(ranges(&[5]), "5");
        assert_eq!(ranges(&[]), "");
    }

    #[test]
    fn chunks_cover_every_pending_run_once() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("pending.txt");
        std::fs::write(&p, (0..2500).map(|i| format!("{}\n", i * 2)).collect::<String>()).unwrap();
        let mut all: Vec<usize> = (0..1000).flat_map(|c| chunk_of(&p, c, 1000).unwrap()).collect();
        all.sort();
        assert_eq!(all, (0..2500).map(|i| i * 2).collect::<Vec<_>>());
        assert!(chunk_of(&p, 3, 3).is_err());
        assert_eq!((seconds("2h"), seconds("02:00:30")), (None, Some(7230)));
        // minutes and seconds below 60, a time above zero, no overflow
        for bad in ["00:60:00", "01:00:75", "00:00:00", "99999999999999999:00:00"] {
            assert_eq!(seconds(bad), None, "{bad}");
        }
        assert_eq!(hms(9000), "02:30:00");
    }
}
