#!/usr/bin/env python3
"""Where our focus - no_path coverage gap comes from, and how it moves with the
protocol choices the paper leaves open: the tables of docs/sensitivity.md.

    scripts/sensitivity.py [RESULTS_DIR]

Reads results/table2 (Table II's runs) and, when they are there,
results/sensitivity (scripts/sensitivity.toml's campaign), results/table5 and
results/table5_paths and results/table5_corridor (Table V's layout check),
results/table3 and results/table3_dth (Table III's narrow FoV). Only complete
runs count; an object counts where both methods (or all scenes, or all rows)
are complete."""
import collections
import glob
import json
import math
import os
import statistics as st
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else "results"
# the paper's Table II, NBV 10: focus and no_path coverage
PAPER = {"focus": 0.833, "no_path": 0.794}


def complete(campaign):
    """(variant, robot, scene, result) of each complete run of a campaign."""
    for p in sorted(glob.glob(os.path.join(ROOT, campaign, "runs", "*", "*", "*", "*", "*", "*", "result.json"))):
        try:
            d = json.load(open(p))
        except (OSError, ValueError) as e:
            sys.exit(f"{p}: {e}")
        if d.get("complete"):
            variant, robot, scene = os.path.relpath(p, os.path.join(ROOT, campaign, "runs")).split(os.sep)[:3]
            yield variant, robot, scene, d


def runs(campaign):
    """{variant: {object: {method: result}}} of the complete runs."""
    out = collections.defaultdict(lambda: collections.defaultdict(dict))
    for variant, _, _, d in complete(campaign):
        out[variant][d["object"]][d["method"]] = d
    return out


def paired(by_object):
    return sorted(o for o, m in by_object.items() if "focus" in m and "no_path" in m)


def at(d, key, nbv=-1):
    return d["steps"][nbv][key]


def gap_table(t2, objs):
    print("| NBV | focus - no_path, coverage | focus - no_path, surface coverage |")
    print("| --- | --- | --- |")
    for k in range(len(t2[objs[0]]["focus"]["steps"])):
        g = [at(t2[o]["focus"], "coverage", k) - at(t2[o]["no_path"], "coverage", k) for o in objs]
        s = [at(t2[o]["focus"], "surface_coverage", k) - at(t2[o]["no_path"], "surface_coverage", k) for o in objs]
        print(f"| {k} | {st.mean(g):+.3f} | {st.mean(s):+.3f} |")


def concentration(t2, objs):
    g = sorted(((t2[o]["focus"]["coverage"] - t2[o]["no_path"]["coverage"]), o) for o in objs)
    total = sum(x for x, _ in g)
    top = len(objs) // 5
    print(f"- {len(objs)} objects; mean gap {total / len(objs):+.3f}, median {st.median(x for x, _ in g):+.3f}")
    print(f"- the 10 largest gaps carry {sum(x for x, _ in g[-10:]) / total:.0%} of the total,"
          f" the largest {top} ({top / len(objs):.0%} of the objects) {sum(x for x, _ in g[-top:]) / total:.0%}")
    print(f"- gap above 0.05 on {sum(x > 0.05 for x, _ in g)} objects, below 0 on {sum(x < 0 for x, _ in g)}"
          f" (the lowest {g[0][0]:+.3f}, {g[0][1]})")
    print("- the 10 largest: " + ", ".join(f"{o} {x:+.3f}" for x, o in reversed(g[-10:])))


def levels(t2, objs):
    print("| ground truth | focus | no_path | gap | gap / paper's |")
    print("| --- | --- | --- | --- | --- |")
    pg = PAPER["focus"] - PAPER["no_path"]
    print(f"| the paper's Table II | {PAPER['focus']:.3f} | {PAPER['no_path']:.3f} | {pg:+.3f} | 1.00 |")
    for key, name in [("coverage", "observable (ours, the default)"), ("surface_coverage", "surface (`gt.mode = \"surface\"`)")]:
        f = st.mean(at(t2[o]["focus"], key) for o in objs)
        n = st.mean(at(t2[o]["no_path"], key) for o in objs)
        print(f"| {name} | {f:.3f} | {n:.3f} | {f - n:+.3f} | {(f - n) / pg:.2f} |")


