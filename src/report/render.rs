//! The report's text: Markdown and self-contained HTML in the paper's
//! layout, the summary as CSV and JSON, and the terminal's main table.

use super::analysis::{GroupReport, Metric};

/// `mean +- sd` with the metric's precision.
fn cell(metric: Metric, (m, s): (f64, f64)) -> String {
    let p = match metric {
        Metric::Coverage | Metric::Auc => 4,
        Metric::Entropy => 0,
        _ => 2,
    };
    if s.is_finite() {
        format!("{m:.p$} ± {s:.p$}")
    } else {
        format!("{m:.p$}")
    }
}

/// Index of the best row of a metric (None when no row has a value).
fn best(g: &GroupReport, metric: Metric) -> Option<usize> {
    let vals: Vec<f64> = g.rows.iter().map(|r| r.metrics[&metric].0).collect();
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

/// The main table as rows of cells (best marked with `mark`).
fn table(g: &GroupReport, mark: &dyn Fn(&str) -> String) -> (Vec<String>, Vec<Vec<String>>) {
    let mut head = vec!["method".to_string(), "n".to_string()];
    head.extend(Metric::ALL.iter().map(|m| m.name().to_string()));
    let bests: Vec<Option<usize>> = Metric::ALL.iter().map(|m| best(g, *m)).collect();
    let rows = g
        .rows
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let mut row = vec![r.method.clone(), r.n.to_string()];
            for (j, m) in Metric::ALL.iter().enumerate() {
                let c = cell(*m, r.metrics[m]);
                row.push(if bests[j] == Some(i) && g.rows.len() > 1 { mark(&c) } else { c });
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
            let f = |v: f64| match c.metric {
                Metric::Coverage | Metric::Auc => format!("{v:.4}"),
                Metric::Entropy => format!("{v:.0}"),
                _ => format!("{v:.2}"),
            };
            vec![
                format!("{} - {}", c.method, c.against),
                c.metric.name().to_string(),
                f(r.median),
                format!("[{}, {}]", f(r.hdi.0), f(r.hdi.1)),
                format!("±{}", f(r.rope.half_width)),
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

fn md_table(head: &[String], rows: &[Vec<String>]) -> String {
    let mut s = format!("| {} |\n|{}\n", head.join(" | "), " --- |".repeat(head.len()));
    for r in rows {
        s += &format!("| {} |\n", r.join(" | "));
    }
    s
}

/// The report as Markdown; `figures` are per group: (caption, relative path).
pub fn markdown(groups: &[GroupReport], figures: &[Vec<(String, String)>], problems: &[String], took_s: f64) -> String {
    let mut s = String::from("# focusnbv report\n\n");
    s += "Metrics at NBV K over the objects every method has (paired by object and seed): mean ± sd, best in bold. \
          Bayesian comparisons: difference of means (first method − second, for every pair) under a Student-t likelihood (Kruschke's BEST, \
          paired), median and 95 % HDI, ROPE coverage/AUC ±0.01, entropy ±1 % of the box's largest entropy, times ±5 % \
          of the baseline's mean T_total.\n\n";
    for (g, figs) in groups.iter().zip(figures) {
        s += &format!("## {}\n\nNBV {}; {} paired object(s).\n\n", g.key.label(), g.nbv, g.paired.len());
        let (head, rows) = table(g, &|c| format!("**{c}**"));
        s += &md_table(&head, &rows);
        if !g.comparisons.is_empty() {
            s += "\n";
            let head: Vec<String> = COMPARISON_HEAD.iter().map(|h| h.to_string()).collect();
            s += &md_table(&head, &comparison_rows(g));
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

fn html_table(head: &[String], rows: &[Vec<String>]) -> String {
    let mut s = String::from("<table><tr>");
    for h in head {
        s += &format!("<th>{}</th>", esc(h));
    }
    s += "</tr>";
    for r in rows {
        s += "<tr>";
        for c in r {
            // cells marked best arrive wrapped in <b>
            s += &format!("<td>{c}</td>");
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
         </style></head><body><h1>focusnbv report</h1>",
    );
    s += "<p>Metrics at NBV K over the objects every method has (paired by object and seed): mean ± sd, best in bold. \
          Bayesian comparisons: Kruschke's BEST on paired differences; ROPE coverage/AUC ±0.01, entropy ±1 % of the \
          box's largest entropy, times ±5 % of the baseline's mean T_total.</p>";
    for (g, figs) in groups.iter().zip(svgs) {
        s += &format!("<h2>{}</h2><p>NBV {}; {} paired object(s).</p>", esc(&g.key.label()), g.nbv, g.paired.len());
        let (head, rows) = table(g, &|c| format!("<b>{}</b>", esc(c)));
        let rows: Vec<Vec<String>> = rows
            .into_iter()
            .map(|r| r.into_iter().map(|c| if c.starts_with("<b>") { c } else { esc(&c) }).collect())
            .collect();
        s += &html_table(&head, &rows);
        if !g.comparisons.is_empty() {
            let head: Vec<String> = COMPARISON_HEAD.iter().map(|h| h.to_string()).collect();
            let rows: Vec<Vec<String>> =
                comparison_rows(g).into_iter().map(|r| r.iter().map(|c| esc(c)).collect()).collect();
            s += &html_table(&head, &rows);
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

/// One CSV row per group and method.
pub fn summary_csv(groups: &[GroupReport]) -> String {
    let mut s = String::from("variant,robot,scene,method,nbv,n");
    for m in Metric::ALL {
        s += &format!(",{0}_mean,{0}_sd", m.name().to_lowercase());
    }
    s += "\n";
    for g in groups {
        for r in &g.rows {
            s += &format!("{},{},{},{},{},{}", g.key.variant, g.key.robot, g.key.scene, r.method, g.nbv, r.n);
            for m in Metric::ALL {
                let (a, b) = r.metrics[&m];
                s += &format!(",{a},{b}");
            }
            s += "\n";
        }
    }
    s
}

/// The main tables for a terminal.
pub fn terminal(groups: &[GroupReport]) -> String {
    let mut s = String::new();
    for g in groups {
        s += &format!("{}  (NBV {}, {} paired objects)\n", g.key.label(), g.nbv, g.paired.len());
        let (head, rows) = table(g, &|c| format!("*{c}"));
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
