"""``python -m focusnbv episode ...``: one episode with a Python method, on
the command line the CLI's ``focusnbv episode`` takes (what a campaign runs
for a ``python:MODULE:NAME`` method). The working folder is on the import
path, as ``python -m`` puts it there."""

from __future__ import annotations

import argparse
import sys
import traceback

from . import Episode, methods


def episode(argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="python -m focusnbv episode", description=__doc__)
    p.add_argument("--robot", required=True)
    p.add_argument("--object", required=True)
    p.add_argument("--method", required=True,
                   help=f"python:MODULE:NAME (a focusnbv.Policy or a focus policy) or one of {', '.join(methods())}")
    p.add_argument("--scene", default="free")
    p.add_argument("--profile", default="paper")
    p.add_argument("--seed", type=int)
    p.add_argument("--nbvs", type=int)
    p.add_argument("--config")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--video")
    p.add_argument("--threads", type=int)
    p.add_argument("--cache-dir")
    p.add_argument("--out", required=True)
    a = p.parse_args(argv)
    try:
        ep = Episode(robot=a.robot, object=a.object, method=a.method, scene=a.scene, profile=a.profile, seed=a.seed,
                     nbvs=a.nbvs, config=a.config, set_args=a.sets, video=a.video, threads=a.threads,
                     cache_dir=a.cache_dir, out=a.out)
        result = ep.run()
    except KeyboardInterrupt:
        print(f"episode stopped; what was done is in {a.out}", file=sys.stderr)
        return 130
    except Exception:
        # the whole traceback: a policy's own error is in the run's log
        traceback.print_exc()
        print(f"episode failed; what was done is in {a.out}", file=sys.stderr)
        return 1
    for s in result["steps"]:
        view = "-" if s["view"] is None else s["view"]
        print(f"{s['nbv']:>4} {view:>6} {s['coverage']:9.4f} {s['t_exec_s']:9.2f}  {s['termination'] or ''}")
    print(f"coverage {result['coverage']:.4f}  AUC {result['auc']:.4f}  T_comp {result['t_comp_s']:.2f} s  "
          f"T_exec {result['t_exec_s']:.1f} s  wall {result['wall_s']:.1f} s  method {result['method']}")
    print(f"wrote {a.out}")
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] != "episode":
        print("usage: python -m focusnbv episode --robot R --object O --method python:MODULE:NAME --out DIR [...]",
              file=sys.stderr)
        return 2
    return episode(argv[1:])


if __name__ == "__main__":
    sys.exit(main())
