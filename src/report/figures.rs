//! The report's figures with plotters, each as SVG and PNG: the per-NBV
//! curves with a band of one sd (the paper's Fig. 5), the posteriors of the
//! differences of means with their HDI and ROPE (Fig. 6), and per-object
//! coverage of each method against the baseline.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::analysis::{GroupReport, Metric};
use crate::error::{Error, Result};

fn fig_err<E: std::fmt::Debug>(e: E) -> Error {
    Error::Runtime(format!("drawing a figure: {e:?}"))
}

/// A figure that draws on any plotters backend.
trait Draw {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>;
}

/// `stem` with `.ext` appended: a stem may hold dots of its own (a variant
/// named `period0.25`), which `with_extension` would cut off.
fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut s = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// Draws `fig` into `stem.svg` and `stem.png` of `size` pixels; returns the SVG's path.
fn both(stem: &Path, size: (u32, u32), fig: &impl Draw) -> Result<PathBuf> {
    crate::font::register()?;
    let svg = with_suffix(stem, "svg");
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        fig.draw(&root)?;
        root.present().map_err(fig_err)?;
    }
    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        fig.draw(&root)?;
        root.present().map_err(fig_err)?;
    }
    crate::util::write_rgb_png(&with_suffix(stem, "png"), size, &rgb)?;
    Ok(svg)
}

fn colour(i: usize) -> RGBColor {
    const C: [RGBColor; 6] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
    ];
    C[i % C.len()]
}

/// A method's colour, the same in every figure: by its place in
/// [`crate::episode::Method::ALL`] (other names after them, in order of use).
fn method_colour(method: &str, others: &[&str]) -> RGBColor {
    let all = crate::episode::Method::ALL;
    let i = all
        .iter()
        .position(|m| m.name() == method)
        .unwrap_or_else(|| all.len() + others.iter().position(|m| *m == method).unwrap_or(0));
    colour(i)
}

/// Tick labels that read: 3 significant digits, no "3000000.0".
fn tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else if a >= 0.1 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    }
}

/// How a metric's values are shown on an axis: entropy in thousands of nats
/// (as the paper's tables), the others as they are.
fn axis_scale(metric: Metric) -> (f64, &'static str) {
    match metric {
        Metric::Entropy => (1e-3, "entropy (10³ nats)"),
        Metric::Coverage => (1.0, "coverage"),
        Metric::Auc => (1.0, "AUC"),
        Metric::TTotal => (1.0, "T_total (s)"),
        Metric::TComp => (1.0, "T_comp (s)"),
        Metric::TExec => (1.0, "T_exec (s)"),
        Metric::Accuracy => (1.0, "accuracy"),
    }
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * (1.0 + hi.abs()));
    (lo - pad, hi + pad)
}

/// Per-NBV curves of coverage, entropy and cumulative T_total (and accuracy
/// where every method has it), mean +- sd per method.
pub fn curves(g: &GroupReport, stem: &Path) -> Result<PathBuf> {
    let panels = 3 + usize::from(with_accuracy(g));
    both(stem, (500 * panels as u32, 420), &Curves(g))
}

fn with_accuracy(g: &GroupReport) -> bool {
    !g.rows.is_empty() && g.rows.iter().all(|r| r.accuracy_curve.is_some())
}

struct Curves<'a>(&'a GroupReport);

/// A method row's curve: per step, mean and sd.
type Curve = fn(&super::analysis::MethodRow) -> Option<&Vec<(f64, f64)>>;

