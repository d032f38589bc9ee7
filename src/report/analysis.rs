//! The paper's tables from a collection of episodes: per group (variant,
//! robot, scene) and method, the metrics at NBV K over the objects every
//! method has (paired by object and seed), the curves over NBV steps, and
//! each method's Bayesian difference of means against the baseline.

use std::collections::{BTreeMap, BTreeSet};

use serde::Serialize;

use super::collect::{config_differences, Collection, EpisodeRun};
use crate::stats::best::{compare, Comparison, Rope};
use crate::stats::mcmc::SamplerConfig;
use crate::stats::mean_sd;

/// A metric of the paper's Table II.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// Cumulative coverage at NBV K.
    Coverage,
    /// Area under the coverage curve over steps 0..K, divided by K.
    Auc,
    /// Map entropy at NBV K (nats).
    Entropy,
    /// T_comp + T_exec over NBVs 1..K (s).
    TTotal,
    /// Planning wall time over NBVs 1..K (s).
    TComp,
    /// Simulated motion time over NBVs 1..K (s).
    TExec,
    /// Fraction of the box's occupied cells at the true surface at NBV K
    /// (results before the sensors issue do not have it).
    Accuracy,
}

impl Metric {
    /// Table II's columns, in order: the metrics every comparison is made on.
    pub const ALL: [Metric; 6] =
        [Metric::Coverage, Metric::Auc, Metric::Entropy, Metric::TTotal, Metric::TComp, Metric::TExec];

    /// Every column a table can have: Table II's and accuracy, which a
    /// group's table shows where all its episodes record it.
    pub const COLUMNS: [Metric; 7] = [
        Metric::Coverage,
        Metric::Auc,
        Metric::Entropy,
        Metric::TTotal,
        Metric::TComp,
        Metric::TExec,
        Metric::Accuracy,
    ];

    /// Column name.
    pub fn name(&self) -> &'static str {
        match self {
            Metric::Coverage => "coverage",
            Metric::Auc => "AUC",
            Metric::Entropy => "entropy",
            Metric::TTotal => "T_total",
            Metric::TComp => "T_comp",
            Metric::TExec => "T_exec",
            Metric::Accuracy => "accuracy",
        }
    }

    /// Whether larger is better.
    pub fn higher_is_better(&self) -> bool {
        matches!(self, Metric::Coverage | Metric::Auc | Metric::Accuracy)
    }

    /// The metric of an episode at NBV `k` (None when it has fewer steps, or
    /// does not record the metric).
    pub fn of(&self, r: &EpisodeRun, k: usize) -> Option<f64> {
        if r.steps.len() <= k {
            return None;
        }
        let s = &r.steps[..=k];
        let comp: f64 = s[1..].iter().map(|s| s.t_comp_s).sum();
        let exec: f64 = s[1..].iter().map(|s| s.t_exec_s).sum();
        Some(match self {
            Metric::Coverage => s[k].coverage,
            Metric::Auc => crate::episode::auc(&s.iter().map(|s| s.coverage).collect::<Vec<_>>()),
            Metric::Entropy => s[k].entropy,
            Metric::TTotal => comp + exec,
            Metric::TComp => comp,
            Metric::TExec => exec,
            Metric::Accuracy => s[k].accuracy?,
        })
    }
}

/// Which runs a group holds.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct GroupKey {
    /// Campaign variant.
    pub variant: String,
    /// Robot.
    pub robot: String,
    /// Scene.
    pub scene: String,
}

impl GroupKey {
    /// `variant / robot / scene`.
    pub fn label(&self) -> String {
        format!("{} / {} / {}", self.variant, self.robot, crate::campaign::spec::label(&self.scene))
    }

    /// A file-name-safe form.
    pub fn slug(&self) -> String {
        format!("{}_{}_{}", self.variant, self.robot, crate::campaign::spec::label(&self.scene))
    }
}

/// A method's row: mean and sd of each metric, and its per-step curves.
#[derive(Debug, Clone, Serialize)]
pub struct MethodRow {
    /// Method name.
    pub method: String,
    /// Paired episodes behind the row.
    pub n: usize,
    /// Mean and sd per metric.
    pub metrics: BTreeMap<Metric, (f64, f64)>,
    /// Per NBV step 0..K: mean and sd of coverage, of entropy and of cumulative T_total.
    pub coverage_curve: Vec<(f64, f64)>,
    /// Entropy per step.
    pub entropy_curve: Vec<(f64, f64)>,
    /// Cumulative T_total per step.
    pub time_curve: Vec<(f64, f64)>,
    /// Accuracy per step, where every episode of the row records it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accuracy_curve: Option<Vec<(f64, f64)>>,
}

