#!/usr/bin/env python3
"""Writes results/README.md: the paper's tables as this program measures them
(from results/<campaign>/report/summary.json, which `make results` writes)
beside the paper's own numbers, and the claims of its abstract and conclusion.

    scripts/results_readme.py [RESULTS_DIR]

The paper's numbers below are copied from its Tables II, III, IV and V
("Object-Reconstruction-Aware Whole-body Control of Mobile Manipulators",
the paper the program implements); nothing here is computed from them."""
import json
import os
import sys
import tomllib

ROOT = sys.argv[1] if len(sys.argv) > 1 else "results"
METRICS = [("coverage", "coverage", 3), ("auc", "AUC", 3), ("entropy", "entropy (10³)", 1),
           ("t_comp", "T_comp (s)", 1), ("t_exec", "T_exec (s)", 1), ("t_total", "T_total (s)", 1)]
# (mean, sd); entropy in thousands as the paper prints it
PAPER_T2 = {
    "focus": {"coverage": (0.833, 0.093), "auc": (0.684, 0.083), "entropy": (1796.25, 128.95),
              "t_comp": (11.7, 3.24), "t_exec": (588.76, 124.43), "t_total": (600.46, 126.72)},
    "sampling": {"coverage": (0.84, 0.094), "auc": (0.693, 0.086), "entropy": (1805.75, 123.30),
                 "t_comp": (203.61, 74.03), "t_exec": (629.81, 136.74), "t_total": (833.42, 205.05)},
    "no_path": {"coverage": (0.794, 0.103), "auc": (0.613, 0.103), "entropy": (1989.85, 155.32),
                "t_comp": None, "t_exec": (555.37, 81.65), "t_total": (555.37, 81.65)},
}
PAPER_T4 = {
    "no_path": {"coverage": (0.794, 0.103), "auc": (0.613, 0.103), "entropy": (1989.85, 155.32), "t_total": (555.37, 81.65)},
    "only_visibility": {"coverage": (0.798, 0.101), "auc": (0.622, 0.097), "entropy": (2051.85, 148.2), "t_total": (551.46, 93.75)},
    "focus": {"coverage": (0.833, 0.093), "auc": (0.684, 0.083), "entropy": (1796.25, 128.95), "t_total": (600.46, 126.72)},
}
PAPER_T5 = {
    "free": {"coverage": (0.844, 0.078), "auc": (0.699, 0.075), "entropy": (1770.51, 71.141), "t_total": (600.93, 139.01)},
    "cluttered": {"coverage": (0.862, 0.069), "auc": (0.71, 0.068), "entropy": (1719.60, 67.974), "t_total": (942.57, 193.24)},
}

# Table III: each variant as our campaign names it (scripts/table3_subset.toml)
PAPER_T3 = {
    "res0.12": ("FoV (74°, 60°), planning resolution 0.12 m", {
        "focus": {"coverage": (0.826, 0.093), "auc": (0.679, 0.09), "entropy": (1825.21, 121.096),
                  "t_comp": (3.27, 1.02), "t_exec": (577.69, 164.07), "t_total": (580.96, 164.89)},
        "sampling": {"coverage": (0.828, 0.092), "auc": (0.683, 0.085), "entropy": (1848.14, 117.952),
                     "t_comp": (63.31, 28.77), "t_exec": (639.18, 215.67), "t_total": (702.49, 241.78)},
        "no_path": {"coverage": (0.794, 0.103), "auc": (0.61, 0.103), "entropy": (1989.85, 155.32),
                    "t_comp": None, "t_exec": (555.37, 81.65), "t_total": (555.37, 81.65)}}),
    "fov60x48": ("FoV (60°, 48°), 0.03 m", {
        "focus": {"coverage": (0.806, 0.1), "auc": (0.657, 0.09), "entropy": (1880.64, 133.466),
                  "t_comp": (11.81, 2.70), "t_exec": (588.18, 105.43), "t_total": (599.99, 107.09)},
        "sampling": {"coverage": (0.814, 0.1), "auc": (0.665, 0.089), "entropy": (1911.60, 146.925),
                     "t_comp": (136.59, 53.16), "t_exec": (626.52, 139.45), "t_total": (763.11, 188.64)},
        "no_path": {"coverage": (0.76, 0.113), "auc": (0.561, 0.108), "entropy": (2109.81, 168.758),
                    "t_comp": None, "t_exec": (547.66, 86.0), "t_total": (547.66, 86.0)}}),
    "fov45x36": ("FoV (45°, 36°), 0.03 m", {
        "focus": {"coverage": (0.78, 0.107), "auc": (0.62, 0.099), "entropy": (2024.99, 133.559),
                  "t_comp": (12.57, 2.65), "t_exec": (604.31, 101.69), "t_total": (616.88, 103.31)},
        "sampling": {"coverage": (0.78, 0.106), "auc": (0.616, 0.1), "entropy": (2080.97, 143.440),
                     "t_comp": (77.98, 26.08), "t_exec": (637.39, 118.17), "t_total": (715.37, 138.96)},
        "no_path": {"coverage": (0.701, 0.127), "auc": (0.486, 0.117), "entropy": (2252.76, 161.614),
                    "t_comp": None, "t_exec": (547.76, 87.25), "t_total": (547.76, 87.25)}}),
}


