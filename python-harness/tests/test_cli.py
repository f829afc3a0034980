"""The command line as an FMPy user meets it: own cycles, provenance, N controllers, atomic results,
FMPy-style options, FMU lookup, vehicle files, parameter listing, FMU errors and logs, outputs.

Most tests use the stand-in FMUs of tests/mock_fmu (skipped without a C compiler); those marked
cosim use the project's FMUs in dist/ (skipped when absent, failed with DHT_REQUIRE_FMUS=1).
"""

import datetime as dt
import hashlib
import json
import logging
import os
import platform
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from _helpers import BASE, COORD, ONE_SECOND, PLANT, harness, require_fmus, run_args
from dht_harness import cli, fmus, vehicle
from dht_harness.cycle import load_wltc, locate_wltc_csv
from dht_harness.master import FmuError, model_description, simulate
from dht_harness.report import outputs as report, plots


def ramp60(tmp_path):
    """0 to 60 to 0 km/h in 120 s (the issue's own-cycle example)."""
    f = tmp_path / "ramp60.csv"
    t = np.arange(0, 121)
    v = np.where(t <= 60, t, 120 - t).astype(float)
    f.write_text("time_s,speed_kmh\n" + "".join(f"{a},{b}\n" for a, b in zip(t, v)))
    return f


def mock_run(mocks, out, *extra, command="run"):
    """The exit status of COMMAND on the stand-in FMUs writing to out (with their controller unless extra names one)."""
    ctrl = ["--controller", mocks[1]] if command in ("run", "compare") and "--controller" not in extra else []
    return cli.main(["-q", command, "--plant", mocks[0], *ctrl, "--out", str(out), *extra])


# ----------------------------------------------------------------------------- 1: own cycles


def test_custom_cycle_gets_no_paper_labels(mocks, tmp_path, capsys, monkeypatch):
    seen = []
    real = plots.event_figure
    monkeypatch.setattr(plots, "event_figure", lambda *a, **k: (seen.append(k.get("paper_ref")), real(*a, **k)))
    cyc = ramp60(tmp_path)
    assert mock_run(mocks, tmp_path / "r", "--cycle", str(cyc)) == 0
    out = capsys.readouterr().out
    assert "606.85" not in out and "paper" not in out.lower()
    m = json.loads((tmp_path / "r" / "MockController.metrics.json").read_text())
    assert m["paper_event"] is None and m["events"], "the ramp holds an E-to-H switch"
    assert m["provenance"]["cycle"]["is_wltc_class3b"] is False and m["provenance"]["cycle"]["name"] == "ramp60"
    assert seen == [None]
    # compare: the neutral tables, no paper table, no paper band, the comparison figure of the worst event
    assert mock_run(mocks, tmp_path / "c", "--cycle", str(cyc), "--controller", mocks[1], command="compare") == 0
    out = capsys.readouterr().out
    assert "Whole cycle (ramp60" in out and "Every E-to-H event" in out
    assert "paper" not in out.lower() and "606.85" not in out
    doc = json.loads((tmp_path / "c" / "metrics.json").read_text())
    assert "paper_event_comparison" not in doc and doc["cycle"]["is_wltc_class3b"] is False
    assert (tmp_path / "c" / "plots" / "event_comparison.png").is_file()
    assert not (tmp_path / "c" / "plots" / "paper_event_comparison.png").exists()


def test_the_wltc_trace_under_another_name_gets_the_paper_table(mocks, tmp_path, capsys):
    f = tmp_path / "copy_of_the_trace.csv"
    shutil.copyfile(locate_wltc_csv(), f)
    extra = ("--cycle", str(f), "--window", "590:620", "--controller", mocks[1], "--plots", "none")
    assert mock_run(mocks, tmp_path / "c", *extra, command="compare") == 0
    out = capsys.readouterr().out
    assert "The paper's E-to-H event" in out and "paper baseline (Fig. 13)" in out


