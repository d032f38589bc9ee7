#!/usr/bin/env python3
"""The figures the docs quote from episodes, written from committed runs.

The README and docs/episode.md quote what the built-in objects' 10-NBV
episodes give (the chair's coverage after NBV 1, a table per object and
method). Those figures live between markers,

    <!-- figures:NAME -->...<!-- /figures:NAME -->

and this script writes them from the runs of `scripts/builtins.toml` in
results/builtins/, naming the commit and the processor that made them, so
that a doc cannot quote a figure the program no longer gives:

    focusnbv campaign scripts/builtins.toml --out results/builtins --jobs 2
    python3 scripts/doc_figures.py           # rewrites the docs
    python3 scripts/doc_figures.py --check   # `make test`: exit 1 if a doc differs
"""

import argparse
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOCS = ["README.md", "docs/episode.md"]
OBJECTS = ["chair", "table", "barrier", "shelf"]
METHODS = ["focus", "no_path", "sampling"]


def load(runs: Path):
    """{(object, method): (result, run)} for every complete run; an error names what is missing."""
    out = {}
    for o in OBJECTS:
        for m in METHODS:
            d = runs / "runs/default/wheeled/free" / o / m / "seed-0"
            try:
                result = json.loads((d / "result.json").read_text())
                run = json.loads((d / "run.json").read_text())
            except (OSError, ValueError) as e:
                sys.exit(f"doc_figures: {d}: {e} (run `focusnbv campaign scripts/builtins.toml --out {runs}`)")
            if not result.get("complete"):
                sys.exit(f"doc_figures: {d}/result.json is not complete")
            out[(o, m)] = (result, run)
    return out


def coverage_at(result, nbv):
    for s in result["steps"]:
        if s["nbv"] == nbv:
            return s["coverage"]
    sys.exit(f"doc_figures: {result['object']} {result['method']} has no step {nbv}")


def provenance(runs):
    """'commit abcdef0 on <processor>' from the runs, refusing a mix."""
    commits = {r["program"]["commit"][:7] + ("+" if r["program"]["dirty"] else "") for r, _ in runs.values()}
    cpus = set()
    for _, run in runs.values():
        cpus.add(run["machine"].get("cpu") or "processor not recorded")
    if len(commits) != 1 or len(cpus) != 1:
        sys.exit(f"doc_figures: the runs come from several commits or processors: {sorted(commits)} {sorted(cpus)}")
    cores = {run["machine"].get("cores") for _, run in runs.values()}
    return f"commit {commits.pop()}, {cpus.pop()}, {cores.pop()} cores, `--jobs 2`"


def table(runs):
    rows = [
        "| object | method | coverage NBV 1 | NBV 10 | AUC | entropy (nats) | T_comp s | T_exec s "
        "| set-up s | wall s | RTF | segments |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for o in OBJECTS:
        for m in METHODS:
            r, _ = runs[(o, m)]
            segs = ", ".join(f"{k}:{v}" for k, v in sorted(r["terminations"].items()))
            rows.append(
                f"| {o} | {m} | {coverage_at(r, 1):.3f} | {r['coverage']:.3f} | {r['auc']:.3f} "
                f"| {r['entropy']:.0f} | {r['t_comp_s']:.2f} | {r['t_exec_s']:.0f} | {r['setup_s']:.1f} "
                f"| {r['wall_s']:.0f} | {r['real_time_factor']:.1f}x | {segs} |"
            )
    rows += ["", "| method | mean coverage NBV 1 | mean NBV 10 | mean AUC |", "| --- | --- | --- | --- |"]
    for m in METHODS:
        rs = [runs[(o, m)][0] for o in OBJECTS]
        mean = lambda xs: sum(xs) / len(xs)  # noqa: E731
        rows.append(
            f"| {m} | {mean([coverage_at(r, 1) for r in rs]):.3f} | {mean([r['coverage'] for r in rs]):.3f} "
            f"| {mean([r['auc'] for r in rs]):.3f} |"
        )
    return "\n".join(rows)


def figures(runs):
    chair = {m: runs[("chair", m)][0] for m in METHODS}
    return {
        "provenance": provenance(runs),
        "chair-nbv1": f"{coverage_at(chair['focus'], 1):.3f} against {coverage_at(chair['no_path'], 1):.3f}",
        "builtins-table": "\n" + table(runs) + "\n",
    }


def render(text, values, doc):
    def fill(m):
        name = m.group(1)
        if name not in values:
            sys.exit(f"doc_figures: {doc}: unknown figure '{name}' (known: {', '.join(values)})")
        return f"<!-- figures:{name} -->{values[name]}<!-- /figures:{name} -->"

    return re.sub(r"<!-- figures:([\w-]+) -->.*?<!-- /figures:\1 -->", fill, text, flags=re.S)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=Path, default=ROOT / "results/builtins")
    ap.add_argument("--check", action="store_true", help="change nothing; exit 1 if a doc differs")
    args = ap.parse_args()
    values = figures(load(args.runs))
    stale = []
    for doc in DOCS:
        path = ROOT / doc
        text = path.read_text()
        new = render(text, values, doc)
        if new != text:
            stale.append(doc)
            if not args.check:
                path.write_text(new)
    if args.check and stale:
        sys.exit(f"doc_figures: {', '.join(stale)} quote figures that results/builtins does not give: "
                 "run python3 scripts/doc_figures.py")
    print(f"doc_figures: {'checked' if args.check else 'wrote'} {', '.join(DOCS)} ({values['provenance']})")


if __name__ == "__main__":
    main()