def summary(campaign, report="report"):
    p = os.path.join(ROOT, campaign, report, "summary.json")
    return json.load(open(p)) if os.path.exists(p) else None


def counts(campaign):
    """(complete runs, runs in the spec) from the campaign folder."""
    d = os.path.join(ROOT, campaign)
    if not os.path.exists(os.path.join(d, "campaign.toml")):
        return None
    done = 0
    for dirpath, _, files in os.walk(os.path.join(d, "runs")):
        if "result.json" in files:
            try:
                done += json.load(open(os.path.join(dirpath, "result.json"))).get("complete", False)
            except ValueError:
                pass
    with open(os.path.join(d, "campaign.toml"), "rb") as f:
        spec = tomllib.load(f)
    # every combination of the spec's lists, per variant (src/campaign/spec.rs)
    runs = len(spec.get("variants", {"default": []}))
    for key in ("robots", "objects", "methods", "seeds", "scenes"):
        runs *= len(spec.get(key, []))
    return done, runs


def fmt(metric, ms, digits):
    if ms is None:
        return "—"
    m, s = ms
    if s is None:  # one run: no spread
        return f"{m:.{digits}f}"
    return f"{m:.{digits}f} ({s:.{digits}f})"


def ours(row, metric):
    v = row["metrics"].get(metric)
    if v is None:
        return None
    m, s = v
    if metric == "entropy":
        m, s = m / 1000.0, None if s is None else s / 1000.0
    if metric == "t_comp" and m == 0:
        return None
    return (m, s)


def side_by_side(group, paper, methods, metrics):
    rows = {r["method"]: r for r in group["rows"]}
    head = "| metric | " + " | ".join(f"{m} ours | {m} paper" for m in methods) + " |"
    out = [head, "|" + " --- |" * (1 + 2 * len(methods))]
    for key, name, digits in metrics:
        cells = []
        for m in methods:
            cells.append(fmt(key, ours(rows[m], key), digits) if m in rows else "not run")
            p = paper.get(m, {}).get(key)
            cells.append(fmt(key, p, digits))
        out.append(f"| {name} | " + " | ".join(cells) + " |")
    n = {m: rows[m]["n"] for m in methods if m in rows}
    return "\n".join(out) + f"\n\nOurs: mean (sd) at NBV {group['nbv']} over {min(n.values()) if n else 0} paired objects.\n"


