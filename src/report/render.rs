//! The report's text: Markdown and self-contained HTML in the paper's
//! layout, the summary as CSV and JSON, and the terminal's main table.

use super::analysis::{GroupReport, Metric};

/// A value of a metric at the metric's precision.
fn num(metric: Metric, v: f64) -> String {
    let p = match metric {
        Metric::Coverage | Metric::Auc | Metric::Accuracy => 4,
        Metric::Entropy => 0,
        _ => 2,
    };
    format!("{v:.p$}")
}

/// `mean +- sd` at the metric's precision.
fn cell(metric: Metric, (m, s): (f64, f64)) -> String {
    if s.is_finite() {
        format!("{} ± {}", num(metric, m), num(metric, s))
    } else {
        num(metric, m)
    }
}

/// Index of the best row of a metric (None when no row has a value).
fn best(g: &GroupReport, metric: Metric) -> Option<usize> {
    let vals: Vec<f64> = g.rows.iter().map(|r| r.metrics.get(&metric).map_or(f64::NAN, |v| v.0)).collect();
    let mut b: Option<usize> = None;
    for (i, v) in vals.iter().enumerate() {
        if !v.is_finite() {
            continue;
        }
        let better = match b {
            None => true,
            Some(j) => {
                if metric.higher_is_better() {
                    *v > vals[j]
                } else {
                    *v < vals[j]
                }
            }
        };
        if better {
            b = Some(i);
        }
    }
    b
}

/// The main table as rows of cells, each with whether it is its column's best.
fn table(g: &GroupReport) -> (Vec<String>, Vec<Vec<(String, bool)>>) {
    let mut head = vec!["method".to_string(), "n".to_string()];
    let columns = g.columns();
    head.extend(columns.iter().map(|m| m.name().to_string()));
    let bests: Vec<Option<usize>> = columns.iter().map(|m| best(g, *m)).collect();
    let rows = g
        .rows
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let mut row = vec![(r.method.clone(), false), (r.n.to_string(), false)];
            for (j, m) in columns.iter().enumerate() {
                let v = r.metrics.get(m).copied().unwrap_or((f64::NAN, f64::NAN));
                row.push((cell(*m, v), bests[j] == Some(i) && g.rows.len() > 1));
            }
            row
        })
        .collect();
    (head, rows)
}

fn comparison_rows(g: &GroupReport) -> Vec<Vec<String>> {
    g.comparisons
        .iter()
        .map(|c| {
            let r = &c.result;
            // a log ratio reads as the factor method / against
            let f = |v: f64| if c.ratio { format!("×{:.3}", v.exp()) } else { num(c.metric, v) };
            let (name, rope) = if c.ratio {
                (format!("{} / {}", c.method, c.against), format!("×/÷{:.2}", r.rope.half_width.exp()))
            } else {
                (format!("{} - {}", c.method, c.against), format!("±{}", num(c.metric, r.rope.half_width)))
            };
            vec![
                name,
                c.metric.name().to_string(),
                f(r.median),
                format!("[{}, {}]", f(r.hdi.0), f(r.hdi.1)),
                rope,
                format!("{:.3}", r.p_rope),
                format!("{:.3}", r.p_positive),
                r.verdict.name().to_string(),
                format!("{:.3}", r.rhat.iter().cloned().fold(0.0, f64::max)),
                format!("{:.0}", r.ess[0]),
            ]
        })
        .collect()
}

const COMPARISON_HEAD: [&str; 10] =
    ["comparison", "metric", "median", "95% HDI", "ROPE", "P(ROPE)", "P(>0)", "verdict", "R-hat", "ESS"];

/// A Markdown table cell: `|` would end the cell.
fn md(s: &str) -> String {
    s.replace('|', "\\|")
}

fn md_table(head: &[String], rows: &[Vec<(String, bool)>]) -> String {
    let mut s = format!("| {} |\n|{}\n", head.join(" | "), " --- |".repeat(head.len()));
    for r in rows {
        let cells: Vec<String> =
            r.iter().map(|(c, best)| if *best { format!("**{}**", md(c)) } else { md(c) }).collect();
        s += &format!("| {} |\n", cells.join(" | "));
    }
    s
}