@pytest.mark.cosim
def test_paper_band_drawn_only_on_wltc_for_the_papers_models(tmp_path, monkeypatch):
    require_fmus()
    seen = []
    monkeypatch.setattr(plots, "event_figure", lambda *a, **k: seen.append(k.get("paper_ref")))
    monkeypatch.setattr(plots, "overview_figure", lambda *a, **k: None)
    common = ["-q", "run", "--plant", str(PLANT), "--plant-params", "ideal", "--no-csv"]
    assert cli.main(common + ["--controller", str(COORD), "--window", "590:620", "--out", str(tmp_path / "a")]) == 0
    assert seen[-1] is not None and "Fig. 14" in seen[-1]["label"]
    # the same controller under a file name without "coordinated" in it: still the paper's model
    other = tmp_path / "tuned_v3.fmu"
    shutil.copyfile(BASE, other)
    assert cli.main(common + ["--controller", str(other), "--window", "590:620", "--out", str(tmp_path / "b")]) == 0
    assert "Fig. 13" in seen[-1]["label"]
    assert (
        cli.main(common + ["--controller", str(COORD), "--cycle", str(ramp60(tmp_path)), "--out", str(tmp_path / "c")])
        == 0
    )
    assert seen[-1] is None


# ----------------------------------------------------------------------------- 2: provenance


def test_provenance_in_metrics_and_csv(mocks, tmp_path):
    t0 = dt.datetime.now(dt.timezone.utc).replace(microsecond=0)
    params = ("--plant-param", "m=2100", "--controller-param", "p_start=0.12", "--start-values", "Cd", "0.3")
    assert mock_run(mocks, tmp_path, "--window", "0:5", *params, "--plots", "none") == 0
    m = json.loads((tmp_path / "MockController.metrics.json").read_text())
    p = m["provenance"]
    made = dt.datetime.fromisoformat(p["created_utc"].replace("Z", "+00:00"))
    assert t0 - dt.timedelta(seconds=1) <= made <= dt.datetime.now(dt.timezone.utc)
    assert p["host"]["name"] == platform.node()
    assert "--plant-param m=2100" in p["command"] and p["command"].startswith("dht-harness -q run")
    import fmpy

    assert p["versions"]["fmpy"] == fmpy.__version__ and p["versions"]["numpy"] == np.__version__
    assert p["versions"]["dht-harness"]
    for role, path in (("plant", mocks[0]), ("controller", mocks[1])):
        f = p["fmus"][role]
        assert f["file"] == os.path.abspath(path)
        assert f["sha256"] == hashlib.sha256(Path(path).read_bytes()).hexdigest()
        assert f["guid"] == model_description(path).guid
    sv = p["fmus"]["plant"]["start_values"]
    assert sv["m"] == {"value": 2100, "default": 1889.0, "unit": "", "source": "--plant-param"}
    assert sv["Cd"]["value"] == 0.3 and sv["Cd"]["source"] == "--start-values"
    assert p["fmus"]["controller"]["start_values"]["p_start"]["value"] == 0.12
    assert set(sv) == {"m", "Cd"}, "only the values that differ from the FMU's defaults"
    assert p["cycle"]["is_wltc_class3b"] and p["experiment"]["step_size_s"] == 0.01
    head = [line for line in (tmp_path / "MockController.csv").read_text().splitlines() if line.startswith("#")]
    text = "\n".join(head)
    for needle in (
        p["fmus"]["plant"]["sha256"],
        p["fmus"]["controller"]["guid"],
        "plant.m = 2100",
        "controller.p_start = 0.12",
        p["created_utc"],
        "fmpy " + fmpy.__version__,
        "command: dht-harness",
    ):
        assert needle in text, needle
    assert head[-1].startswith("# units: ")


def test_default_values_given_explicitly_are_not_listed(mocks, tmp_path):
    assert mock_run(mocks, tmp_path, "--window", "0:1", "--plant-param", "m=1889", "--plots", "none", "--no-csv") == 0
    m = json.loads((tmp_path / "MockController.metrics.json").read_text())
    assert m["provenance"]["fmus"]["plant"]["start_values"] == {}


