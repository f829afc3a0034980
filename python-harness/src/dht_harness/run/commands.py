"""The commands run, compare, params and ssp: one controller, several side by side, the FMUs' parameters,
the SSP archive."""

from __future__ import annotations

import os
import re
import sys
import time
from pathlib import Path
from typing import List, Optional, Sequence

from .. import __version__, metrics, ssp, ssv, vehicle
from ..cycle import load_cycle
from ..fmus import default_dist, find_fmu
from ..master import model_description, simulate, unit_of
from ..metrics import PAPER_EVENT_TIME_S
from ..options import STEP_DEFAULT_S, UsageError
from ..report import html_report, outputs as report, plots
from .cosim import Progress, RunOutcome, focus_event, paper_reference_of, plot_params, run_one, run_provenance
from .setup import Setup, prepare


def _log_lines(outcome: RunOutcome) -> List[str]:
    if not outcome.fmu_log.count:
        return []
    return [f"  FMU log ({outcome.fmu_log.count} message(s)):"] + outcome.fmu_log.summary("    ")


def _files_line(out: Path, files: Sequence[str]) -> str:
    rel = [os.path.relpath(f, out) for f in files]
    return f"results in {out}: " + ", ".join(rel)


def _html_report(folder) -> str:
    """report.html of a result folder (the HTML page of :mod:`dht_harness.report.html_report`)."""

    return html_report.write(str(folder))


def cmd_run(args) -> int:

    controller = args.controller or find_fmu("coordinated", args.fmi_version)
    name = args.name or Path(controller).stem
    if not re.fullmatch(r"[^/\\\0]+", name) or name in (".", ".."):
        raise UsageError(f"--name {name!r}: must be a file name (no folder)")
    setup = prepare(args, [controller], [name])
    # the run's files are written into a staging folder and moved into place together at the end
    with report.ResultSet(str(setup.out), f"run {name}") as rs:
        setup.out = Path(rs.staging)
        o = run_one(setup, 0, name, args.quiet, event_figure=True)
        m = o.doc
        m["cycle"] = {"name": setup.cycle.name, "source": setup.cycle.source}
        files = o.files + [report.write_json(m, str(setup.out / f"{name}.metrics.json"))]
        files.append(_html_report(setup.out))
        files = [rs.final_path(f) for f in files]
        rs.commit()
    print(report.format_run_summary(name, m, o.res.elapsed_s))
    if m["paper_event"]:
        print(f"  event nearest {PAPER_EVENT_TIME_S} s (the paper's): {report.format_event(m['paper_event'])}")
    for line in _log_lines(o):
        print(line)
    print(_files_line(Path(rs.final), files))
    return 0


def _compare_doc(setup: Setup, outcomes: Sequence[RunOutcome], ref: int, prov: dict) -> dict:
    """metrics.json of compare."""

    doc = {
        "provenance": prov,
        "cycle": {
            "name": setup.cycle.name,
            "source": setup.cycle.source,
            "window_s": list(setup.window) if setup.window else None,
            "is_wltc_class3b": setup.wltc,
        },
        "plant_preset": setup.plant_start.preset.record() if setup.plant_start.preset else None,
        "vehicle": setup.plant_start.vehicle.record() if setup.plant_start.vehicle else None,
        "labels": {o.label: o.doc["controller"] for o in outcomes},
        "runs": {o.label: o.doc for o in outcomes},
    }
    if setup.wltc:
        r_ev = outcomes[ref].doc["paper_event"]
        doc["paper_event_comparison"] = {
            "reference": outcomes[ref].label,
            "paper": metrics.PAPER,
            "events": {o.label: o.doc["paper_event"] for o in outcomes},
            "ours": {
                o.label: metrics.compare_events(r_ev, o.doc["paper_event"])
                for k, o in enumerate(outcomes)
                if k != ref and r_ev and o.doc["paper_event"]
            },
        }
    return doc