def variants(sens, t2):
    print("| variant | objects | focus | no_path | gap (large-gap four) | gap (median four) |")
    print("| --- | --- | --- | --- | --- | --- |")
    big = ["mailbox/1", "bottle/1", "flowerpot/0", "can/1"]
    for v in sorted(sens, key=lambda v: (v != "default", v)):
        objs = paired(sens[v])
        f = [at(sens[v][o]["focus"], "coverage") for o in objs]
        n = [at(sens[v][o]["no_path"], "coverage") for o in objs]

        def gap(group):
            g = [at(sens[v][o]["focus"], "coverage") - at(sens[v][o]["no_path"], "coverage") for o in group]
            return f"{st.mean(g):+.3f} ({len(g)})" if g else "-"

        print(f"| {v} | {len(objs)} | {st.mean(f):.3f} | {st.mean(n):.3f} | "
              f"{gap([o for o in objs if o in big])} | {gap([o for o in objs if o not in big])} |")
    same = [o for o in paired(sens.get("default", {})) if o in t2]
    if same:
        eq = sum(all(at(sens["default"][o][m], "coverage") == at(t2[o][m], "coverage") for m in ("focus", "no_path"))
                 for o in same)
        print(f"\n`default` against Table II's runs of the same objects: coverage equal on {eq} of {len(same)}.")


def entropy_against_sampling(t2):
    objs = sorted(o for o, m in t2.items() if "focus" in m and "sampling" in m)
    print(f"focus - sampling, mean over {len(objs)} objects:\n")
    print("| NBV | entropy (10³) | unknown voxels | free voxels |")
    print("| --- | --- | --- | --- |")
    for k in range(len(t2[objs[0]]["focus"]["steps"])):
        d = {key: st.mean(at(t2[o]["focus"], key, k) - at(t2[o]["sampling"], key, k) for o in objs)
             for key in ("entropy", "unknown", "free")}
        print(f"| {k} | {d['entropy'] / 1e3:+.1f} | {d['unknown']:+.0f} | {d['free']:+.0f} |")
    less = sum(at(t2[o]["focus"], "unknown") < at(t2[o]["sampling"], "unknown") for o in objs)
    frames = {m: st.mean(sum(s["frames"] for s in t2[o][m]["steps"]) for o in objs) for m in ("focus", "sampling")}
    print(f"\nAt NBV 10 focus leaves fewer unknown voxels than sampling on {less} of {len(objs)} objects,"
          f" with fewer frames ({frames['focus']:.0f} against {frames['sampling']:.0f} per episode).")


def focus_by_scene(campaign):
    """{scene label: {object: result}} of a campaign's complete focus runs (default variant, wheeled, seed 0)."""
    out = collections.defaultdict(dict)
    for variant, robot, scene, d in complete(campaign):
        if (variant, robot, d["method"], d["seed"]) == ("default", "wheeled", "focus", 0):
            out[scene][d["object"]] = d
    return out


