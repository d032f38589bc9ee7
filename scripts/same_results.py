#!/usr/bin/env python3
"""Are two folders of episodes the same episodes? For every run under A with a
result.json, the run at the same relative path under B must have a byte-identical
map.bt and the same result.json but for wall times (and what sums them), the
program and machine that made it and the integration setting that must not
matter. The result.json of each step carries a digest of every leaf's log-odds
(`map_log_odds_digest`): where both sides have it, it is compared like any
field, which catches what map.bt's maximum-likelihood states cannot (free-space
log-odds that flip no state). Fields only AFTER records (a newer program's)
are listed, not compared; a field only BEFORE has is a difference.

    scripts/same_results.py BEFORE_DIR AFTER_DIR

Prints one line per run and a summary; exits 1 on any difference or missing run.
Used to show that a change meant to keep results keeps them."""
import json
import os
import re
import sys

WALL = {"wall_s", "setup_s", "t_comp_s", "t_nbv_s", "t_total_s", "real_time_factor", "wall_breakdown", "program", "machine"}


def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if k not in WALL}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v


def load(path):
    with open(path) as f:
        v = strip(json.load(f))
    v.get("config", {}).get("map", {}).pop("deferred_tree_updates", None)
    # what is logged never changes a result (tests/overview.rs)
    v.get("config", {}).pop("log", None)
    return v


def first_difference(a, b, where="", added=None):
    """The first path where a and b differ; fields that only b (AFTER, a newer
    program) has, and settings that only one side has, go to `added` instead:
    a field AFTER lost is a difference."""
    if type(a) is not type(b):
        return where or "."
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                if added is not None and (k not in a or where.startswith(".config")):
                    added.add(re.sub(r"\[\d+\]", "[]", f"{where}.{k}"))
                    continue
                return f"{where}.{k}"
            d = first_difference(a[k], b[k], f"{where}.{k}", added)
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where} (length {len(a)} vs {len(b)})"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{where}[{i}]", added)
            if d:
                return d
        return None
    return None if a == b else f"{where}: {a!r} vs {b!r}"


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a_root, b_root = sys.argv[1:]
    same = differ = missing = digests = 0
    added = set()
    for dirpath, _, files in sorted(os.walk(a_root)):
        if "result.json" not in files:
            continue
        rel = os.path.relpath(dirpath, a_root)
        other = os.path.join(b_root, rel)
        if not os.path.exists(os.path.join(other, "result.json")):
            print(f"missing  {rel}")
            missing += 1
            continue
        problems = []
        ra, rb = load(os.path.join(dirpath, "result.json")), load(os.path.join(other, "result.json"))
        d = first_difference(ra, rb, "", added)
        steps = list(zip(ra.get("steps", []), rb.get("steps", [])))
        if steps and all("map_log_odds_digest" in x and "map_log_odds_digest" in y for x, y in steps):
            digests += 1
        if d:
            problems.append(f"result.json {d}")
        bt = [os.path.join(p, "map.bt") for p in (dirpath, other)]
        if all(os.path.exists(p) for p in bt):
            if open(bt[0], "rb").read() != open(bt[1], "rb").read():
                problems.append("map.bt differs")
        else:
            problems.append("map.bt missing")
        if problems:
            differ += 1
            print(f"DIFFERS  {rel}: {'; '.join(problems)}")
        else:
            same += 1
            print(f"same     {rel}")
    if added:
        print(f"fields only AFTER records (a newer program's, not compared): {', '.join(sorted(added))}")
    print(f"log-odds digests compared at every step: {digests} of {same + differ} runs")
    print(f"{same} identical, {differ} different, {missing} missing")
    sys.exit(0 if differ == 0 and missing == 0 and same > 0 else 1)


if __name__ == "__main__":
    main()