def _comparison_figure(setup: Setup, outcomes: Sequence[RunOutcome], ref: int) -> Optional[str]:
    """The comparison of the reference's report event with the others' events within 2 s; its path."""

    focus = focus_event(setup, outcomes[ref].doc)
    if focus is None:
        return None
    cols = []
    for o, model in zip(outcomes, setup.models):
        em = (
            focus
            if o is outcomes[ref]
            else min(o.doc["events"] or [None], key=lambda e: abs(e["t_start"] - focus["t_start"]) if e else 0)
        )
        if em is not None and abs(em["t_start"] - focus["t_start"]) <= 2.0:
            cols.append((o.label, o.res.data, o.jerk, em, paper_reference_of(setup, model)))
    p_max, ratios = plot_params(outcomes[ref].res)
    stem = "paper_event_comparison" if setup.wltc else "event_comparison"
    title = (
        (
            f"E-to-H switch nearest {PAPER_EVENT_TIME_S} s (the paper's event)"
            if setup.wltc
            else f"E-to-H switch at {focus['t_start']:.2f} s ({setup.cycle.name}, the largest max |jerk| of "
            f"{outcomes[ref].label})"
        )
        + ": "
        + " vs ".join(c[0] for c in cols)
    )
    path = setup.out / "plots" / f"{stem}.{setup.plot_format}"
    plots.comparison_figure(cols, str(path), p_max, ratios, title=title)
    return str(path)


def _summary_md(setup: Setup, prov: dict, doc: dict, text: str) -> str:
    """summary.md of compare: the command, the FMUs, the preset, the warnings and the tables."""
    return (
        f"# dht-harness compare\n\n`{prov['command']}` ({prov['created_utc']}, {prov['host']['name']}; "
        f"dht-harness {__version__}, FMPy {prov['versions']['fmpy']})\n\n"
        + "".join(
            f"- {k}: `{os.path.basename(f['file'])}` sha256 {f['sha256'][:16]}...\n" for k, f in prov["fmus"].items()
        )
        + (
            f"- plant parameters: {doc['plant_preset']['name']} ({doc['plant_preset']['file']})\n"
            if doc["plant_preset"]
            else ""
        )
        + "".join(f"- warning: {w}\n" for w in setup.warnings)
        + "\n"
        + text
        + "\n"
    )


def cmd_compare(args) -> int:

    controllers = args.controllers or [
        find_fmu("baseline", args.fmi_version),
        find_fmu("coordinated", args.fmi_version),
    ]
    setup = prepare(args, controllers)
    with report.ResultSet(str(setup.out), "compare") as rs:
        setup.out = Path(rs.staging)
        return _compare(args, setup, controllers, rs)


