"""Throughput of `dht-harness study` (the measurements of benchmarks/STUDIES.md).

Runs, each as a `dht-harness study` subprocess into a fresh output folder (no cache), and times the
whole command (Python start, SPEC check, cluster start, tasks, results):

1. `window`: N evaluations (default 1000) of the paper's window (WLTC class 3b, 590..620 s, simulated
   from 0), the coordinated controller, N random vehicle masses, on the default LocalCluster;
   `replay`: the same N tasks with `start = "checkpoint"` (the prefix to 585 s run once, every task
   replayed from both FMUs' serialized states with its own mass, a tunable plant parameter);
2. `scaling`: the same study with M tasks (default 200) on `--workers 1` and `--workers 2`;
3. `montecarlo`: studies/montecarlo-wltc.toml (200 paired draws of nine plant factors, both
   controllers, the whole cycle: 400 tasks), default LocalCluster;
4. `fmpy`: K window evaluations (default 100) on the FMPy engine, for the ratio of the engines;
   `fmpy-replay`: R window evaluations (default 1000) on the FMPy engine replayed from a checkpoint.

`uptime` is read before and after each run. The table goes to stdout and, with --write-report, between
the markers of benchmarks/STUDIES.md and of the README (its "Studies and calibration" section).

    .venv/bin/python python-harness/benchmarks/study_throughput.py --write-report
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
REPORT = HERE / "STUDIES.md"
BEGIN = "<!-- BEGIN generated: python-harness/benchmarks/study_throughput.py -->"
END = "<!-- END generated -->"


def load_average() -> str:
    with open("/proc/loadavg") as fh:
        return " ".join(fh.read().split()[:3])


def window_spec(folder: Path, n: int, engine: str, start: str = "t0") -> Path:
    p = folder / f"window-{n}-{engine}-{start}.toml"
    p.write_text(
        f'name = "window-{n}"\ncontrollers = ["coordinated"]\nengine = "{engine}"\n'
        f'[[scenarios]]\nname = "paper-window"\nwindow = "590:620"\nstart = "{start}"\n'
        f'[samples]\nmethod = "random"\nn = {n}\nseed = 1\n'
        '[samples.parameters]\n"plant.m" = {min = 1750.0, max = 2050.0}\n'
    )
    return p


def run_study(harness: str, spec: Path, out: Path, *extra: str) -> dict:
    load_before = load_average()
    t0 = time.perf_counter()
    r = subprocess.run(
        [harness, "study", str(spec), "--out", str(out), "-q", "--dashboard-address", "127.0.0.1:0", *extra],
        capture_output=True,
        text=True,
    )
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"{spec}: exit status {r.returncode}\n{r.stderr}")
    doc = json.loads((out / "study.json").read_text())
    c = doc["counts"]
    return {
        "spec": spec.name,
        "tasks": c["tasks"],
        "ok": c["ok"],
        "failed": c["failed"],
        "cached": c["cached"],
        "workers": doc["provenance"]["experiment"]["cluster"]["workers"],
        "engine": doc["provenance"]["experiment"]["engine"],
        "wall_s": wall,
        "study_wall_s": doc["wall_time_s"],
        "load_before": load_before,
        "load_after": load_average(),
    }


def results_table(runs: list) -> list:
    """The table rows of `runs` (name, result) and the replay and scaling ratios below it."""
    lines = [
        "| run | engine | tasks (ok) | workers | wall time of the command [s] | of which the study [s] "
        "| tasks/s | load average before -> after |",
        "| --- | --- | --- | --- | ---: | ---: | ---: | --- |",
    ]
    for name, r in runs:
        lines.append(
            f"| {name}: {r['spec']} | {r['engine']} | {r['tasks']} ({r['ok']}) | {r['workers']} | "
            f"{r['wall_s']:.1f} | {r['study_wall_s']:.1f} | {r['tasks'] / r['wall_s']:.1f} | "
            f"{r['load_before']} -> {r['load_after']} |"
        )
    by = dict(runs)
    t0, rp = by.get("window"), by.get("window, replay from a checkpoint")
    if t0 and rp and t0["tasks"] == rp["tasks"]:
        lines.append("")
        lines.append(
            f"Replay: from t = 0 / replayed = {t0['wall_s'] / rp['wall_s']:.1f}x on the whole command, "
            f"{t0['study_wall_s'] / rp['study_wall_s']:.1f}x on the study's own wall time ({rp['tasks']} tasks each)."
        )
    sc = {n: r for n, r in runs if n.startswith("scaling")}
    if len(sc) == 2:
        one, two = sc["scaling, 1 worker(s)"], sc["scaling, 2 worker(s)"]
        lines.append("")
        lines.append(
            f"Scaling: 2 workers / 1 worker = {one['wall_s'] / two['wall_s']:.2f}x on the whole command, "
            f"{one['study_wall_s'] / two['study_wall_s']:.2f}x on the study's own wall time."
        )
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--window-tasks", type=int, default=1000)
    ap.add_argument("--scaling-tasks", type=int, default=200)
    ap.add_argument("--fmpy-tasks", type=int, default=100)
    ap.add_argument("--fmpy-replay-tasks", type=int, default=1000)
    kinds = ("window", "replay", "scaling", "montecarlo", "fmpy", "fmpy-replay")
    ap.add_argument("--only", choices=kinds, action="append")
    ap.add_argument(
        "--write-report", action="store_true", help=f"write the table into {REPORT.name} and the README's copy"
    )
    ap.add_argument(
        "--keep", metavar="DIR", help="write the studies' outputs into DIR (kept) instead of a temporary folder"
    )
    args = ap.parse_args(argv)
    harness = str(Path(sys.executable).with_name("dht-harness"))
    todo = args.only or list(kinds)
    runs = []
    mc_table = ""
    with tempfile.TemporaryDirectory(prefix="dht-bench-") as tmp:
        tmp = Path(args.keep or tmp)
        tmp.mkdir(parents=True, exist_ok=True)
        if "window" in todo:
            runs.append(("window", run_study(harness, window_spec(tmp, args.window_tasks, "native"), tmp / "w")))
        if "replay" in todo:
            spec = window_spec(tmp, args.window_tasks, "native", "checkpoint")
            runs.append(("window, replay from a checkpoint", run_study(harness, spec, tmp / "r")))
        if "scaling" in todo:
            spec = window_spec(tmp, args.scaling_tasks, "native")
            for w in (1, 2):
                runs.append((f"scaling, {w} worker(s)", run_study(harness, spec, tmp / f"s{w}", "--workers", str(w))))
        if "montecarlo" in todo:
            runs.append(("montecarlo", run_study(harness, ROOT / "studies" / "montecarlo-wltc.toml", tmp / "mc")))
            mc_table = (tmp / "mc" / "summary.md").read_text().strip()  # the study's own summary tables
        if "fmpy" in todo:
            runs.append(("fmpy", run_study(harness, window_spec(tmp, args.fmpy_tasks, "fmpy"), tmp / "f")))
        if "fmpy-replay" in todo:
            spec = window_spec(tmp, args.fmpy_replay_tasks, "fmpy", "checkpoint")
            runs.append(("fmpy, replay from a checkpoint", run_study(harness, spec, tmp / "fr")))
    lines = results_table(runs)
    host = os.uname()
    lines.append("")
    lines.append(
        f"Machine: {host.nodename}, {os.cpu_count()} CPU(s), {host.sysname} {host.release}; "
        f"measured {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}."
    )
    if mc_table:
        lines += ["", "Monte-Carlo (studies/montecarlo-wltc.toml, the run above):", "", mc_table]
    table = "\n".join(lines)
    print(table)
    if args.write_report:
        pat = re.compile(re.escape(BEGIN) + ".*?" + re.escape(END), re.S)
        for report in (REPORT, ROOT / "README.md"):
            text = report.read_text()
            if not pat.search(text):
                sys.exit(f"{report}: no {BEGIN} ... {END} block")
        for report in (REPORT, ROOT / "README.md"):
            report.write_text(pat.sub(lambda _: f"{BEGIN}\n{table}\n{END}", report.read_text()))
            print(f"written into {report}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
