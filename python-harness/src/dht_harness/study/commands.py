"""The command study, and the cluster options' checks that study and calibrate share."""

from __future__ import annotations

import csv
import os
import re
import sys
from typing import Dict, Mapping

from ..options import UsageError
from . import cluster, execute, results, spec


def cmd_study(args) -> int:

    security = check_cluster_options(args)
    study = spec.load(args.spec, args.engine)  # every check of the specification, before anything runs
    prepare_study(study, args)
    if args.check:
        print(
            f"{study.path}: {len(study.tasks)} task(s) = {len(study.controllers)} controller(s) x "
            f"{len(study.scenarios)} scenario(s) x {len(study.samples)} sample(s) ({study.method})"
        )
        return 0
    doc = execute.run(study, args.out, make_cluster(args, security), getattr(args, "argv", None), fmt=args.format)
    c = doc["counts"]
    print(
        f"study {study.name}: {c['tasks']} task(s) on {study.engine}: {c['done']} run now, {c['cached']} "
        f"from the cache, {c['ok']} ok, {c['failed']} failed; {doc['wall_time_s']:.1f} s"
    )
    print(f"results in {os.path.abspath(args.out)}: {doc['results']}, summary.md, study.json, report.html, cache/")
    if c["failed"]:
        print(_failures_line(args.out, doc, c))
    if c["tasks"] and not c["ok"]:
        return 1
    return 0


def _failures_line(out: str, doc: Mapping, counts: Mapping) -> str:
    """The last line of a study with failed tasks: how many, and their messages by count."""

    messages: Dict[str, int] = {}
    path = os.path.join(out, doc["results"])
    if path.endswith(".csv"):
        with open(path, newline="") as fh:
            for r in csv.DictReader(fh):
                if r["status"] == "failed":
                    m = (r.get("message") or "").strip().splitlines()
                    # the same failure in several tasks: without the FMU's temporary folder in the text
                    key = re.sub(r"\s*\(/[^)]*\)", "", m[0])[:160] if m else "(no message)"
                    messages[key] = messages.get(key, 0) + 1
    what = "every task failed" if not counts["ok"] else f"{counts['failed']} of {counts['tasks']} task(s) failed"
    common = "; ".join(f"{n} x {m}" for m, n in sorted(messages.items(), key=lambda x: -x[1])[:3])
    return f"dht-harness study: {what} (status failed in {doc['results']})" + (f": {common}" if common else "")


def prepare_study(study, args):
    """The task timeout of the options on a loaded study; its warnings on stderr."""
    study.timeout_s = args.task_timeout
    for w in study.warnings:
        print(f"dht-harness: warning: {w}", file=sys.stderr)


def make_cluster(args, security):
    """study.ClusterOptions from the cluster options."""

    return cluster.ClusterOptions(
        scheduler=args.scheduler,
        workers=args.workers,
        dashboard_address=args.dashboard_address,
        quiet=args.quiet,
        verbose=bool(args.verbose),
        security=security,
    )


def check_cluster_options(args):
    """The checks of the cluster options study and calibrate share (UsageError); Dask's Security or None."""

    if args.scheduler and not re.match(r"^(tcp|tls|inproc|ucx|ws|wss)://", args.scheduler):
        raise UsageError(f"--scheduler {args.scheduler!r}: expected an address such as tcp://HOST:PORT")
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers {args.workers}: must be at least 1")
    if args.task_timeout is not None and not args.task_timeout > 0:
        raise UsageError(f"--task-timeout {args.task_timeout:g}: must be > 0 s")
    if getattr(args, "format", "csv") == "parquet":
        results.need_pyarrow()
    return cluster.security(args.scheduler, args.tls_ca_file, args.tls_cert, args.tls_key)