def layouts():
    """Table V's focus runs free, in the built-in clutter and with the obstacles on the bases' paths."""
    t5 = focus_by_scene("table5")
    scenes = [("free", t5.get("free", {})), ("cluttered (built-in)", t5.get("cluttered", {}))]
    for campaign, name in [("table5_paths", "obstacles on the chords"), ("table5_corridor", "obstacles in the corridor")]:
        scenes += [(name, r) for r in focus_by_scene(campaign).values()]
    objs = sorted(set.intersection(*[set(r) for _, r in scenes])) if len(scenes) > 2 else []
    if not objs:
        return False
    print(f"Focus, {len(objs)} objects (Table V's), NBV 10, mean per episode:\n")
    print("| scene | coverage | entropy (10³) | T_exec (s) | T_exec / free | base travel (m) | smallest clearance (m) "
          "| contacts | segments converged |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    free = st.mean(scenes[0][1][o]["t_exec_s"] for o in objs)
    for name, r in scenes:
        t = st.mean(r[o]["t_exec_s"] for o in objs)
        base = st.mean(sum(s["base_travel_m"] for s in r[o]["steps"]) for o in objs)
        conv = sum(r[o]["terminations"].get("converged", 0) for o in objs)
        segs = sum(sum(r[o]["terminations"].values()) for o in objs)
        print(f"| {name} | {st.mean(r[o]['coverage'] for o in objs):.3f} | "
              f"{st.mean(r[o]['entropy'] for o in objs) / 1e3:.1f} | {t:.1f} | {t / free:.3f} | {base:.1f} | "
              f"{'—' if name == 'free' else format(min(r[o]['min_obstacle_distance_m'] for o in objs), '.3f')} | "
              f"{sum(r[o]['robot_obstacle_contacts'] for o in objs)} | {conv} of {segs} |")
    # segments that start from the same view and go to the same one in both scenes
    print()
    for name, r in scenes[1:]:
        ratios = []
        for o in objs:
            for a, b in zip(scenes[0][1][o]["steps"][1:], r[o]["steps"][1:]):
                if a["view"] != b["view"]:
                    break
                if a["t_exec_s"] > 0:
                    ratios.append(b["t_exec_s"] / a["t_exec_s"])
        if ratios:
            print(f"- {name}: on the {len(ratios)} segments both runs share from the start (same views), T_exec is "
                  f"{st.mean(ratios):.3f} times free's (median {st.median(ratios):.3f}, largest {max(ratios):.2f})")
    return True


def narrow_fov():
    """Table III's FoVs with the paper's d_th and, at (45, 36) deg, d_th scaled to the FoV (table3_dth)."""
    t2, t3, dth = runs("table2").get("default", {}), runs("table3"), runs("table3_dth")
    # (label, {object: {method: result}}); vfov and d_th are read from the runs' settings
    rows = [("(74, 60)", t2), ("(60, 48)", t3.get("fov60x48", {})), ("(45, 36)", t3.get("fov45x36", {}))]
    rows += [("(45, 36)", r) for _, r in sorted(dth.items())]
    objs = sorted(set.intersection(*[{o for o, m in r.items() if "focus" in m} for _, r in rows]))
    if len(rows) < 4 or not objs:
        return False
    print(f"NBV 10, mean per episode over the {len(objs)} objects complete in every row; a focus point 2.5 m out"
          " is in the visibility zone only if it is at least d_th / sin(vfov / 2) from the camera:\n")
    print("| FoV (deg) | d_th (m) | zone from (m) | method | coverage | entropy (10³) | T_exec (s) | T_total (s) "
          "| segments: converged, stalled, time limit | stalled: distance left (m) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for label, r in rows:
        config = r[objs[0]]["focus"]["config"]
        vfov, d_th = config["camera"]["vfov_deg"], config["controller"]["d_th_m"]
        for m in ["focus", "sampling", "no_path"]:
            if any(m not in r.get(o, {}) for o in objs):
                continue
            ds = [r[o][m] for o in objs]
            term = collections.Counter()
            left = []
            for d in ds:
                term.update(d["terminations"])
                left += [s["final_position_error_m"] for s in d["steps"] if s["termination"] == "stalled"]
            zone = f"{d_th / math.sin(math.radians(vfov / 2)):.2f}" if m == "focus" else "—"
            print(f"| {label} | {d_th:.3f} | {zone} | {m} | {st.mean(d['coverage'] for d in ds):.3f} | "
                  f"{st.mean(d['entropy'] for d in ds) / 1e3:.1f} | {st.mean(d['t_exec_s'] for d in ds):.1f} | "
                  f"{st.mean(d['t_total_s'] for d in ds):.1f} | {term['converged']}, {term['stalled']}, "
                  f"{term['time_limit']} | {f'{st.median(left):.2f} median' if left else '—'} |")
    return True


def main():
    t2 = runs("table2").get("default", {})
    objs = paired(t2)
    if not objs:
        sys.exit(f"no complete Table II pairs under {ROOT}/table2")
    print("## The gap by NBV (Table II, mean over objects)\n")
    gap_table(t2, objs)
    print("\n## Which objects carry it (NBV 10)\n")
    concentration(t2, objs)
    print("\n## The ground truth's mode (NBV 10)\n")
    levels(t2, objs)
    print("\n## Entropy, focus against sampling\n")
    entropy_against_sampling(t2)
    sens = runs("sensitivity")
    if sens:
        print("\n## Protocol variants (scripts/sensitivity.toml, NBV 10)\n")
        variants(sens, t2)
    print("\n## Table V: where the obstacles stand\n")
    if not layouts():
        print("Not run yet (`focusnbv campaign scripts/table5_paths.toml --out results/table5_paths`, and the same"
              " for table5_corridor).")
    print("\n## Table III: the visibility threshold at a narrow FoV\n")
    if not narrow_fov():
        print("Not run yet (`focusnbv campaign scripts/table3.toml --out results/table3`, and"
              " scripts/table3_dth.toml into results/table3_dth).")


if __name__ == "__main__":
    main()
