#!/usr/bin/env python3
"""Fault-injection soak test of campaigns: a dozen tiny runs while a seeded
schedule kills episodes (SIGKILL), the campaign (SIGKILL, SIGTERM) and
restarts it until it completes. Checks that every run is complete exactly
once, every result equal (map.bt bytes, every metric) to an uninterrupted
campaign's at --jobs 1, no focusnbv process left, no temporary, lock or
half-written file, and that `report` runs.

    scripts/soak.py [--bin target/release/focusnbv] [--seed 1] [--out DIR] [--max-s 600]

Prints the kills injected by kind, the restarts and the wall time; exits 1 on
any failed check."""
import argparse
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

SPEC = """robots = ["wheeled"]
objects = ["builtin:table,barrier,chair,shelf"]
methods = ["focus", "no_path", "sampling"]
sets = ["map.resolution_m=0.06", "camera.width=96", "camera.height=74", "views.positions=20",
        "motion.time_limit_s=30", "gt.scan_width=160", "gt.scan_height=120", "nbvs=3"]
"""


def runs_under(root):
    out = []
    for d, _, files in os.walk(os.path.join(root, "runs")):
        if "run.json" in files:
            out.append(os.path.relpath(d, root))
    return sorted(out)


def complete(run_dir):
    try:
        with open(os.path.join(run_dir, "result.json")) as f:
            return json.load(f).get("complete") is True
    except (OSError, ValueError):
        return False


def episode_pids(root):
    pids = []
    for r in runs_under(root):
        try:
            with open(os.path.join(root, r, "run.lock")) as f:
                pids.append(json.load(f)["pid"])
        except (OSError, ValueError, KeyError):
            pass
    return pids


def focusnbv_processes(exe):
    """Live (non-zombie) processes of this binary."""
    found = []
    for p in os.listdir("/proc"):
        if not p.isdigit():
            continue
        try:
            if os.path.realpath(f"/proc/{p}/exe") != exe:
                continue
            with open(f"/proc/{p}/stat") as f:
                if f.read().rsplit(")", 1)[1].split()[0] == "Z":
                    continue
            found.append(int(p))
        except OSError:
            pass
    return found