def comparisons(group):
    out = ["| comparison | metric | median | 95 % HDI | P(ROPE) | verdict |", "| --- | --- | --- | --- | --- | --- |"]
    for c in group["comparisons"]:
        r = c["result"]
        if c.get("ratio"):
            f = lambda v: f"×{pow(2.718281828459045, v):.3f}"
            name = f"{c['method']} / {c['against']}"
        else:
            scale = 1e-3 if c["metric"] == "entropy" else 1.0
            f = lambda v, s=scale: f"{v * s:+.4g}"
            name = f"{c['method']} − {c['against']}"
        out.append(f"| {name} | {c['metric']}{' (10³)' if c['metric'] == 'entropy' else ''} | {f(r['median'])} | "
                   f"[{f(r['hdi'][0])}, {f(r['hdi'][1])}] | {r['p_rope']:.3f} | {r['verdict']} |")
    return "\n".join(out) + "\n"


def find(group, method, against, metric):
    for c in group["comparisons"]:
        if c["metric"] == metric and {c["method"], c["against"]} == {method, against}:
            return c
    return None


def comp_factor(group):
    """How many times less T_comp focus takes than sampling (BEST's median, and its HDI), or None."""
    c = find(group, "focus", "sampling", "t_comp") if group else None
    if not c:
        return None
    sign = 1 if c["method"] == "focus" else -1
    fac = lambda v: pow(2.718281828459045, -sign * v)
    r = c["result"]
    return fac(r["median"]), fac(r["hdi"][1]), fac(r["hdi"][0])


def metrics_by_method(group):
    """{method: metrics} of a summary's group (empty for None)."""
    return {r["method"]: r["metrics"] for r in group["rows"]} if group else {}


def less_or_more(frac):
    """A fraction of sampling's T_total that focus saves, in words ("12.3 % less", "4.5 % more")."""
    return f"{100 * abs(frac):.1f} % {'less' if frac >= 0 else 'more'}"


def total_less(group, focus=None):
    """How much less T_total focus takes than sampling (a fraction), or None; `focus`: focus's
    metrics from elsewhere (a campaign that ran focus alone) against the group's sampling."""
    rows = metrics_by_method(group)
    focus = focus or rows.get("focus")
    if focus and "sampling" in rows:
        return 1 - focus["t_total"][0] / rows["sampling"]["t_total"][0]
    return None


SUBSET_N = 20  # Table III's stated subset (scripts/table3_subset.toml)


def objects_in(summ):
    """How many objects a summary's groups pair (the fewest of any group), or None."""
    ns = [len(g["paired"]) for g in (summ or {}).get("groups", [])]
    return min(ns) if ns else None


def t3_scope(t3):
    """Which objects Table III's runs are over, as a table's label says it."""
    n = objects_in(t3)
    return "Table III's subset" if n == SUBSET_N else f"Table III, {n} objects"


def table3_claims(t3, dth):
    """The T_comp and T_total claims, which span Table III's settings: each setting."""
    comp, total = [], []
    for variant in PAPER_T3:
        g = group_of(t3, variant=variant)
        f, less = comp_factor(g), total_less(g)
        if f:
            comp.append((variant, f))
        if less is not None:
            total.append((variant, less))
    out = []
    if comp:
        out.append("| T_comp 6.2 to 19.4 times faster, over Table III's settings | "
                   + ", ".join(f"{v} {f[0]:.1f}" for v, f in comp) + f" times ({t3_scope(t3)}) | "
                   + ("yes" if all(f[1] > 1 for _, f in comp) else "no") + " |")
    if total:
        # the d_th check ran focus alone: its T_total against fov45x36's sampling
        scaled = next((metrics_by_method(d).get("focus") for d in (dth or {}).get("groups", [])), None)
        less = total_less(group_of(t3, variant="fov45x36"), focus=scaled) if scaled else None
        note = f"; fov45x36 with d_th scaled to the FoV {less_or_more(less)}" if less is not None else ""
        held = sum(less > 0 for _, less in total)
        out.append("| T_total 13.8 to 27.9 % less than sampling, over Table III's settings | "
                   + ", ".join(f"{v} {less_or_more(less)}" for v, less in total) + f" ({t3_scope(t3)})"
                   + note + " | " + ("yes" if held == len(total) else f"in {held} of {len(total)} settings") + " |")
    return out