impl Draw for Curves<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let g = self.0;
        let mut panels: Vec<(Metric, Curve)> = vec![
            (Metric::Coverage, |r| Some(&r.coverage_curve)),
            (Metric::Entropy, |r| Some(&r.entropy_curve)),
            (Metric::TTotal, |r| Some(&r.time_curve)),
        ];
        if with_accuracy(g) {
            panels.push((Metric::Accuracy, |r| r.accuracy_curve.as_ref()));
        }
        let names: Vec<&str> = g.rows.iter().map(|r| r.method.as_str()).collect();
        root.fill(&WHITE).map_err(fig_err)?;
        let areas = root.split_evenly((1, panels.len()));
        for (area, (metric, get)) in areas.iter().zip(panels.iter()) {
            let (scale, title) = axis_scale(*metric);
            let (lo, hi) = range(
                g.rows
                    .iter()
                    .filter_map(get)
                    .flat_map(|c| c.iter().flat_map(|(m, s)| [m - s.max(0.0), m + s.max(0.0), *m])),
            );
            let mut chart = ChartBuilder::on(area)
                .caption(title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(32)
                .y_label_area_size(60)
                .build_cartesian_2d(0f64..g.nbv.max(1) as f64, lo..hi)
                .map_err(fig_err)?;
            chart
                .configure_mesh()
                .x_desc("NBV")
                .x_labels(g.nbv + 1)
                .x_label_formatter(&|x| format!("{x:.0}"))
                .y_label_formatter(&|y| tick(y * scale))
                .draw()
                .map_err(fig_err)?;
            for r in &g.rows {
                let c = method_colour(&r.method, &names);
                let Some(pts) = get(r) else { continue };
                let sd = |s: f64| if s.is_finite() { s } else { 0.0 };
                let mut band: Vec<(f64, f64)> =
                    pts.iter().enumerate().map(|(k, (m, s))| (k as f64, m + sd(*s))).collect();
                band.extend(pts.iter().enumerate().rev().map(|(k, (m, s))| (k as f64, m - sd(*s))));
                chart.draw_series(std::iter::once(Polygon::new(band, c.mix(0.15)))).map_err(fig_err)?;
                chart
                    .draw_series(LineSeries::new(
                        pts.iter().enumerate().map(|(k, (m, _))| (k as f64, *m)),
                        c.stroke_width(2),
                    ))
                    .map_err(fig_err)?
                    .label(r.method.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 13))
                .draw()
                .map_err(fig_err)?;
        }
        Ok(())
    }
}

/// The posterior of each comparison: a histogram, the 95 % HDI and the ROPE.
pub fn posteriors(g: &GroupReport, stem: &Path) -> Result<Option<PathBuf>> {
    if g.comparisons.is_empty() {
        return Ok(None);
    }
    let methods: Vec<(&str, &str)> = {
        let mut m: Vec<(&str, &str)> = g.comparisons.iter().map(|c| (c.method.as_str(), c.against.as_str())).collect();
        m.dedup();
        m
    };
    let cols = Metric::ALL.len();
    let size = (300 * cols as u32, 220 * methods.len() as u32);
    both(stem, size, &Posteriors(g, methods)).map(Some)
}

struct Posteriors<'a>(&'a GroupReport, Vec<(&'a str, &'a str)>);

impl Draw for Posteriors<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let (g, methods) = (self.0, &self.1);
        let cols = Metric::ALL.len();
        root.fill(&WHITE).map_err(fig_err)?;
        let areas = root.split_evenly((methods.len(), cols));
        let names: Vec<&str> = g.rows.iter().map(|r| r.method.as_str()).collect();
        for (i, (m, against)) in methods.iter().enumerate() {
            for (j, met) in Metric::ALL.iter().enumerate() {
                let area = &areas[i * cols + j];
                let Some(c) =
                    g.comparisons.iter().find(|c| c.method == *m && c.against == *against && c.metric == *met)
                else {
                    continue;
                };
                let r = &c.result;
                let rope = r.rope.half_width;
                // the middle 99 % of the draws (t tails reach far), the HDI and the ROPE
                let mut sorted = r.mu_draws.clone();
                sorted.sort_by(|a, b| a.total_cmp(b));
                let q = |p: f64| sorted[((sorted.len() - 1) as f64 * p) as usize];
                let (lo, hi) = range([q(0.005), q(0.995), -rope, rope, r.hdi.0, r.hdi.1].into_iter());
                let draws: Vec<f64> = sorted.iter().copied().filter(|v| *v >= lo && *v <= hi).collect();
                let bins = 50;
                let w = (hi - lo) / bins as f64;
                let mut counts = vec![0usize; bins];
                for v in &draws {
                    counts[(((v - lo) / w) as usize).min(bins - 1)] += 1;
                }
                let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.15;
                // a log ratio is shown as its factor, entropy in thousands
                let caption = if c.ratio {
                    format!("{m} / {against}: {} (factor)", met.name())
                } else {
                    format!("{m} - {against}: {}", axis_scale(*met).1)
                };
                let mut chart = ChartBuilder::on(area)
                    .caption(caption, ("sans-serif", 14))
                    .margin(8)
                    .x_label_area_size(28)
                    .y_label_area_size(10)
                    .build_cartesian_2d(lo..hi, 0f64..top)
                    .map_err(fig_err)?;
                let (ratio, scale) = (c.ratio, axis_scale(*met).0);
                chart
                    .configure_mesh()
                    .disable_y_mesh()
                    .y_labels(0)
                    .x_labels(4)
                    .x_label_formatter(&|x| if ratio { format!("×{}", tick(x.exp())) } else { tick(x * scale) })
                    .draw()
                    .map_err(fig_err)?;
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(-rope, 0.0), (rope, top)],
                        RGBColor(160, 160, 160).mix(0.3).filled(),
                    )))
                    .map_err(fig_err)?;
                chart
                    .draw_series(counts.iter().enumerate().map(|(b, n)| {
                        let x0 = lo + b as f64 * w;
                        Rectangle::new([(x0, 0.0), (x0 + w, *n as f64)], method_colour(m, &names).mix(0.6).filled())
                    }))
                    .map_err(fig_err)?;
                chart
                    .draw_series(LineSeries::new([(r.hdi.0, top * 0.05), (r.hdi.1, top * 0.05)], BLACK.stroke_width(4)))
                    .map_err(fig_err)?;
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("{} (P_rope {:.2})", r.verdict.name(), r.p_rope),
                        (lo + (hi - lo) * 0.03, top * 0.97),
                        ("sans-serif", 12),
                    )))
                    .map_err(fig_err)?;
            }
        }
        Ok(())
    }
}