fn plain(rows: Vec<Vec<String>>) -> Vec<Vec<(String, bool)>> {
    rows.into_iter().map(|r| r.into_iter().map(|c| (c, false)).collect()).collect()
}

/// "computed by commit C (n episodes), ..." and, where results record it,
/// "on processor P (n episodes)".
fn commits(g: &GroupReport) -> String {
    let counted = |v: &[(String, usize)]| v.iter().map(|(c, n)| format!("{c} ({n} episodes)")).collect::<Vec<_>>();
    let word = if g.commits.len() == 1 { "commit" } else { "commits" };
    let mut s = format!("computed by {word} {}", counted(&g.commits).join(", "));
    if !g.processors.is_empty() {
        let word = if g.processors.len() == 1 { "processor" } else { "processors" };
        s += &format!(" on {word} {}", counted(&g.processors).join(", "));
    }
    s
}

/// The report as Markdown; `figures` are per group: (caption, relative path).
pub fn markdown(groups: &[GroupReport], figures: &[Vec<(String, String)>], problems: &[String], took_s: f64) -> String {
    let mut s = String::from("# focusnbv report\n\n");
    s += "Metrics at NBV K over the objects every method has (paired by object and seed): mean ± sd, best in bold. \
          Bayesian comparisons: difference of means (first method − second, for every pair) under a Student-t likelihood (Kruschke's BEST, \
          paired), median and 95 % HDI, ROPE coverage/AUC ±0.01, entropy ±1 % of the box's largest entropy, times ±5 % \
          of the baseline's mean T_total; T_comp as a ratio (BEST on the paired log ratio, median and HDI as factors, ROPE a factor \
          within 1.05; the paper states it as \"times faster\").\n\n";
    for (g, figs) in groups.iter().zip(figures) {
        s +=
            &format!("## {}\n\nNBV {}; {} paired object(s); {}.\n\n", g.key.label(), g.nbv, g.paired.len(), commits(g));
        let (head, rows) = table(g);
        s += &md_table(&head, &rows);
        if !g.comparisons.is_empty() {
            s += "\n";
            let head: Vec<String> = COMPARISON_HEAD.iter().map(|h| h.to_string()).collect();
            s += &md_table(&head, &plain(comparison_rows(g)));
        }
        for (cap, path) in figs {
            s += &format!("\n![{cap}]({path})\n");
        }
        if !g.notes.is_empty() {
            s += "\nNotes:\n\n";
            for n in &g.notes {
                s += &format!("- {n}\n");
            }
        }
        s += "\n";
    }
    if !problems.is_empty() {
        s += "## Incomplete or failed runs\n\n";
        for p in problems {
            s += &format!("- {p}\n");
        }
        s += "\n";
    }
    s += &format!("Analysis: {took_s:.1} s.\n");
    s
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

fn html_table(head: &[String], rows: &[Vec<(String, bool)>]) -> String {
    let mut s = String::from("<table><tr>");
    for h in head {
        s += &format!("<th>{}</th>", esc(h));
    }
    s += "</tr>";
    for r in rows {
        s += "<tr>";
        for (c, best) in r {
            if *best {
                s += &format!("<td><b>{}</b></td>", esc(c));
            } else {
                s += &format!("<td>{}</td>", esc(c));
            }
        }
        s += "</tr>";
    }
    s + "</table>"
}

/// The report as one HTML file; `svgs` are per group: (caption, SVG text), inlined.
pub fn html(groups: &[GroupReport], svgs: &[Vec<(String, String)>], problems: &[String], took_s: f64) -> String {
    let mut s = String::from(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>focusnbv report</title><style>\
         body{font-family:sans-serif;max-width:1600px;margin:2em auto}table{border-collapse:collapse;margin:1em 0}\
         td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}figure{margin:1em 0}\
         figure svg{max-width:100%;height:auto}\
         </style></head><body><h1>focusnbv report</h1>",
    );
    s += "<p>Metrics at NBV K over the objects every method has (paired by object and seed): mean ± sd, best in bold. \
          Bayesian comparisons: Kruschke's BEST on paired differences; ROPE coverage/AUC ±0.01, entropy ±1 % of the \
          box's largest entropy, T_total and T_exec ±5 % of the baseline's mean T_total; T_comp as a ratio (BEST on the \
          paired log ratio, median and HDI as factors, ROPE a factor within 1.05).</p>";
    for (g, figs) in groups.iter().zip(svgs) {
        s += &format!(
            "<h2>{}</h2><p>NBV {}; {} paired object(s); {}.</p>",
            esc(&g.key.label()),
            g.nbv,
            g.paired.len(),
            esc(&commits(g))
        );
        let (head, rows) = table(g);
        s += &html_table(&head, &rows);
        if !g.comparisons.is_empty() {
            let head: Vec<String> = COMPARISON_HEAD.iter().map(|h| h.to_string()).collect();
            s += &html_table(&head, &plain(comparison_rows(g)));
        }
        for (cap, svg) in figs {
            // the SVG's own XML declaration is not allowed inside HTML
            let body = svg.find("<svg").map_or(svg.as_str(), |i| &svg[i..]);
            s += &format!("<figure>{body}<figcaption>{}</figcaption></figure>", esc(cap));
        }
        if !g.notes.is_empty() {
            s += "<p>Notes:</p><ul>";
            for n in &g.notes {
                s += &format!("<li>{}</li>", esc(n));
            }
            s += "</ul>";
        }
    }
    if !problems.is_empty() {
        s += "<h2>Incomplete or failed runs</h2><ul>";
        for p in problems {
            s += &format!("<li>{}</li>", esc(p));
        }
        s += "</ul>";
    }
    s + &format!("<p>Analysis: {took_s:.1} s.</p></body></html>\n")
}