def claims(group, t3=None, dth=None):
    rows = metrics_by_method(group)
    out = ["| the paper's claim | ours | holds here? (direction; on the runs so far) |", "| --- | --- | --- |"]
    c = find(group, "focus", "sampling", "coverage")
    if c:
        r = c["result"]
        holds = {"equivalent": "yes", "different": "no"}.get(r["verdict"], "not decided (the HDI overlaps the ROPE's edge)")
        out.append(f"| focus and sampling practically equivalent in coverage, P(ROPE) 52.3 % | P(ROPE) "
                   f"{100 * r['p_rope']:.1f} %, median {r['median']:+.4f}, verdict {r['verdict']} | {holds} |")
    c = find(group, "focus", "sampling", "entropy")
    if c:
        r = c["result"]
        # BEST's reading: a difference is significant when the HDI lies outside the ROPE
        out.append(f"| no significant entropy difference, focus vs sampling | HDI [{r['hdi'][0] / 1e3:+.1f}, "
                   f"{r['hdi'][1] / 1e3:+.1f}] × 10³ (ROPE ±{r['rope']['half_width'] / 1e3:.1f}), verdict "
                   f"{r['verdict']} | {'no' if r['verdict'] == 'different' else 'yes'} |")
    f = comp_factor(group)
    if f:
        out.append(f"| T_comp 6.2 to 19.4 times faster than sampling | {f[0]:.1f} times (HDI "
                   f"{f[1]:.1f} to {f[2]:.1f}; Table II setting) | {'yes' if f[1] > 1 else 'no'} |")
    less = total_less(group)
    if less is not None:
        out.append(f"| T_total 13.8 to 27.9 % less than sampling | {less_or_more(less)} (Table II setting) | "
                   f"{'yes' if less > 0 else 'no'} |")
    out += table3_claims(t3, dth)
    if "focus" in rows and "no_path" in rows:
        f, n = rows["focus"], rows["no_path"]
        cov = f["coverage"][0] / n["coverage"][0] - 1
        ent = 1 - f["entropy"][0] / n["entropy"][0]
        tt = f["t_total"][0] / n["t_total"][0] - 1
        out.append(f"| vs no_path: coverage +4.9 % | {100 * cov:+.1f} % | {'yes' if cov > 0 else 'no'} |")
        out.append(f"| vs no_path: entropy −9.7 % | {-100 * ent:+.1f} % | {'yes' if ent > 0 else 'no'} |")
        out.append(f"| vs no_path: time +8.7 % | {100 * tt:+.1f} % | {'yes' if tt > 0 else 'no'} |")
    return "\n".join(out) + "\n"


# the noise campaign's variants (scripts/noise.toml), and Table II's ideal-camera runs of its objects
NOISE_MODELS = [("default", "ideal (Table II's runs)"), ("kinect_v1", "kinect_v1 (structured light)"),
                ("d435", "d435 (active stereo)"), ("tof", "tof (time of flight)")]


def signed(c, method):
    """A comparison's median and HDI as `method` minus the other (whichever way it was computed)."""
    r = c["result"]
    k = 1 if c["method"] == method else -1
    lo, hi = sorted((k * r["hdi"][0], k * r["hdi"][1]))
    return k * r["median"], lo, hi, r["verdict"], r["p_rope"]