/// One method against another on one metric (the difference `method - against`).
#[derive(Debug, Clone, Serialize)]
pub struct MethodComparison {
    /// The method.
    pub method: String,
    /// The method it is compared with (the baseline, or a later method).
    pub against: String,
    /// The metric.
    pub metric: Metric,
    /// True when the comparison is of the paired log ratio ln(method /
    /// against) (T_comp, which the paper states as a factor): its median and
    /// HDI read as factors after exp.
    pub ratio: bool,
    /// The posterior.
    pub result: Comparison,
}

/// A group's report.
#[derive(Debug, Clone, Serialize)]
pub struct GroupReport {
    /// Variant, robot, scene.
    pub key: GroupKey,
    /// The NBV the table is read at.
    pub nbv: usize,
    /// Objects (and seeds) that every method has, complete to NBV K.
    pub paired: Vec<String>,
    /// Per method.
    pub rows: Vec<MethodRow>,
    /// The baseline compared against.
    pub baseline: Option<String>,
    /// Every pair of methods, per metric: each method against the baseline,
    /// and the other methods against each other.
    pub comparisons: Vec<MethodComparison>,
    /// Per object: (object, baseline coverage, method, method coverage), for the scatter.
    pub scatter: Vec<(String, f64, String, f64)>,
    /// The commits its episodes were computed by, with their episode
    /// counts (`unrecorded` for results older than the record).
    pub commits: Vec<(String, usize)>,
    /// The processors its episodes ran on, with their episode counts (empty
    /// when none of its results records one).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub processors: Vec<(String, usize)>,
    /// Things the reader must know (mixed settings or results epochs,
    /// missing methods, unpaired runs).
    pub notes: Vec<String>,
}

impl GroupReport {
    /// The table's metric columns: Table II's, and accuracy where every row has it.
    pub fn columns(&self) -> Vec<Metric> {
        Metric::COLUMNS
            .into_iter()
            .filter(|m| {
                Metric::ALL.contains(m)
                    || (!self.rows.is_empty() && self.rows.iter().all(|r| r.metrics.contains_key(m)))
            })
            .collect()
    }
}

/// What a report is made with.
#[derive(Debug, Clone)]
pub struct ReportOptions {
    /// The NBV the tables are read at (None: each group's episodes' NBV count).
    pub nbv: Option<usize>,
    /// The method the others are compared with.
    pub baseline: String,
    /// Only these methods (empty: every method found).
    pub methods: Vec<String>,
    /// Only the objects that this folder has episodes of, or that this
    /// campaign spec file names (None: every object): the ideal camera's
    /// Table II runs of the noise campaign's 20, Table III's stated subset.
    pub objects_of: Option<std::path::PathBuf>,
    /// The sampler of the Bayesian comparisons.
    pub sampler: SamplerConfig,
}

impl Default for ReportOptions {
    fn default() -> Self {
        Self {
            nbv: None,
            baseline: "no_path".into(),
            methods: vec![],
            objects_of: None,
            sampler: SamplerConfig::default(),
        }
    }
}

/// The ROPE of a metric: coverage and AUC +-0.01; entropy +-1 % of the
/// largest entropy of the box; T_total and T_exec +-5 % of the baseline's
/// mean T_total; T_comp, compared as a log ratio, a factor within 1.05.
fn rope(metric: Metric, max_entropy: f64, baseline_t_total: f64) -> Rope {
    let half_width = match metric {
        Metric::Coverage | Metric::Auc | Metric::Accuracy => 0.01,
        Metric::Entropy => 0.01 * max_entropy,
        Metric::TTotal | Metric::TExec => 0.05 * baseline_t_total,
        Metric::TComp => 1.05f64.ln(),
    };
    Rope { half_width }
}