def kill_quietly(pid):
    """SIGKILL pid; False when it had already exited (an episode may end between listing and killing)."""
    try:
        os.kill(pid, signal.SIGKILL)
        return True
    except ProcessLookupError:
        return False


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", default="target/release/focusnbv")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", help="folder for the two campaigns (default: a temporary one)")
    ap.add_argument("--max-s", type=float, default=600.0, help="give up after this many seconds")
    a = ap.parse_args()
    exe = os.path.realpath(a.bin)
    if not os.access(exe, os.X_OK):
        sys.exit(f"soak: {a.bin}: no such binary (cargo build --release)")
    base = a.out or tempfile.mkdtemp(prefix="focusnbv-soak-")
    os.makedirs(base, exist_ok=True)
    spec = os.path.join(base, "spec.toml")
    with open(spec, "w") as f:
        f.write(SPEC)
    ref, soak = os.path.join(base, "reference"), os.path.join(base, "soak")
    env = dict(os.environ)
    t0 = time.time()
    failures = []

    # the reference: uninterrupted, one episode at a time
    if not all(complete(os.path.join(ref, r)) for r in runs_under(ref)) or not runs_under(ref):
        print("soak: reference campaign (--jobs 1, uninterrupted)", flush=True)
        subprocess.run([exe, "campaign", spec, "--out", ref, "--jobs", "1"], env=env, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ref_s = time.time() - t0
    n_runs = len(runs_under(ref))

    rng = random.Random(a.seed)
    kills = {"episode -9": 0, "campaign -9": 0, "campaign -TERM": 0}
    restarts = 0
    orphans = 0
    # each complete run's result.json as first seen (inode, mtime): a run
    # completed twice (rerun although complete) changes it
    completed = {}

    def note_completions():
        for r in runs_under(soak):
            d = os.path.join(soak, r)
            if complete(d):
                st = os.stat(os.path.join(d, "result.json"))
                seen = completed.setdefault(r, (st.st_ino, st.st_mtime_ns))
                if seen != (st.st_ino, st.st_mtime_ns):
                    failures.append(f"{r}: completed more than once")
                    completed[r] = (st.st_ino, st.st_mtime_ns)

    t1 = time.time()
    while True:
        if time.time() - t1 > a.max_s:
            failures.append(f"not complete after {a.max_s:.0f} s")
            break
        p = subprocess.Popen([exe, "campaign", spec, "--out", soak, "--jobs", "2", "--retry-failed"], env=env,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        restarts += 1
        # every sixteenth start is left to run: on a loaded machine an episode
        # can outlast every window below, and the campaign must still end
        window = a.max_s if restarts % 16 == 0 else rng.uniform(0.5, 6.0)
        deadline = min(time.time() + window, t1 + a.max_s)
        while time.time() < deadline and p.poll() is None:
            time.sleep(0.05)
        if p.poll() is not None:
            if p.returncode == 0:
                break
            continue  # it ended (failed runs are retried by the next start)
        kind = rng.choice(list(kills))
        if kind == "episode -9":
            # a stale lock (its episode killed in an earlier round) may name a reused pid
            live = set(focusnbv_processes(exe))
            pids = [q for q in episode_pids(soak) if q in live]
            if pids and kill_quietly(rng.choice(pids)):
                kills[kind] += 1
            # the campaign goes on; it is killed or completes in a later round
            deadline = time.time() + rng.uniform(0.5, 3.0)
            while time.time() < deadline and p.poll() is None:
                time.sleep(0.05)
            if p.poll() == 0:
                break
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                kills["campaign -TERM"] += 1
        elif kind == "campaign -9":
            p.kill()
            kills[kind] += 1
        else:
            p.send_signal(signal.SIGTERM)
            kills[kind] += 1
        p.wait()
        note_completions()
        # the episodes die with their campaign, however it ended
        t = time.time()
        while focusnbv_processes(exe) and time.time() - t < 10:
            time.sleep(0.05)
        left = focusnbv_processes(exe)
        if left:
            orphans += len(left)
            failures.append(f"after {kind}: focusnbv processes left: {left}")
            for pid in left:
                kill_quietly(pid)
    soak_s = time.time() - t1
    note_completions()

    # checks
    if focusnbv_processes(exe):
        failures.append(f"focusnbv processes left at the end: {focusnbv_processes(exe)}")
    runs = runs_under(soak)
    if len(runs) != n_runs:
        failures.append(f"{len(runs)} run folders, expected {n_runs}")
    for r in runs:
        d = os.path.join(soak, r)
        if not complete(d):
            failures.append(f"{r}: not complete")
        for name in os.listdir(d):
            if name.endswith(".tmp") or name == "run.lock" or name == "failed.json":
                failures.append(f"{r}: {name} left behind")
    for name in os.listdir(soak):
        if name.endswith(".tmp"):
            failures.append(f"{name} left behind in the campaign folder")
    again = subprocess.run([exe, "campaign", spec, "--out", soak], env=env, capture_output=True, text=True)
    if again.returncode != 0 or f"{n_runs} runs, 0 to run" not in again.stdout + again.stderr:
        failures.append(f"a rerun of the complete campaign did not skip every run: {again.stdout}{again.stderr}")
    same = subprocess.run([sys.executable, os.path.join(os.path.dirname(__file__), "same_results.py"), ref, soak],
                          capture_output=True, text=True)
    if same.returncode != 0:
        failures.append("results differ from the uninterrupted campaign's:\n" + same.stdout[-3000:])
    rep = subprocess.run([exe, "report", soak, "--out", os.path.join(base, "report"), "--draws", "200"],
                         capture_output=True, text=True)
    if rep.returncode != 0:
        failures.append(f"report failed: {rep.stderr[-2000:]}")

    print(f"soak: {n_runs} runs; reference {ref_s:.0f} s at --jobs 1; soak {soak_s:.0f} s at --jobs 2; "
          f"{time.time() - t0:.0f} s in all")
    print("soak: kills injected: " + ", ".join(f"{k} {v}" for k, v in kills.items())
          + f"; campaign starts {restarts} ({restarts - 1} restarts)")
    print(f"soak: runs complete {sum(complete(os.path.join(soak, r)) for r in runs)} of {n_runs}, "
          f"each completed once: {'yes' if len(completed) == n_runs and not any('more than once' in f for f in failures) else 'NO'}; "
          f"orphans found {orphans}")
    print(f"soak: results equal to the reference: {'yes' if same.returncode == 0 else 'NO'} "
          f"({same.stdout.strip().splitlines()[-1] if same.stdout.strip() else ''})")
    if failures:
        for f in failures:
            print("soak: FAILED:", f)
        sys.exit(1)
    print("soak: passed (no process left, no temporary or lock file, report ran)")


if __name__ == "__main__":
    main()