/// Per-object coverage at NBV K: each method (y) against the baseline (x).
pub fn scatter(g: &GroupReport, stem: &Path) -> Result<Option<PathBuf>> {
    if g.scatter.is_empty() {
        return Ok(None);
    }
    let methods: Vec<String> = {
        let mut m: Vec<String> = g.scatter.iter().map(|s| s.2.clone()).collect();
        m.dedup();
        m
    };
    both(stem, (560, 520), &Scatter(g, methods)).map(Some)
}

struct Scatter<'a>(&'a GroupReport, Vec<String>);

impl Draw for Scatter<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let (g, methods) = (self.0, &self.1);
        let (lo, hi) = range(g.scatter.iter().flat_map(|s| [s.1, s.3]));
        root.fill(&WHITE).map_err(fig_err)?;
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!("coverage at NBV {}: method vs {}", g.nbv, g.baseline.as_deref().unwrap_or("?")),
                ("sans-serif", 16),
            )
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(lo..hi, lo..hi)
            .map_err(fig_err)?;
        chart
            .configure_mesh()
            .x_desc(g.baseline.clone().unwrap_or_default())
            .y_desc("method")
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .draw()
            .map_err(fig_err)?;
        chart.draw_series(LineSeries::new([(lo, lo), (hi, hi)], BLACK.mix(0.4))).map_err(fig_err)?;
        let names: Vec<&str> = g.rows.iter().map(|r| r.method.as_str()).collect();
        for m in methods {
            let c = method_colour(m, &names);
            chart
                .draw_series(g.scatter.iter().filter(|s| &s.2 == m).map(|s| Circle::new((s.1, s.3), 5, c.filled())))
                .map_err(fig_err)?
                .label(m.clone())
                .legend(move |(x, y)| Circle::new((x + 8, y), 5, c.filled()));
        }
        chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(fig_err)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Blank;
    impl Draw for Blank {
        fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
            root.fill(&WHITE).map_err(fig_err)
        }
    }

    /// Variants named with a dot (`period0.25`, `period0.5`) keep their own
    /// figures: the dot is not taken for an extension.
    #[test]
    fn figure_names_keep_every_dot_of_their_variant() {
        let dir = tempfile::tempdir().unwrap();
        let a = both(&dir.path().join("curves_period0.25_wheeled_free"), (8, 8), &Blank).unwrap();
        let b = both(&dir.path().join("curves_period0.5_wheeled_free"), (8, 8), &Blank).unwrap();
        assert_eq!(a.file_name().unwrap(), "curves_period0.25_wheeled_free.svg");
        assert_ne!(a, b);
        for p in [&a, &b] {
            assert!(p.exists() && p.with_extension("png").exists(), "{p:?}");
        }
    }
}