/// One CSV row per group and method (quoted where a field needs it).
pub fn summary_csv(groups: &[GroupReport]) -> String {
    let mut w = csv::Writer::from_writer(vec![]);
    let mut head: Vec<String> = ["variant", "robot", "scene", "method", "nbv", "n"].map(String::from).to_vec();
    // accuracy's columns where a group has it (empty in the others)
    let columns: Vec<Metric> = Metric::COLUMNS
        .into_iter()
        .filter(|m| Metric::ALL.contains(m) || groups.iter().any(|g| g.columns().contains(m)))
        .collect();
    for &m in &columns {
        head.push(format!("{}_mean", m.name().to_lowercase()));
        head.push(format!("{}_sd", m.name().to_lowercase()));
    }
    let _ = w.write_record(&head);
    for g in groups {
        for r in &g.rows {
            let mut row = vec![
                g.key.variant.clone(),
                g.key.robot.clone(),
                g.key.scene.clone(),
                r.method.clone(),
                g.nbv.to_string(),
                r.n.to_string(),
            ];
            for m in &columns {
                match r.metrics.get(m) {
                    Some((a, b)) => {
                        row.push(a.to_string());
                        row.push(b.to_string());
                    }
                    None => row.extend([String::new(), String::new()]),
                }
            }
            let _ = w.write_record(&row);
        }
    }
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}

/// The main tables for a terminal.
pub fn terminal(groups: &[GroupReport]) -> String {
    let mut s = String::new();
    for g in groups {
        s += &format!("{}  (NBV {}, {} paired objects)\n", g.key.label(), g.nbv, g.paired.len());
        let (head, rows) = table(g);
        let rows: Vec<Vec<String>> = rows
            .into_iter()
            .map(|r| r.into_iter().map(|(c, b)| if b { format!("*{c}") } else { c }).collect())
            .collect();
        let widths: Vec<usize> = (0..head.len())
            .map(|j| rows.iter().map(|r| r[j].chars().count()).chain([head[j].len()]).max().unwrap_or(0))
            .collect();
        let line = |cells: &[String]| -> String {
            cells.iter().zip(&widths).map(|(c, w)| format!("{c:>w$}")).collect::<Vec<_>>().join("  ") + "\n"
        };
        s += &line(&head);
        for r in &rows {
            s += &line(r);
        }
        for c in &g.comparisons {
            if c.metric == Metric::Coverage {
                let r = &c.result;
                s += &format!(
                    "  coverage {} - {}: median {:+.4}, 95% HDI [{:+.4}, {:+.4}], P(ROPE) {:.2}: {}\n",
                    c.method,
                    c.against,
                    r.median,
                    r.hdi.0,
                    r.hdi.1,
                    r.p_rope,
                    r.verdict.name()
                );
            }
        }
        for n in &g.notes {
            s += &format!("  note: {n}\n");
        }
        s += "\n";
    }
    s
}