def _compare(args, setup: Setup, controllers: Sequence[str], rs) -> int:
    """compare, its set written into the staging folder of ``rs`` and committed."""

    n = len(controllers)
    if not args.quiet:
        for k, (label, c) in enumerate(zip(setup.labels, controllers), 1):
            print(f"==> {k}/{n} {label}: {c}", file=sys.stderr)
    outcomes = [run_one(setup, i, setup.labels[i], args.quiet) for i in range(n)]
    runs = [(o.label, o.doc) for o in outcomes]
    files = [f for o in outcomes for f in o.files]
    window = f", window {setup.window[0]:g}..{setup.window[1]:g} s" if setup.window else ""
    sections = [
        (
            f"Whole cycle ({setup.cycle.name}{window}), {n} controller{'s' if n > 1 else ''}",
            report.whole_cycle_table(runs),
        )
    ]
    sections.append(
        (
            f"Whole drive ({setup.cycle.name}{window}): jerk episodes by cause (docs/design.md section 5b)",
            report.whole_drive_table(runs),
        )
    )
    if setup.wltc:
        sections.append(
            (
                f"The paper's E-to-H event (WLTC class 3b, the event nearest {PAPER_EVENT_TIME_S} s)",
                report.paper_table([(o.label, m, o.doc["paper_event"]) for o, m in zip(outcomes, setup.models)]),
            )
        )
    sections.append(("Every E-to-H event (events within 2 s of each other side by side)", report.event_table(runs)))
    ref = report.reference_index(setup.models)
    prov = run_provenance(setup, ref)
    prov["fmus"] = {
        "plant": prov["fmus"]["plant"],
        **{f"controller {o.label}": o.doc["provenance"]["fmus"]["controller"] for o in outcomes},
    }
    doc = _compare_doc(setup, outcomes, ref, prov)
    if setup.plots != "none":
        path = _comparison_figure(setup, outcomes, ref)
        if path is not None:
            files.append(path)
    text = "\n\n".join(f"## {title}\n\n{table}" for title, table in sections)
    md = _summary_md(setup, prov, doc, text)
    files.append(report.write_text(md, str(setup.out / "summary.md")))
    files.append(report.write_json(doc, str(setup.out / "metrics.json")))
    files.append(_html_report(setup.out))
    files = [rs.final_path(f) for f in files]
    rs.commit()
    print()
    print(text.replace("## ", ""))
    for o in outcomes:
        lines = _log_lines(o)
        if lines:
            print(f"\n{o.label}:" + "\n".join([""] + lines))
    print()
    print(_files_line(Path(rs.final), files))
    cosim = sum(o.res.elapsed_s for o in outcomes)
    print(f"wall time {time.perf_counter() - args.t0:.1f} s, of which co-simulation through FMPy {cosim:.1f} s")
    return 0


def cmd_params(args) -> int:

    paths = args.fmus or [find_fmu(r) for r in ("plant", "coordinated", "baseline")]
    if args.vehicle_template:
        plant = args.fmus[0] if args.fmus else find_fmu("plant")
        sys.stdout.write(vehicle.template(model_description(plant, "plant")))
        return 0
    for k, p in enumerate(paths):
        md = model_description(p)
        # the contract: a controller reads v_target, the plant does not
        side = (
            "controller" if any(v.name == "v_target" and v.causality == "input" for v in md.modelVariables) else "plant"
        )
        ps = [v for v in md.modelVariables if v.causality == "parameter"]
        if args.filter:
            ps = [v for v in ps if args.filter.lower() in (v.name + " " + (v.description or "")).lower()]
        rows = []
        for v in ps:
            links = vehicle.links_of(v.name, side)
            note = ""
            if links:
                note = f" [controllers' copies: {', '.join(links)}]" if side == "plant" else f" [{links[0]}]"
            lo = getattr(v, "min", None)
            hi = getattr(v, "max", None)
            rows.append(
                (
                    v.name,
                    v.type,
                    unit_of(v) or "-",
                    "-" if v.start is None else str(v.start),
                    "-" if lo is None else str(lo),
                    "-" if hi is None else str(hi),
                    (v.description or "") + note,
                )
            )
        head = ("name", "type", "unit", "start", "min", "max", "description")
        w = [max(len(r[i]) for r in rows + [head]) for i in range(6)]
        if k:
            print()
        print(
            f"{md.modelName} ({os.path.abspath(p)}, guid {md.guid}): {len(rows)} parameter(s)"
            + (f" matching {args.filter!r}" if args.filter else "")
        )
        for r in [head] + rows:
            print("  ".join(c.ljust(w[i]) for i, c in enumerate(r[:6])) + "  " + r[6])
    return 0