/// The paired values a comparison is made on: differences, or for T_comp
/// log ratios (None when a method plans nothing: no ratio exists).
fn paired_values(met: Metric, a: &[&EpisodeRun], b: &[&EpisodeRun], k: usize) -> Option<Vec<f64>> {
    let pairs = a.iter().zip(b).filter_map(|(e, o)| Some((met.of(e, k)?, met.of(o, k)?)));
    if met == Metric::TComp {
        pairs.map(|(x, y)| (x > 0.0 && y > 0.0).then(|| (x / y).ln())).collect()
    } else {
        Some(pairs.map(|(x, y)| x - y).collect())
    }
}

/// The report of every group of a collection.
pub fn analyse(c: &Collection, opts: &ReportOptions) -> Vec<GroupReport> {
    let mut groups: BTreeMap<GroupKey, Vec<&EpisodeRun>> = BTreeMap::new();
    for r in &c.runs {
        let key = GroupKey { variant: r.variant.clone(), robot: r.robot.clone(), scene: r.scene.clone() };
        groups.entry(key).or_default().push(r);
    }
    groups.into_iter().map(|(key, runs)| group(key, &runs, opts)).collect()
}

fn nbvs_of(r: &EpisodeRun) -> usize {
    r.config.get("nbvs").and_then(|v| v.as_u64()).map_or(r.steps.len().saturating_sub(1), |v| v as usize)
}

fn group(key: GroupKey, runs: &[&EpisodeRun], opts: &ReportOptions) -> GroupReport {
    let mut notes = vec![];
    let k = opts.nbv.unwrap_or_else(|| runs.iter().map(|r| nbvs_of(r)).min().unwrap_or(0));
    mixed_settings(runs, &mut notes);
    let (commits, processors) = provenance_notes(runs, &mut notes);
    let order = method_order(runs);
    let by = usable(runs, k, &mut notes);
    let paired = paired_objects(&by, &order, &mut notes);
    let rows: Vec<MethodRow> = order.iter().map(|m| method_row(m, &episodes_of(&by, &paired, m), k)).collect();
    let baseline = order.iter().find(|m| **m == opts.baseline).map(|m| m.to_string());
    if baseline.is_none() && order.len() > 1 {
        notes.push(format!("no {} episodes: no Bayesian comparison (choose another --baseline)", opts.baseline));
    }
    let (comparisons, scatter) = match &baseline {
        Some(b) => compare_methods(&by, &paired, &order, b, k, opts, &mut notes),
        None => (vec![], vec![]),
    };
    GroupReport { key, nbv: k, paired, rows, baseline, comparisons, scatter, commits, processors, notes }
}

/// The group's episodes usable at NBV `k`, by (method, "object seed s").
type Usable<'a> = BTreeMap<(&'a str, String), &'a EpisodeRun>;

/// A note when the group's settings differ, but for the seed and the log
/// (what is logged never changes a result: tests/overview.rs runs an
/// episode with and without it).
fn mixed_settings(runs: &[&EpisodeRun], notes: &mut Vec<String>) {
    let strip = |v: &serde_json::Value| {
        let mut v = v.clone();
        if let Some(o) = v.as_object_mut() {
            o.remove("seed");
            o.remove("log");
        }
        v
    };
    let first = strip(&runs[0].config);
    let (mut differing, mut one_sided) = (BTreeSet::new(), BTreeSet::new());
    for r in &runs[1..] {
        let (mut d, mut o) = (vec![], vec![]);
        config_differences(&first, &strip(&r.config), "", &mut d, &mut o);
        differing.extend(d);
        one_sided.extend(o);
    }
    if !differing.is_empty() {
        notes.push(format!(
            "mixed settings in this group: {} differ between its episodes",
            differing.into_iter().collect::<Vec<_>>().join(", ")
        ));
    }
    if !one_sided.is_empty() {
        notes.push(format!(
            "settings only some of this group's episodes record (added to the program after the others ran): {}",
            one_sided.into_iter().collect::<Vec<_>>().join(", ")
        ));
    }
}

/// The group's methods in the paper's order, unknown names last.
fn method_order<'a>(runs: &[&'a EpisodeRun]) -> Vec<&'a str> {
    let methods: BTreeSet<&str> = runs.iter().map(|r| r.method.as_str()).collect();
    crate::episode::Method::ALL
        .iter()
        .map(|m| m.name())
        .filter(|m| methods.contains(m))
        .chain(methods.iter().copied().filter(|m| crate::episode::Method::parse(m).is_err()))
        .collect()
}

