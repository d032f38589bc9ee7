//! `focusnbv report`: the paper's tables, curves and Bayesian comparison
//! from any folder of episodes (a campaign or not). [`collect`] reads the
//! episodes, [`analysis`] groups, pairs and compares them, [`figures`] and
//! [`render`] write them out.

pub mod analysis;
pub mod collect;
pub mod figures;
pub mod render;

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

pub use analysis::{GroupReport, Metric, ReportOptions};

use crate::error::{Error, Result};
use crate::util::{write_atomic, write_json_atomic};

/// What a report wrote.
#[derive(Debug)]
pub struct Written {
    /// The report folder.
    pub dir: PathBuf,
    /// The groups analysed.
    pub groups: Vec<GroupReport>,
    /// Runs left out, and why.
    pub problems: Vec<String>,
    /// The main tables, for a terminal.
    pub terminal: String,
    /// Wall time of the analysis (s).
    pub took_s: f64,
}

#[derive(Serialize)]
struct SummaryJson<'a> {
    groups: &'a [GroupReport],
    problems: &'a [String],
}

/// Reads every episode under `dirs` (as one collection) and writes the
/// report into `out`: `report.md`, `report.html`, `summary.csv`,
/// `summary.json` and `figures/`.
pub fn write(dirs: &[std::path::PathBuf], out: &Path, opts: &ReportOptions) -> Result<Written> {
    let t0 = Instant::now();
    let mut c = collect::Collection::default();
    for dir in dirs {
        let one = collect::collect(dir)?;
        c.runs.extend(one.runs);
        c.problems.extend(one.problems);
    }
    if !opts.methods.is_empty() {
        // a name with no episodes is a mistake to say, not a method to drop
        let found: std::collections::BTreeSet<&str> = c.runs.iter().map(|r| r.method.as_str()).collect();
        let missing: Vec<&str> = opts.methods.iter().map(String::as_str).filter(|m| !found.contains(m)).collect();
        if !missing.is_empty() {
            return Err(Error::Input(format!(
                "--methods {}: no episodes of {} in these folders (they hold: {})",
                opts.methods.join(","),
                missing.join(", "),
                if found.is_empty() {
                    "no episodes".to_string()
                } else {
                    found.into_iter().collect::<Vec<_>>().join(", ")
                }
            )));
        }
        c.runs.retain(|r| opts.methods.contains(&r.method));
    }
    if let Some(path) = &opts.objects_of {
        let objects = objects_of(path)?;
        c.runs.retain(|r| objects.contains(&r.object));
    }
    let groups = analysis::analyse(&c, opts);
    let took_s = t0.elapsed().as_secs_f64();
    let figdir = out.join("figures");
    std::fs::create_dir_all(&figdir).map_err(|e| Error::io(&figdir, e))?;
    let mut md_figs = vec![];
    let mut html_figs = vec![];
    for g in &groups {
        let slug = g.key.slug();
        let mut paths: Vec<(String, PathBuf)> = vec![];
        paths.push((
            format!("{}: mean ± sd over NBV steps", g.key.label()),
            figures::curves(g, &figdir.join(format!("curves_{slug}")))?,
        ));
        if let Some(p) = figures::posteriors(g, &figdir.join(format!("posteriors_{slug}")))? {
            paths
                .push((format!("{}: posteriors of the differences of means (HDI black, ROPE grey)", g.key.label()), p));
        }
        if let Some(p) = figures::scatter(g, &figdir.join(format!("coverage_{slug}")))? {
            paths.push((format!("{}: coverage per object", g.key.label()), p));
        }
        md_figs.push(
            paths
                .iter()
                .map(|(c, p)| {
                    (c.clone(), format!("figures/{}", p.file_name().map(|n| n.to_string_lossy()).unwrap_or_default()))
                })
                .collect(),
        );
        let mut inline = vec![];
        for (cap, p) in &paths {
            inline.push((cap.clone(), std::fs::read_to_string(p).map_err(|e| Error::io(p, e))?));
        }
        html_figs.push(inline);
    }
    write_atomic(&out.join("report.md"), render::markdown(&groups, &md_figs, &c.problems, took_s).as_bytes())?;
    write_atomic(&out.join("report.html"), render::html(&groups, &html_figs, &c.problems, took_s).as_bytes())?;
    write_atomic(&out.join("summary.csv"), render::summary_csv(&groups).as_bytes())?;
    write_json_atomic(&out.join("summary.json"), &SummaryJson { groups: &groups, problems: &c.problems })?;
    let terminal = render::terminal(&groups);
    Ok(Written { dir: out.to_path_buf(), groups, problems: c.problems, terminal, took_s })
}

/// The objects `--objects-of` keeps: a campaign spec file's (its resolved
/// object list: Table III's stated subset, `scripts/table3_subset.toml`), or
/// those a folder has episodes of.
fn objects_of(path: &Path) -> Result<std::collections::BTreeSet<String>> {
    let objects: std::collections::BTreeSet<String> = if path.is_file() {
        let (spec, _) = crate::campaign::CampaignSpec::load_resolved(path)
            .map_err(|e| Error::Input(format!("--objects-of: {e}")))?;
        spec.objects.into_iter().collect()
    } else {
        let of = collect::collect(path).map_err(|e| Error::Input(format!("--objects-of: {e}")))?;
        of.runs.into_iter().map(|r| r.object).collect()
    };
    if objects.is_empty() {
        return Err(Error::Input(format!("--objects-of {}: no episodes there", path.display())));
    }
    Ok(objects)
}