# ----------------------------------------------------------------------------- 3: N controllers


def test_three_controllers_in_one_compare(mocks, tmp_path, capsys):
    second = tmp_path / "fmus" / "same_model_other_file.fmu"
    second.parent.mkdir()
    shutil.copyfile(mocks[1], second)
    out = tmp_path / "out"
    more = ("--controller", str(second), "--controller", mocks[1])
    assert harness(mocks[0], mocks[1], *more, "--window", "590:620", "--out", str(out), command="compare") == 0
    labels = ["MockController-1", "MockController-2", "MockController-3"]
    doc = json.loads((out / "metrics.json").read_text())
    assert list(doc["runs"]) == labels
    assert doc["labels"]["MockController-2"] == str(second)
    for lab in labels:
        assert (out / f"{lab}.csv").is_file() and (out / "plots" / f"{lab}_overview.png").is_file()
    text = capsys.readouterr().out
    head = next(line for line in text.splitlines() if line.startswith("|  ") or line.startswith("| "))
    assert all(lab in head for lab in labels)
    assert (out / "summary.md").read_text().count("MockController-3") >= 2
    # each run keeps its own record: the same model and cycle give the same figures
    s = [doc["runs"][lab]["summary"]["count"] for lab in labels]
    assert s[0] == s[1] == s[2] >= 1


def test_labels_get_suffixes_only_when_names_collide():
    assert fmus.labels(["A", "B", "A"]) == ["A-1", "B", "A-2"]
    assert fmus.labels(["A", "B"]) == ["A", "B"]


# ----------------------------------------------------------------------------- 4: atomic results