/// The episodes complete to NBV `k`, one per (method, object, seed).
fn usable<'a>(runs: &[&'a EpisodeRun], k: usize, notes: &mut Vec<String>) -> Usable<'a> {
    let mut by: Usable<'a> = BTreeMap::new();
    for r in runs {
        if r.steps.len() <= k {
            notes.push(format!(
                "{}: {} steps, fewer than NBV {k} (left out)",
                r.path.display(),
                r.steps.len().saturating_sub(1)
            ));
            continue;
        }
        let id = format!("{} seed {}", r.object, r.seed);
        if by.insert((r.method.as_str(), id.clone()), r).is_some() {
            notes.push(format!("{} has two episodes of {id}: the last read is used", r.method));
        }
    }
    by
}

/// The objects (and seeds) every method has a usable episode of.
fn paired_objects(by: &Usable, order: &[&str], notes: &mut Vec<String>) -> Vec<String> {
    let ids: BTreeSet<String> = by.keys().map(|(_, id)| id.clone()).collect();
    let paired: Vec<String> =
        ids.iter().filter(|id| order.iter().all(|m| by.contains_key(&(*m, (*id).clone())))).cloned().collect();
    for id in &ids {
        let missing: Vec<&str> = order.iter().copied().filter(|m| !by.contains_key(&(*m, id.clone()))).collect();
        if !missing.is_empty() {
            notes.push(format!("{id}: no usable episode of {} (left out of the tables)", missing.join(", ")));
        }
    }
    if order.len() == 1 {
        notes.push(format!("only one method ({}): nothing to compare", order[0]));
    }
    if paired.len() == 1 {
        notes.push("a single paired object: sd and the Bayesian comparison need at least two".into());
    }
    paired
}

/// Method `m`'s episodes of the paired objects, in their order.
fn episodes_of<'a>(by: &Usable<'a>, paired: &[String], m: &str) -> Vec<&'a EpisodeRun> {
    paired.iter().map(|id| by[&(m, id.clone())]).collect()
}

/// A method's table row and curves over its episodes `eps`, to NBV `k`.
fn method_row(m: &str, eps: &[&EpisodeRun], k: usize) -> MethodRow {
    // a column only where every episode has the metric (accuracy is newer)
    let metrics = Metric::COLUMNS
        .iter()
        .filter_map(|met| {
            let v: Vec<f64> = eps.iter().filter_map(|r| met.of(r, k)).collect();
            (v.len() == eps.len() && (!v.is_empty() || Metric::ALL.contains(met))).then(|| (*met, mean_sd(&v)))
        })
        .collect();
    let accuracy = !eps.is_empty() && eps.iter().all(|r| r.steps[..=k].iter().all(|s| s.accuracy.is_some()));
    let curve = |f: &dyn Fn(&EpisodeRun, usize) -> f64| -> Vec<(f64, f64)> {
        (0..=k).map(|s| mean_sd(&eps.iter().map(|r| f(r, s)).collect::<Vec<_>>())).collect()
    };
    MethodRow {
        method: m.to_string(),
        n: eps.len(),
        metrics,
        coverage_curve: curve(&|r, s| r.steps[s].coverage),
        entropy_curve: curve(&|r, s| r.steps[s].entropy),
        time_curve: curve(&|r, s| Metric::TTotal.of(r, s).unwrap_or(f64::NAN)),
        accuracy_curve: accuracy.then(|| curve(&|r, s| r.steps[s].accuracy.unwrap_or(f64::NAN))),
    }
}

/// A point of the coverage scatter: object, the baseline's coverage, the method, its coverage.
type ScatterPoint = (String, f64, String, f64);

