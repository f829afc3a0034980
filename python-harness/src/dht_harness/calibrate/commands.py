"""The commands calibrate (NSGA-II over a scenario set) and front (a study's non-dominated points)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Dict, Tuple

from ..options import UsageError
from ..report import html_report, outputs as report
from ..report.outputs import md_table
from ..study.commands import check_cluster_options, make_cluster, prepare_study
from . import front, optimise, spec


def cmd_calibrate(args) -> int:

    security = check_cluster_options(args)
    if args.compare_front:
        front.study_points(args.compare_front)  # a file that is no study's results: one line, exit 2
    cal = spec.load(args.spec, args.engine)  # every check of the specification, before anything runs
    prepare_study(cal.study, args)
    per = len(cal.study.scenarios) * len(cal.study.samples)
    if args.check:
        print(
            f"{cal.study.path}: {len(cal.variables)} variable(s), {per} task(s) per candidate, "
            f"NSGA-II {cal.pop_size} x {cal.generations} generation(s): up to {per * cal.pop_size * cal.generations}"
            f" task(s) + {per} for the defaults + {2 * len(cal.heldout.scenarios) if cal.heldout else 0} held-out"
        )
        return 0
    doc = optimise.run(
        cal, args.out, make_cluster(args, security), compare_front=args.compare_front, argv=getattr(args, "argv", None)
    )
    names = [c for _, c in front.OBJECTIVES]
    d, c = doc["defaults"]["objectives"], doc["chosen"]["objectives"]
    print(
        f"calibrate {cal.study.name}: {doc['candidates']} candidate(s), {doc['feasible']} feasible, front of "
        f"{doc['front_points']}; tasks {doc['task_counts']['run']} run, {doc['task_counts']['cached']} cached; "
        f"{doc['wall_time_s']:.1f} s"
    )
    print(
        f"  {cal.aggregate} over the scenario set: "
        + ", ".join(f"{n} {a:.4g} (defaults) -> {b:.4g} (chosen)" for n, a, b in zip(names, d, c))
    )
    print(
        f"  chosen by {doc['chosen']['rule']}: "
        + ", ".join(f"{k} = {v:.6g}" for k, v in doc["chosen"]["values"].items())
    )
    if doc["heldout"]:
        print(optimise.heldout_table(doc["heldout"]))
    if doc["compare_front"]:
        cf = doc["compare_front"]
        print(
            f"  compared front: {cf['front_points_dominated']} of its {cf['front_points']} non-dominated point(s) "
            f"dominated in (max |jerk|, slip work) by the calibration front"
        )
    print(
        f"results in {os.path.abspath(args.out)}: front.csv, candidates.csv, front.png, chosen.ssv, heldout.csv, "
        "heldout.md, calibration.json, report.html, cache/"
    )
    return 0


def cmd_front(args) -> int:

    pts = front.study_points(args.results, args.aggregate)
    labels = list(dict.fromkeys(p[0] for p in pts))
    if args.controller and args.controller not in labels:
        raise UsageError(
            f"--controller {args.controller!r}: no such controller in {args.results} (it has {', '.join(labels)})"
        )
    if args.controller:
        pts = [p for p in pts if p[0] == args.controller]
    ok = [p for p in pts if p[4] == 0]
    if not ok:
        raise UsageError(f"{args.results}: no point without a failed task or an incomplete switch")
    cal = front.read_front_csv(args.calibration) if args.calibration else []
    # the non-dominated points of each controller
    per: Dict[str, Tuple[list, list, list]] = {}
    rows = []
    for label in dict.fromkeys(p[0] for p in ok):
        mine = [p for p in ok if p[0] == label]
        F = [p[3] for p in mine]
        nd = sorted(front.non_dominated([f[:2] for f in F]), key=lambda i: F[i][0])
        texts = [", ".join(f"{k} = {v:.4g}" for k, v in p[2].items()) or f"sample {p[1]}" for p in mine]
        per[label] = (F, nd, texts)
        dom = front.dominance_2d(cal, [F[i] for i in nd]) if cal else [None] * len(nd)
        rows += [
            [
                label,
                texts[i],
                f"{F[i][0]:.2f}",
                f"{F[i][1]:.0f}",
                f"{F[i][2]:.2f}",
                "" if d is None else ("yes" if d else "no"),
            ]
            for i, d in zip(nd, dom)
        ]
    table = md_table(
        [
            "controller",
            "non-dominated point (jerk, slip work)",
            f"max |jerk| [m/s^3] ({args.aggregate})",
            "slip work [J]",
            "switch time [s]",
            "dominated by the calibration front",
        ],
        rows,
    )
    print(table)
    if cal:
        n_dom = sum(r[-1] == "yes" for r in rows)
        print(
            f"{n_dom} of {len(rows)} non-dominated point(s) of {args.results} are dominated in "
            f"(max |jerk|, slip work) by {args.calibration} ({len(cal)} point(s))"
        )
    if args.out:
        page = html_report.front_page(args.results, per, cal, args.calibration, table)
        front.front_figure(
            args.out,
            cal,
            None,
            None,
            [p[3] for p in ok],
            compare_label=front._compare_label(ok, args.results),
            label="calibration front" if cal else "",
            groups=[p[0] for p in ok],
        )
        html = report.write_text(page, str(Path(args.out).with_suffix(".html")))
        print(f"figure: {os.path.abspath(args.out)}; report: {os.path.abspath(html)}")
    return 0