def start_harness(args, **popen):
    """``python -m dht_harness ARGS`` started as a child process, its stdout and stderr piped as text."""
    return subprocess.Popen(
        [sys.executable, "-m", "dht_harness", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **popen
    )


def test_sigint_leaves_no_result_file_under_its_final_name(mocks, tmp_path):
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    # every step in the CSV of the whole cycle: a few seconds of writing, interrupted while it writes
    proc = start_harness(
        run_args(mocks[0], mocks[1], "--out", str(out), "--output-interval", "0.01", "--plots", "none"), env=env
    )
    t0 = time.monotonic()
    partial = []
    while time.monotonic() - t0 < 120 and proc.poll() is None:
        partial = list(out.rglob(".MockController.csv.*.partial")) if out.is_dir() else []
        if partial and partial[0].stat().st_size > 100_000:
            break
        time.sleep(0.005)
    assert partial, "the CSV was never being written (or the run ended first)"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    assert sorted(p.name for p in out.iterdir()) in ([], ["plots"]), "no file left, complete or partial"


def test_sigterm_is_handled_like_sigint(mocks, tmp_path):
    out = tmp_path / "out"
    proc = start_harness(run_args(mocks[0], mocks[1], "--out", str(out), "--plots", "none", quiet=False))
    # the progress lines (stderr is not a terminal: one every 10 %) say the co-simulation runs
    first = proc.stderr.readline()
    assert "MockController:" in first and "%" in first, first
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert not (out / "MockController.csv").exists() and not (out / "MockController.metrics.json").exists()


@pytest.mark.parametrize(
    "plant, controllers, message",
    [
        (
            "coord",
            ["plant"],
            "--plant DhtCoordinatedController.fmu: DhtCoordinatedController reads v_target as a "
            "controller does; a plant outputs v_veh (plant and controller swapped? --controller DhtPlant.fmu "
            "is a plant)",
        ),
        ("coord", ["base"], "reads v_target as a controller does"),
        ("plant", ["plant"], "--controller DhtPlant.fmu: DhtPlant has no input v_target; it outputs v_veh"),
        ("plant", ["base", "plant"], "--controller DhtPlant.fmu: DhtPlant has no input v_target"),
    ],
)
def test_swapped_fmus_refused_before_the_run(tmp_path, capsys, monkeypatch, plant, controllers, message):
    import dht_harness.master as master

    require_fmus()
    fmus = {"plant": PLANT, "coord": COORD, "base": BASE}
    monkeypatch.setattr(master, "simulate", lambda *a, **k: pytest.fail("simulated although the FMUs are swapped"))
    command = "compare" if len(controllers) > 1 else "run"
    argv = ["-q", command, "--plant", str(fmus[plant]), "--window", "0:1", "--out", str(tmp_path / "o")]
    for c in controllers:
        argv += ["--controller", str(fmus[c])]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


def test_params_into_a_closed_pipe_is_quiet():
    require_fmus()
    # six listings of the plant: more than a pipe's buffer, so the harness writes after the reader left
    proc = start_harness(["params", *[str(PLANT)] * 6])
    proc.stdout.readline()
    proc.stdout.close()  # `| head -1`
    err = proc.stderr.read()
    assert proc.wait(timeout=60) == 0, err
    assert err == ""


def test_bad_out_is_refused_before_the_run(mocks, tmp_path, capsys, monkeypatch):
    import dht_harness.master as master

    monkeypatch.setattr(master, "simulate", lambda *a, **k: pytest.fail("simulated although --out is bad"))
    f = tmp_path / "a_file"
    f.write_text("x")
    assert mock_run(mocks, f) == 2
    assert "exists and is not a folder" in capsys.readouterr().err
    (tmp_path / "d").mkdir()
    (tmp_path / "d" / "plots").write_text("x")
    assert mock_run(mocks, tmp_path / "d") == 2
    assert "plots: exists and is not a folder" in capsys.readouterr().err


# ----------------------------------------------------------------------------- 5: options


@pytest.mark.parametrize("before,after", [(["-q"], []), ([], ["-q"]), (["-v"], ["-q"]), ([], ["-q", "--debug"])])
def test_options_before_and_after_the_command(mocks, tmp_path, before, after):
    rc = cli.main([*before, *run_args(mocks[0], mocks[1], *ONE_SECOND, "--out", str(tmp_path), quiet=False), *after])
    assert rc == 0
    args = cli.build_parser().parse_args([*before, "run", *after])
    assert args.quiet is ("-q" in before + after)
    assert args.verbose == (1 if "-v" in before + after else 0)
    assert args.debug is ("--debug" in before + after)


def test_fmpy_style_options(mocks, tmp_path):
    times = ("--start-time", "590", "--stop-time", "620", "--step-size", "0.02", "--output-interval", "0.04")
    outputs = ("--output-variables", "v_veh", "mode", "--start-values", "m", "2000", "--plots", "none")
    assert mock_run(mocks, tmp_path, *times, *outputs) == 0
    data, meta = report.read_csv(str(tmp_path / "MockController.csv"))
    assert data.dtype.names == ("time", "v_veh", "mode")
    assert data["time"][0] == pytest.approx(590.0) and data["time"][-1] == pytest.approx(619.96)
    assert np.allclose(np.diff(data["time"]), 0.04)
    m = json.loads((tmp_path / "MockController.metrics.json").read_text())
    assert m["wall_time_s"]["steps"] == 1500 and m["step_s"] == 0.02
    assert m["provenance"]["fmus"]["plant"]["start_values"]["m"]["value"] == 2000
    assert m["provenance"]["experiment"]["start_time_s"] == 590.0


@pytest.mark.parametrize(
    "extra,message",
    [
        (["--window", "-5:10"], "need 0 <= T_START < T_STOP"),
        (["--window", "1790:5000"], "ends after the end of the cycle (1800 s"),
        (["--stop-time", "2000"], "after the end of the cycle (1800 s"),
        (["--window", "10:20", "--stop-time", "30"], "not both"),
        (["--start-time", "20", "--window", "10:30"], "starts before the start time"),
        (["--output-interval", "0.015"], "whole multiple of the step size"),
        (["--step-size", "0"], "must be > 0"),
        (["--output-variables", "v_vehh"], "did you mean v_veh"),
        (["--start-values", "m"], "NAME VALUE pairs"),
        (["--start-values", "nope", "1"], "has no variable 'nope'"),
        (["--plant-param", "v_veh=1"], "v_veh is an output"),
        (["--controller-param", "p_strat=1"], "did you mean p_start"),
        (["--log-categories", "logEvents"], "unknown log category logEvents"),
        (["--name", "a/b"], "must be a file name"),
    ],
)
def test_bad_options_are_one_message_and_status_2(mocks, tmp_path, capsys, monkeypatch, extra, message):
    import dht_harness.master as master

    monkeypatch.setattr(master, "simulate", lambda *a, **k: pytest.fail("simulated although an option is bad"))
    assert mock_run(mocks, tmp_path / "out", *extra) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and err.startswith("dht-harness: error:"), err


def test_help_of_every_command(capsys):
    for cmd in ([], ["run"], ["compare"], ["params"], ["ssp"]):
        with pytest.raises(SystemExit) as ei:
            cli.main([*cmd, "--help"])
        assert ei.value.code == 0
    out = capsys.readouterr().out
    for opt in (
        "--start-time",
        "--stop-time",
        "--step-size",
        "--output-interval",
        "--output-variables",
        "--start-values",
        "--log-categories",
        "--vehicle",
        "--plot-format",
        "--debug-logging",
    ):
        assert opt in out, opt


# ----------------------------------------------------------------------------- 6: FMU lookup


def test_fmus_found_from_another_folder_through_the_environment(mocks, tmp_path, monkeypatch, capsys):
    fmu_dir = tmp_path / "my_fmus"
    fmu_dir.mkdir()
    shutil.copyfile(mocks[0], fmu_dir / "DhtPlant.fmu")
    shutil.copyfile(mocks[1], fmu_dir / "DhtCoordinatedController.fmu")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    monkeypatch.setenv(fmus.ENV_FMU_DIR, str(fmu_dir))
    assert cli.main(["-q", "run", "--window", "0:1", "--plots", "none", "--no-csv"]) == 0
    m = json.loads((elsewhere / "results" / "DhtCoordinatedController.metrics.json").read_text())
    assert m["plant"] == str(fmu_dir / "DhtPlant.fmu")


def test_missing_fmus_name_every_place_looked(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv(fmus.ENV_FMU_DIR, str(tmp_path / "none"))
    monkeypatch.setattr(fmus, "repo_root", lambda: None)
    assert cli.main(["-q", "run", "--window", "0:1"]) == 2
    err = capsys.readouterr().err
    assert "DhtCoordinatedController.fmu not found" in err
    assert str(tmp_path / "none" / "DhtCoordinatedController.fmu") in err
    assert "$DHT_FMU_DIR" in err and "cargo run --release -p packaging" in err


# ----------------------------------------------------------------------------- 7: vehicle file


def write_vehicle(tmp_path, body, name="car.toml"):
    p = tmp_path / name
    p.write_text(body)
    return p


@pytest.mark.cosim
def test_vehicle_file_sets_both_copies(tmp_path, capsys):
    require_fmus()
    car = write_vehicle(tmp_path, 'name = "heavy"\n[plant]\nm = 2100.0\nmu_d = 0.10\nmu_s = 0.115\nJ_isg = 0.04\n')
    both = ("--controller", str(COORD), "--vehicle", str(car))
    rc = harness(PLANT, BASE, *both, *ONE_SECOND, "--out", str(tmp_path), command="compare")
    assert rc == 0
    assert "stays" not in capsys.readouterr().err, "no warning: both copies set"
    doc = json.loads((tmp_path / "metrics.json").read_text())
    assert doc["vehicle"]["plant_values"] == {"m": 2100.0, "mu_d": 0.10, "mu_s": 0.115, "J_isg": 0.04}
    for label in ("DhtBaselineController", "DhtCoordinatedController"):
        prov = doc["runs"][label]["provenance"]
        assert {k: v["value"] for k, v in prov["fmus"]["plant"]["start_values"].items()} == {
            "m": 2100.0,
            "mu_d": 0.10,
            "mu_s": 0.115,
            "J_isg": 0.04,
        }
        c = {k: v["value"] for k, v in prov["fmus"]["controller"]["start_values"].items()}
        assert c["m_veh"] == 2100.0 and c["mu_clutch"] == 0.10
        assert c["I2"] == pytest.approx(0.008 + 0.04 * 1.644**2 + 0.01)
        assert c["m_eq"] == pytest.approx(1975.0 + 211.0 + (0.04 - 0.035) * 1.644**2 * 1.553**2 * 3.941**2 / 0.371**2)
        assert prov["warnings"] == []
    assert "adrc_b0" in {
        k for k in doc["runs"]["DhtCoordinatedController"]["provenance"]["fmus"]["controller"]["start_values"]
    }
    # the values reach the FMU
    from dht_harness.master import Slave

    c = {
        k: v["value"]
        for k, v in doc["runs"]["DhtCoordinatedController"]["provenance"]["fmus"]["controller"]["start_values"].items()
    }
    s = Slave(str(COORD), "controller")
    try:
        s.initialize(0.0, 1.0, c)
        assert s.fmu.getReal([s.vars["m_veh"].valueReference, s.vars["mu_clutch"].valueReference]) == [2100.0, 0.1]
    finally:
        s.free()


@pytest.mark.cosim
def test_one_copy_set_gives_a_warning(tmp_path, capsys):
    require_fmus()
    params = ("--plant-param", "m=2100", "--plant-param", "mu_d=0.10", "--plant-param", "mu_s=0.115")
    assert harness(PLANT, COORD, *params, "--controller-param", "kp0=2", *ONE_SECOND, "--out", str(tmp_path)) == 0
    err = capsys.readouterr().err
    assert "copy m_veh stays 1889 kg (expected 2100 kg" in err and "mu_clutch stays 0.12" in err
    assert "m_eq stays 1975 kg" in err
    m = json.loads((tmp_path / "DhtCoordinatedController.metrics.json").read_text())
    assert any("m_veh" in w for w in m["provenance"]["warnings"])
    # and the other way round
    rc = harness(PLANT, COORD, "--controller-param", "m_veh=2000", *ONE_SECOND, "--out", str(tmp_path))
    assert rc == 0 and "but the plant keeps m = 1889 kg" in capsys.readouterr().err


@pytest.mark.cosim
def test_the_links_agree_with_the_fmus_defaults():
    require_fmus()
    p = model_description(str(PLANT))
    for c in (COORD, BASE):
        md = model_description(str(c))
        assert len(vehicle.applicable(p, md)) >= 23
        # at the FMUs' own defaults every copy matches its plant value (the link table fits the FMUs)
        names = [lk.controller for lk in vehicle.applicable(p, md)]
        from dht_harness.provenance import defaults

        assert vehicle.check_links(p, {}, md, {n: defaults(md)[n] for n in names}) == []


@pytest.mark.cosim
def test_ambiguous_start_value_asks_for_a_prefix(tmp_path, capsys):
    require_fmus()
    rc = harness(PLANT, COORD, "--start-values", "i1", "1.7", "--out", str(tmp_path))
    assert rc == 2 and "write plant.i1 or controller.i1" in capsys.readouterr().err


@pytest.mark.parametrize(
    "body,message",
    [
        ("[plant]\nno_such = 1.0\n", "'no_such' is not a variable of the plant"),
        ("[plant]\nv_veh = 1.0\n", "'v_veh' is not a parameter"),
        ("[plant]\nm = -1.0\n", "below the variable's min 0.0"),
        ("[plant]\ngear_max = 1.5\n", "write a whole number"),
        ("[plant]\nfault_flag = 1\n", "write true or false"),
        ('[plant]\nm = "heavy"\n', "is not a number"),
        ("[plant]\nm = nan\n", "is not finite"),
        ("mass = 2000\n[plant]\nm = 1.0\n", "unknown key(s) mass"),
        ("name = 'x'\n", "no [plant] table"),
        ("[plant\nm = 1\n", "not valid TOML"),
    ],
)
def test_bad_vehicle_files_are_refused_before_running(mocks, tmp_path, capsys, monkeypatch, body, message):
    import dht_harness.master as master

    monkeypatch.setattr(master, "simulate", lambda *a, **k: pytest.fail("simulated although the file is bad"))
    car = write_vehicle(tmp_path, body)
    assert mock_run(mocks, tmp_path / "out", "--vehicle", str(car)) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err, err
    assert not (tmp_path / "out").exists()


def test_missing_vehicle_file(mocks, tmp_path, capsys):
    assert mock_run(mocks, tmp_path / "out", "--vehicle", str(tmp_path / "none.toml")) == 2
    assert "no such file" in capsys.readouterr().err


# ----------------------------------------------------------------------------- 8: params


def test_params_lists_every_parameter(mocks, capsys):
    assert cli.main(["params", mocks[0], mocks[1]]) == 0
    out = capsys.readouterr().out
    assert "MockPlant" in out and "MockController" in out
    lines = out.splitlines()
    m = next(line for line in lines if line.startswith("m "))
    assert "Real" in m and "1889.0" in m and "0.0" in m
    gm = next(line for line in lines if line.startswith("gear_max"))
    assert gm.split()[:6] == ["gear_max", "Integer", "-", "2", "1", "2"]
    assert "8 parameter(s)" in out and "2 parameter(s)" in out
    assert cli.main(["params", mocks[0], "--filter", "gear"]) == 0
    assert "1 parameter(s) matching 'gear'" in capsys.readouterr().out


@pytest.mark.cosim
def test_params_of_the_project_fmus_show_units_and_links(capsys):
    require_fmus()
    assert cli.main(["params", str(PLANT), str(COORD)]) == 0
    out = capsys.readouterr().out
    m = next(line for line in out.splitlines() if line.startswith("m "))
    assert "kg" in m and "1889.0" in m and "m_veh" in m
    mv = next(line for line in out.splitlines() if line.startswith("m_veh"))
    assert "copy of the plant's m" in mv
    assert cli.main(["params", str(PLANT), "--vehicle-template"]) == 0
    text = capsys.readouterr().out
    import tomllib

    doc = tomllib.loads(text)
    assert doc["plant"]["m"] == 1889.0 and "mu_d" in doc["plant"]


# ----------------------------------------------------------------------------- 9: FMU errors


def test_failed_fmu_is_freed_not_terminated(mocks, tmp_path, caplog):
    wltc = load_wltc()
    with caplog.at_level(logging.DEBUG, logger="dht_harness"):
        with pytest.raises(FmuError) as ei:
            simulate(mocks[0], mocks[1], wltc.v_target, 700.0, controller_params={"p_start": -0.5})
    text = str(ei.value)
    assert "plant (MockPlant.fmu): fmi2DoStep" in text and "returned Error" in text
    assert "illegal call sequence" not in caplog.text and "fmi2Terminate" not in caplog.text


@pytest.mark.cosim
def test_fmu_error_message_says_it_once(tmp_path, capsys, caplog):
    require_fmus()
    with caplog.at_level(logging.DEBUG, logger="dht_harness"):
        rc = harness(PLANT, COORD, "--plant-param", "m=-5", "--window", "0:1", "--out", str(tmp_path))
    err = capsys.readouterr().err
    assert rc == 2 and "fmi2SetReal(m) returned Error" in err
    assert "failed with status" not in err and err.count("returned Error") == 1
    # a step the controller refuses (not a multiple of its 10 ms sample): freed without fmi2Terminate
    rc = harness(PLANT, COORD, "--step-size", "0.015", "--window", "0:1", "--out", str(tmp_path))
    err = capsys.readouterr().err
    assert rc == 2 and "fmi2DoStep" in err and "returned Error" in err
    assert "illegal call sequence" not in err + caplog.text


# ----------------------------------------------------------------------------- 10: log categories


@pytest.mark.cosim
def test_log_categories_selected_and_summarised(tmp_path, capsys):
    require_fmus()
    base = run_args(PLANT, COORD, "--plant-params", "ideal", "--window", "0:25", "--no-csv", "--plots", "none")
    assert cli.main(base + ["--out", str(tmp_path / "a"), "--log-categories", "logEvents"]) == 0
    out = capsys.readouterr().out
    assert "FMU log" in out and "mode # -> # at # km/h" in out
    log_text = (tmp_path / "a" / "DhtCoordinatedController.fmu.log").read_text()
    assert "controller [OK] logEvents: t=18.65 s: mode 1 -> 2" in log_text
    assert "engine fired" in log_text and "fmi2DoStep" not in log_text  # no logAll call trace
    m = json.loads((tmp_path / "a" / "DhtCoordinatedController.metrics.json").read_text())
    assert m["fmu_log"]["categories"] == {"plant": ["logEvents"], "controller": ["logEvents"]}
    assert m["fmu_log"]["messages"]["controller"]["logEvents"] >= 6
    assert cli.main(base + ["--out", str(tmp_path / "b"), "--log-categories", "none"]) == 0
    assert not (tmp_path / "b" / "DhtCoordinatedController.fmu.log").exists()
    assert cli.main(base + ["--out", str(tmp_path / "c"), "--log-categories", "logEvents,logNope"]) == 2
    err = capsys.readouterr().err
    assert "unknown log category logNope" in err and "logStatusWarning" in err


# ----------------------------------------------------------------------------- 11: outputs


def test_default_outputs_are_light_and_all_on_request(mocks, tmp_path):
    assert mock_run(mocks, tmp_path / "d", "--controller", mocks[1], "--controller", mocks[1], command="compare") == 0
    d = tmp_path / "d"
    assert sorted(p.name for p in (d / "plots").iterdir()) == [
        "MockController-1_overview.png",
        "MockController-2_overview.png",
        "paper_event_comparison.png",
    ]
    data, _ = report.read_csv(str(d / "MockController-1.csv"))
    assert len(data) == 18000, "one row every 0.1 s over 1800 s"
    assert (d / "summary.md").is_file() and (d / "metrics.json").is_file()
    everything = ("--window", "0:700", "--plots", "all", "--plot-format", "svg", "--output-interval", "0.01")
    assert mock_run(mocks, tmp_path / "a", *everything) == 0
    svgs = sorted(p.name for p in (tmp_path / "a" / "plots").iterdir())
    assert all(n.endswith(".svg") for n in svgs) and sum("event" in n for n in svgs) >= 2
    data, _ = report.read_csv(str(tmp_path / "a" / "MockController.csv"))
    assert len(data) == 70001


# ----------------------------------------------------------------------------- 12: traces


def test_impossible_trace_refused_by_the_command(mocks, tmp_path, capsys):
    f = tmp_path / "jump.csv"
    f.write_text("time_s,speed_kmh\n0,0\n1,500\n2,500\n")
    assert mock_run(mocks, tmp_path / "out", "--cycle", str(f)) == 2
    err = capsys.readouterr().err
    assert "line 3: speed 500.0 km/h is above 250 km/h" in err
    f.write_text("time_s,speed_kmh\n0,0\n1,200\n")
    assert mock_run(mocks, tmp_path / "out", "--cycle", str(f)) == 2
    assert "line 3: acceleration of 55.6 m/s^2" in capsys.readouterr().err