def noise_claims(ns):
    """The claims table once per camera: coverage equivalence with sampling, AUC ahead of no_path,
    T_total below sampling's."""
    out = ["| camera | focus ≈ sampling in coverage (ROPE ±0.01) | focus ahead of no_path in AUC | "
           "focus faster than sampling in T_total |", "| --- | --- | --- | --- |"]
    for variant, name in NOISE_MODELS:
        g = group_of(ns, variant=variant)
        if not g:
            continue
        cells = []
        c = find(g, "focus", "sampling", "coverage")
        if c:
            m, lo, hi, v, p = signed(c, "focus")
            word = {"equivalent": "yes", "different": "no"}.get(v, "not decided")
            cells.append(f"{word}: median {m:+.4f}, HDI [{lo:+.4f}, {hi:+.4f}], P(ROPE) {100 * p:.1f} %")
        else:
            cells.append("—")
        c = find(g, "focus", "no_path", "auc")
        if c:
            m, lo, hi, v, p = signed(c, "focus")
            word = "yes" if lo > 0 and v == "different" else ("no" if hi < 0 else "not decided")
            cells.append(f"{word}: {m:+.4f}, HDI [{lo:+.4f}, {hi:+.4f}]")
        else:
            cells.append("—")
        c, less = find(g, "focus", "sampling", "t_total"), total_less(g)
        if c and less is not None:
            m, lo, hi, v, p = signed(c, "focus")
            word = "yes" if hi < 0 and v == "different" else ("no" if lo > 0 else "not decided")
            cells.append(f"{word}: {less_or_more(less)}, difference {m:+.0f} s, HDI [{lo:+.0f}, {hi:+.0f}] s")
        else:
            cells.append("—")
        out.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def noise_metrics(ns):
    """Coverage, AUC, accuracy and T_total at NBV 10, per camera and method."""
    out = ["| camera | method | objects | coverage | AUC | accuracy | T_total (s) |",
           "| --- | --- | --- | --- | --- | --- | --- |"]
    for variant, name in NOISE_MODELS:
        g = group_of(ns, variant=variant)
        for r in (g or {}).get("rows", []):
            acc = ours(r, "accuracy")
            cells = [fmt("coverage", ours(r, "coverage"), 3), fmt("auc", ours(r, "auc"), 3),
                     fmt("accuracy", acc, 4) if acc else "not recorded", fmt("t_total", ours(r, "t_total"), 1)]
            out.append(f"| {name} | {r['method']} | {r['n']} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def noise_section(ns):
    """The noise campaign (scripts/noise.toml): do the claims survive a real depth camera?"""
    out = ["## Depth noise: do the claims survive a real camera? (Table III's subset, 20 objects)", ""]
    if not ns or not ns.get("groups"):
        return out + ["Not run yet.", ""]
    return out + ["The three models of [docs/sensors.md](../docs/sensors.md) on Table III's 20 objects, beside "
                  "Table II's ideal-camera runs of the same objects (`results/noise/report`). Accuracy: the "
                  "fraction of the box's occupied cells within one voxel of the true surface (Table II's focus "
                  "and no_path runs predate the metric: not recorded; its sampling runs, rerun at results epoch 3, "
                  "record it).", "", noise_metrics(ns), "The claims, once per camera (BEST on the paired "
                  "differences, NBV 10):", "", noise_claims(ns)]


def main():
    s = ["# Results: the paper's tables as focusnbv measures them", "",
         "Generated by `scripts/results_readme.py` from `results/<campaign>/report/summary.json` "
         "(`make results` regenerates every report from the committed runs). Paper: Tables II to V of "
         "the paper; ours: the same protocol on the 114-object library (see [docs/episode.md](../docs/episode.md#coverage-and-its-ground-truth) for "
         "what our coverage counts). Each report lists the commits that computed its episodes.", ""]
    status = ["| campaign | complete runs | runs |", "| --- | --- | --- |"]
    # the runs each campaign's spec lists (table3's default variant is Table II's)
    for c in ["table2", "table4", "table5", "table3", "table3_dth", "legged", "legged_handbuilt", "robots",
              "sensitivity", "table5_paths", "table5_corridor", "noise"]:
        n = counts(c)
        status.append(f"| {c} | {n[0] if n else 0} | {n[1] if n else 'not run'} |")
    s += ["## Status", ""] + status + [""]
    t2 = summary("table2")
    if t2 and t2["groups"]:
        g = t2["groups"][0]
        s += ["## Table II: focus, sampling, no_path (wheeled, free, NBV 10)", "",
              side_by_side(g, PAPER_T2, ["focus", "sampling", "no_path"], METRICS),
              "### Fig. 6: differences of means (BEST; T_comp as a factor)", "", comparisons(g),
              "### Fig. 5: the curves", "", "![curves](table2/report/figures/curves_default_wheeled_free.png)", "",
              "### The claims of the abstract and conclusion", "", claims(g, summary("table3"), summary("table3_dth"))]
    else:
        s += ["## Table II", "", "Not run yet.", ""]
    t4 = summary("table4")
    if t4 and t4["groups"]:
        s += ["## Table IV: the ablations (only_focus moves exactly as no_path: its episodes are no_path's)", "",
              side_by_side(t4["groups"][0], PAPER_T4, ["no_path", "only_visibility", "focus"],
                           [m for m in METRICS if m[0] in ("coverage", "auc", "entropy", "t_total")])]
    else:
        s += ["## Table IV", "", "Not run yet.", ""]
    t5 = summary("table5")
    if t5 and t5["groups"]:
        by = {g["scene"] if "scene" in g else g["key"]["scene"]: g for g in t5["groups"]}
        s += ["## Table V: focus without and with obstacles (20 objects)", ""]
        head = ["| metric | free ours | free paper | cluttered ours | cluttered paper |", "| --- | --- | --- | --- | --- |"]
        for key, name, digits in [m for m in METRICS if m[0] in ("coverage", "auc", "entropy", "t_total")]:
            cells = []
            for sc in ["free", "cluttered"]:
                g = by.get(sc)
                row = next((r for r in g["rows"] if r["method"] == "focus"), None) if g else None
                cells += [fmt(key, ours(row, key), digits) if row else "not run", fmt(key, PAPER_T5[sc][key], digits)]
            head.append(f"| {name} | " + " | ".join(cells) + " |")
        s += head + [""]
    else:
        s += ["## Table V", "", "Not run yet.", ""]
    s += table3_section(summary("table3"), summary("table3_dth"), summary("table3", "report_subset")) + legged_section(summary("legged"), summary("legged_handbuilt")) + robots_section(summary("robots"))
    s += layout_section({"obstacles on the chords": summary("table5_paths"),
                         "obstacles in the corridor": summary("table5_corridor")}, t5)
    s += noise_section(summary("noise"))
    open(os.path.join(ROOT, "README.md"), "w").write("\n".join(s) + "\n")
    print(f"wrote {os.path.join(ROOT, 'README.md')}")
    if t2 and t2["groups"]:
        front_page(t2["groups"][0], counts("table2"))


def metric_cells(row, keys):
    """Our mean (sd) of each metric in `keys`, in METRICS' order."""
    return [fmt(k, ours(row, k), d) for k, _, d in METRICS if k in keys]


def group_of(summ, **key):
    """The summary's group whose key has these values (None if there is none)."""
    for g in (summ or {}).get("groups", []):
        if all(g["key"].get(k) == v for k, v in key.items()):
            return g
    return None


def table3_section(t3, dth=None, subset=None):
    """Table III: each FoV / resolution variant beside the paper's (all 114 objects), at (45, 36) deg the
    focus method with d_th scaled to the FoV (scripts/table3_dth.toml), and, where the runs are over more
    objects than the stated subset, the claims on the subset against the whole (`subset`: the report of
    the subset's objects)."""
    out = ["## Table III: camera FoV and planning resolution", ""]
    if not t3:
        return out + ["Not run yet.", ""]
    n = objects_in(t3)
    out += [f"Ours over {n} objects" + (": the stated subset, one object of each of 20 categories "
            "(`scripts/table3_subset.toml`)." if n == SUBSET_N else " of Table II's library (`scripts/table3.toml`)."), ""]
    for variant, (title, paper) in PAPER_T3.items():
        g = group_of(t3, variant=variant)
        out += [f"### {title} (`{variant}`)", ""]
        out += [side_by_side(g, paper, ["focus", "sampling", "no_path"], METRICS)] if g else ["Not run yet.", ""]
        for d in (dth or {}).get("groups", []) if variant == "fov45x36" else []:
            row = next((r for r in d["rows"] if r["method"] == "focus"), None)
            if row:
                keys = [k for k, _, _ in METRICS]
                out += ["The paper's d_th = 0.75 m leaves a focus point nearer than 2.43 m no room inside this "
                        "FoV's planes, and our focus method stalls on many of its segments; with d_th scaled "
                        f"to the FoV (`{d['key']['variant']}`, `results/table3_dth`, {row['n']} objects; "
                        "[docs/sensitivity.md](../docs/sensitivity.md#table-iii-the-visibility-threshold-at-a-narrow-fov)), "
                        "focus reads:", "",
                        "| " + " | ".join(name for _, name, _ in METRICS) + " |",
                        "| " + " | ".join("---" for _ in METRICS) + " |",
                        "| " + " | ".join(metric_cells(row, keys)) + " |", ""]
    out += ["The paper's columns are over its 114 objects; `results/table3/report/` compares each variant with "
            "Table II's runs of the same objects.", ""]
    if subset and objects_in(subset) == SUBSET_N and n != SUBSET_N:
        out += subset_against_library(subset, t3)
    return out


def claim_cells(g):
    """One setting's claims, focus against sampling: coverage's verdict, T_comp's factor, T_total's
    difference (BEST: median, 95 % HDI, verdict)."""
    cells = []
    c = find(g, "focus", "sampling", "coverage") if g else None
    if c:
        m, lo, hi, v, _ = signed(c, "focus")
        cells.append(f"{m:+.4f} [{lo:+.4f}, {hi:+.4f}], {v}")
    else:
        cells.append("—")
    f = comp_factor(g)
    cells.append(f"{f[0]:.1f} ({f[1]:.1f} to {f[2]:.1f})" if f else "—")
    c, less = (find(g, "focus", "sampling", "t_total"), total_less(g)) if g else (None, None)
    if c and less is not None:
        m, lo, hi, v, _ = signed(c, "focus")
        cells.append(f"{less_or_more(less)}: {m:+.0f} s [{lo:+.0f}, {hi:+.0f}], {v}")
    else:
        cells.append("—")
    return cells


def subset_against_library(subset, whole):
    """Each setting's claims on the stated subset's 20 objects beside the whole library's."""
    out = ["### The stated subset against the library", "",
           f"The claims per setting on the subset's {SUBSET_N} objects (`results/table3/report_subset`, "
           f"`--objects-of scripts/table3_subset.toml`) and on all {objects_in(whole)} "
           "(BEST on the paired differences, NBV 10: median [95 % HDI], verdict against the ROPE):", "",
           "| setting | objects | coverage, focus − sampling | T_comp: sampling's / focus's | "
           "T_total, focus − sampling |", "| --- | --- | --- | --- | --- |"]
    for variant, title in [("default", "FoV (74°, 60°), 0.03 m (Table II's runs)")] + [
            (v, t) for v, (t, _) in PAPER_T3.items()]:
        for summ in (subset, whole):
            g = group_of(summ, variant=variant)
            if g:
                out.append(f"| {title} | {len(g['paired'])} | " + " | ".join(claim_cells(g)) + " |")
    return out + [""]


def legged_section(lg, old):
    """The legged robot on Table V's objects (the paper has no such table: ours alone): the paper's
    Unitree B1 + Z1 (results/legged) beside the hand-built legged robot it replaced (results/legged_handbuilt)."""
    out = ["## The legged robot (ours: the paper has no legged table)", ""]
    if not lg:
        return out + ["Not run yet.", ""]
    out += ["The paper's legged manipulator, the Unitree B1 + Z1 from their own MJCF (`models/robots/b1_z1.toml`, "
            "results epoch 2), beside the hand-built legged robot it replaced (`results/legged_handbuilt`, epoch 1; "
            "[docs/robots.md](../docs/robots.md#the-unitree-b1--z1) says what changed). Table V's objects, focus and "
            "no_path, free and cluttered.", ""]
    head = ["| robot | scene | method | objects | coverage | AUC | entropy (10³) | T_exec (s) | T_total (s) |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, summ in (("B1 + Z1", lg), ("hand-built", old)):
        if not summ:
            continue
        for g in summ["groups"]:
            for r in g["rows"]:
                cells = metric_cells(r, ("coverage", "auc", "entropy", "t_exec", "t_total"))
                head.append(f"| {name} | {g['key']['scene']} | {r['method']} | {r['n']} | " + " | ".join(cells) + " |")
    return out + head + ["", f"Mean (sd) at NBV {lg['groups'][0]['nbv'] if lg['groups'] else 10}.", ""]


def robots_section(rb):
    """Each described robot's 10-NBV episodes on the four built-in objects (scripts/robot_episodes.toml)."""
    out = ["## Robots from their own models: episodes on the built-in objects", ""]
    if not rb:
        return out + ["Not run yet.", ""]
    head = ["| robot | method | objects | coverage | AUC | T_exec (s) | T_total (s) |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for g in rb["groups"]:
        for r in g["rows"]:
            cells = metric_cells(r, ("coverage", "auc", "t_exec", "t_total"))
            head.append(f"| {g['key']['robot']} | {r['method']} | {r['n']} | " + " | ".join(cells) + " |")
    return out + head + ["", "Free scene, 10 NBVs, mean (sd) at NBV 10 over chair, table, barrier and shelf "
                         "(`results/robots/report`; per episode in [docs/robots.md](../docs/robots.md#the-robots-measured)).", ""]


def layout_section(layouts, t5):
    """Table V's focus runs with the obstacles elsewhere (scripts/table5_paths.toml, table5_corridor.toml)."""
    out = ["## Table V's layout check: where the obstacles stand", ""]
    rows = [(name, g["groups"][0]) for name, g in layouts.items() if g and g.get("groups")]
    if not rows:
        return out + ["Not run yet.", ""]
    for sc in ["free", "cluttered"]:
        h = group_of(t5, scene=sc)
        if h:
            rows.append((f"Table V, {sc}" + (" (built-in: just outside the corridor)" if sc == "cluttered" else ""), h))
    head = ["| scene | objects | coverage | AUC | entropy (10³) | T_exec (s) | T_total (s) |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for name, h in rows:
        r = next((r for r in h["rows"] if r["method"] == "focus"), None)
        if r:
            cells = metric_cells(r, ("coverage", "auc", "entropy", "t_exec", "t_total"))
            head.append(f"| {name} | {r['n']} | " + " | ".join(cells) + " |")
    return out + head + ["", "The paper's T_total: 600.9 s free, 942.6 s cluttered (+57 %). "
                         "[docs/sensitivity.md](../docs/sensitivity.md) says what the layouts are.", ""]


BEGIN, END = "<!-- results: scripts/results_readme.py writes this block -->", "<!-- /results -->"


def front_page(group, n):
    """Table II, the curves and the claims in the repository's README, between its markers."""
    readme = os.path.join(ROOT, "..", "README.md")
    if not os.path.exists(readme):
        return
    text = open(readme).read()
    if BEGIN not in text or END not in text:
        sys.exit(f"{readme}: the markers of the results block are missing ({BEGIN} ... {END})")
    block = [BEGIN, "",
             f"Table II (wheeled robot, free scene, NBV 10; {n[0] if n else 0} of {n[1] if n else 342} runs), ours beside the paper's:", "",
             side_by_side(group, PAPER_T2, ["focus", "sampling", "no_path"], METRICS),
             "The paper's claims (abstract and conclusion) and ours:", "", claims(group, summary("table3"), summary("table3_dth")),
             "![coverage, entropy and time by NBV](results/table2/report/figures/curves_default_wheeled_free.png)", ""]
    ns = summary("noise")
    if ns and ns.get("groups"):
        block += ["With a real depth camera's noise ([docs/sensors.md](docs/sensors.md); Table III's 20 objects, "
                  "the ideal row Table II's runs of them), the claims once per camera:", "", noise_claims(ns),
                  "Coverage and accuracy at NBV 10 per camera: [results/README.md](results/README.md#depth-noise-do-the-claims-survive-a-real-camera-table-iiis-subset-20-objects).", ""]
    block += [END]
    head, rest = text.split(BEGIN, 1)
    tail = rest.split(END, 1)[1]
    open(readme, "w").write(head + "\n".join(block) + tail)
    print(f"wrote {readme}")


if __name__ == "__main__":
    main()