def cmd_ssp(args) -> int:

    plant = args.plant or find_fmu("plant")
    controller = args.controller or find_fmu("coordinated")
    preset = ssv.load(args.plant_params, plant) if args.plant_params else None
    profile = ssv.load_controller(args.controller_params, controller) if args.controller_params else None
    cycle_fmu = args.cycle_fmu or find_fmu("cycle")
    out = args.out or str(Path(default_dist()) / "DhtSystem.ssp")
    # a malformed or undrivable --cycle file: CycleError naming the file and the line (exit status 2)
    path = ssp.write_ssp(
        plant,
        controller,
        out,
        plant_preset=preset,
        controller_preset=profile,
        cycle_fmu=cycle_fmu,
        cycle_csv=args.cycle,
    )
    files = (("plant", preset), ("controller", profile))
    bound = [f"{who} parameters bound to {ssp.preset_resource(p)}" for who, p in files if p]
    trace = (
        f"trace {args.cycle} baked in as {ssp.BAKED_CYCLE_RESOURCE}" if args.cycle else "the cycle FMU's WLTC class 3b"
    )
    print(f"wrote {path} ({'; '.join(bound + [trace])})")
    if args.check:
        _ssp_check(args, path, plant, controller, (preset, profile))
    return 0


def _ssp_check(args, path, plant, controller, presets):
    """Run the archive with fmpy.ssp.simulate_ssp and compare the event nearest 606.85 s with the harness
    (runs with the same plant and controller parameters as the archive binds, ``presets``)."""

    cycle = load_cycle(args.cycle)
    t_stop = float(args.check)
    if not 0 < t_stop <= cycle.t_end:
        raise UsageError(f"--check {t_stop:g}: must be inside the cycle (0..{cycle.t_end:g} s)")
    preset, profile = presets
    values = preset.values if preset else {}
    ctrl_values = profile.values if profile else {}
    rows = []

    def add(label, rec, road, seconds):
        m = metrics.evaluate(rec, STEP_DEFAULT_S, road)
        e = m["paper_event"]
        rows.append(
            [label, f"{seconds:.1f}"]
            + (
                ["-"] * 4
                if e is None
                else [
                    f"{e['t_start']:.2f}",
                    f"{e['switch_time_s']:.2f}",
                    f"{e['slip_work_J']:.0f}",
                    f"{e['max_abs_jerk']:.2f}",
                ]
            )
        )

    road = None
    quiet = getattr(args, "quiet", False)
    for jacobi in (False, True):
        label = f"{'Jacobi' if jacobi else 'Gauss-Seidel'} 0..{t_stop:g} s"
        r = simulate(
            plant,
            controller,
            cycle.v_target,
            t_stop,
            plant_params=values,
            controller_params=ctrl_values,
            jacobi=jacobi,
            progress=Progress(label, enabled=not quiet),
        )
        road = r.road_load
        add(
            f"dht-harness, {'Jacobi (like simulate_ssp)' if jacobi else 'Gauss-Seidel'}, from 0 s",
            r.data,
            road,
            r.elapsed_s,
        )
    for t0 in [0.0] + [float(x) for x in (args.check_from or [])]:
        t = time.perf_counter()
        if not quiet:  # simulate_ssp reports no progress: say what runs
            print(f"==> fmpy.ssp.simulate_ssp {os.path.basename(path)} from {t0:g} to {t_stop:g} s", file=sys.stderr)
        res = ssp.simulate(path, cycle.v_target, t_stop, start_time=t0)
        if not quiet:
            print(f"    done in {time.perf_counter() - t:.1f} s", file=sys.stderr)
        add(f"fmpy.ssp.simulate_ssp from {t0:g} s", ssp.record_from_result(res), road, time.perf_counter() - t)
    print(
        f"\nEvent nearest {metrics.PAPER_EVENT_TIME_S} s, 0..{t_stop:g} s, {os.path.basename(controller)}"
        + (f", plant parameters {preset.name}" if preset else ", the plant's own start values")
        + (f", controller parameters {profile.name}" if profile else "")
        + ":\n"
    )
    print(
        report.md_table(
            ["run", "wall time [s]", "event start [s]", "switch time [s]", "slip work [J]", "max |jerk| [m/s^3]"], rows
        )
    )