/// Every method against the baseline `b` and against each other, on every
/// metric (Fig. 6), and the coverage scatter against the baseline.
fn compare_methods(
    by: &Usable,
    paired: &[String],
    order: &[&str],
    b: &str,
    k: usize,
    opts: &ReportOptions,
    notes: &mut Vec<String>,
) -> (Vec<MethodComparison>, Vec<ScatterPoint>) {
    let mut comparisons = vec![];
    let mut scatter = vec![];
    let base = episodes_of(by, paired, b);
    let max_entropy = base
        .first()
        .map(|r| (r.steps[0].occupied + r.steps[0].free + r.steps[0].unknown) as f64 * std::f64::consts::LN_2)
        .unwrap_or(f64::NAN);
    let t_total = mean_sd(&base.iter().filter_map(|r| Metric::TTotal.of(r, k)).collect::<Vec<_>>()).0;
    let others: Vec<&str> = order.iter().copied().filter(|m| *m != b).collect();
    let mut pairs: Vec<(&str, &str)> = others.iter().map(|m| (*m, b)).collect();
    for (i, a) in others.iter().enumerate() {
        pairs.extend(others[i + 1..].iter().map(|c| (*a, *c)));
    }
    for m in &others {
        for (id, (e, bs)) in paired.iter().zip(episodes_of(by, paired, m).iter().zip(&base)) {
            if let (Some(y), Some(x)) = (Metric::Coverage.of(e, k), Metric::Coverage.of(bs, k)) {
                scatter.push((id.clone(), x, m.to_string(), y));
            }
        }
    }
    for (m, against) in pairs {
        let (eps, other) = (episodes_of(by, paired, m), episodes_of(by, paired, against));
        for met in Metric::ALL {
            let Some(d) = paired_values(met, &eps, &other, k) else {
                notes.push(format!(
                    "T_comp of {m} against {against}: one of them plans nothing (T_comp 0), so no ratio"
                ));
                continue;
            };
            if let Some(result) = compare(&d, rope(met, max_entropy, t_total), &opts.sampler) {
                comparisons.push(MethodComparison {
                    method: m.to_string(),
                    against: against.to_string(),
                    metric: met,
                    ratio: met == Metric::TComp,
                    result,
                });
            }
        }
    }
    (comparisons, scatter)
}

/// Names with their episode counts.
type Counts = Vec<(String, usize)>;

/// The group's commits and processors; a note where a method's episodes come
/// from builds whose results could differ (different results epochs, or
/// results that do not say), where its methods come from different epochs
/// (each epoch moves what its note in `provenance.rs` names, e.g. one
/// method's runs rerun), from a build with uncommitted changes, or from
/// several processors (their times do not compare).
fn provenance_notes(runs: &[&EpisodeRun], notes: &mut Vec<String>) -> (Counts, Counts) {
    let mut commits: BTreeMap<String, usize> = BTreeMap::new();
    let mut epochs: BTreeMap<&str, BTreeMap<String, usize>> = BTreeMap::new();
    let mut cpus: BTreeMap<&str, usize> = BTreeMap::new();
    let mut dirty = 0;
    for r in runs {
        if let Some(m) = r.machine.as_ref().filter(|m| !m.cpu.is_empty()) {
            *cpus.entry(m.cpu.as_str()).or_default() += 1;
        }
        let (c, e) = match &r.program {
            Some(p) => {
                dirty += usize::from(p.dirty);
                (p.short_commit(), format!("epoch {}", p.results_epoch))
            }
            None => ("unrecorded".to_string(), "unrecorded".to_string()),
        };
        *commits.entry(c).or_default() += 1;
        *epochs.entry(r.method.as_str()).or_default().entry(e).or_default() += 1;
    }
    for (method, es) in epochs.iter().filter(|(_, es)| es.len() > 1) {
        let list: Vec<String> = es.iter().map(|(e, n)| format!("{e} ({n})")).collect();
        notes.push(format!(
            "mixed results epochs in {method}'s episodes: {}; builds of different epochs compute different episodes",
            list.join(", ")
        ));
    }
    let uniform: BTreeMap<&str, &String> =
        epochs.iter().filter_map(|(m, es)| es.keys().next().filter(|_| es.len() == 1).map(|e| (*m, e))).collect();
    if uniform.values().collect::<BTreeSet<_>>().len() > 1 {
        let list: Vec<String> = uniform.iter().map(|(m, e)| format!("{m} {e}")).collect();
        notes.push(format!(
            "the methods' episodes are of different results epochs: {}; an epoch moves only what its note in \
             src/provenance.rs names",
            list.join(", ")
        ));
    }
    if dirty > 0 {
        notes.push(format!("{dirty} episode(s) from a build with uncommitted changes: their commit does not say all"));
    }
    if cpus.len() > 1 {
        let list: Vec<String> = cpus.iter().map(|(c, n)| format!("{c} ({n})")).collect();
        notes.push(format!(
            "episodes of this group ran on {} processors: {}; their times (T_comp, wall) compare only on one",
            cpus.len(),
            list.join(", ")
        ));
    }
    let processors = cpus.into_iter().map(|(c, n)| (c.to_string(), n)).collect();
    (commits.into_iter().collect(), processors)
}
