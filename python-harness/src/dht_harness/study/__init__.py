"""Studies: controllers x scenarios x parameter samples, co-simulated on Dask distributed.

``dht-harness study SPEC.toml`` reads a study specification (TOML, read with the
standard library's ``tomllib``; nothing in it is evaluated as code), expands it
into tasks, checks every task's start values against the FMUs' model
descriptions, and runs the tasks on a ``distributed.LocalCluster`` (one worker
process per core, one thread each, scheduler and dashboard on 127.0.0.1) or on
an existing cluster (``--scheduler tcp://HOST:PORT``). A task is one
co-simulation (:func:`dht_harness.master.simulate`) of one controller with the
plant over one scenario with one sample of the parameters, evaluated with
:func:`dht_harness.metrics.evaluate` (every E-to-H event).

A specification::

    name = "smoke"                         # optional
    description = "..."                    # optional
    plant = "dist/DhtPlant.fmu"            # optional: default the project's plant
    controllers = ["baseline", "coordinated", "my/controller.fmu"]   # shipped names or FMU files
    engine = "auto"                        # optional: auto (default) | native | fmpy (--engine wins)

    [[scenarios]]                          # any number; default: one, the whole WLTC class 3b
    name = "paper-window"                  # optional
    cycle = "wltc"                         # "wltc" (default) or a trace CSV (time_s, speed_kmh)
    window = "590:620"                     # T0:T1 (simulated from 0, evaluated T0..T1); default the whole cycle
    plant_params = "realistic"             # optional: preset name or SSV file (--plant-params)
    controller_params = "DhtCoordinatedController-paper"   # optional: a profile (--controller-params) of
                                           #   every controller of the study
    extra_cmd_delay_s = [0.0, 0.01]        # added to the plant's t_cmd_delay; a list gives one scenario each
    master = "gauss-seidel"                # or "jacobi"; a list gives one scenario each
    start = "checkpoint"                   # optional, with a window: "t0" (default) or "checkpoint"
    checkpoint_s = 585.0                   # optional: default 5 s before the window's start

    [samples]                              # optional: default one sample, nothing changed
    method = "grid"                        # grid | random | lhs | table | morris | sobol
    [samples.parameters]
    "plant.m" = [1700.0, 1889.0, 2100.0]   # grid: values, or {min, max, n} (evenly spaced)
    # random / lhs: n = 16, seed = 1 under [samples], and {min = .., max = ..} per parameter
    # table: parameters = ["plant.m", "plant.mu_d"] and rows = [[1800.0, 0.11], ...] under [samples]
    # morris: n trajectories (n * (k + 1) samples), levels = 4, seed; sobol: n a power of two
    #   (n * (k + 2) samples), seed; ranges as for lhs; OUT/sensitivity.csv (dht_harness.study.sensitivity)
    "plant.J_e" = {factor = [0.8, 1.2]}    # a factor of the nominal value (random / lhs: the range;
                                           #   grid: the factors, e.g. [0.9, 1.0, 1.1])
    clutch_friction = {factor = [0.8, 1.2], sets = ["plant.mu_d", "plant.mu_s"]}   # one draw, several
    bus_latency = {min = 0.0, max = 0.03, sets = ["plant.t_cmd_delay", "plant.t_meas_delay"]}
    # link_copies = false under [samples]: sampled plant values do not set the controllers' copies

A key under [samples.parameters] is a column of results.csv. ``plant.NAME`` / ``controller.NAME`` sets
that parameter; any other name is a group and needs ``sets = [...]``, the parameters its one draw sets.
``{factor = ...}`` draws a factor (the column holds the factor) that multiplies each parameter's nominal
value: the scenario's preset value where the preset sets it, else the FMU's start value (an Integer is
rounded); otherwise the drawn number is the value. Every value a factor gives is checked against the
variable's min/max, task by task, before anything runs.

Engines: ``native`` runs each task on a ``dht-master serve`` process (:mod:`dht_harness.native`), one per
worker process, its FMU instances reused with fmi2Reset (about ten times faster than FMPy; metrics equal
to FMPy's to 1e-9); ``fmpy`` on :func:`dht_harness.master.simulate`; ``auto`` is native when the
dht-master binary is found, else FMPy (with a warning). A native task that takes longer than the task
timeout (``--task-timeout``, default 120 s), or whose process dies, fails with the message; the process
is started again for the next task. An FMPy task checks the same timeout between chunks of its steps
(:class:`dht_harness.master.SimulationTimeout`): a slow run fails with the message, a call that hangs
inside an FMU is not interrupted.

Event replay (``start = "checkpoint"``, a window scenario): the prefix 0..checkpoint_s runs once per group of
tasks that share everything but tunable parameters (plant file and preset, controller FMU, cycle, master
order, the values that are not tunable); both FMUs' serialized states are kept per worker and on disk in
``OUT/cache/states/`` (keyed by the SHA-256 of what made them); each task restores them, sets its own values
(the sampled ones and a calibration's candidate, which must all be tunable: ``variability="tunable"``) and
runs to the window's end. Every task then meets the window from the same state, at a fraction of the cost.
A task whose sampled values are not all tunable runs from t = 0; the column ``start`` of results.csv says
which (``t0`` or ``checkpoint``). Replay is implemented on both engines.

Paths are relative to the specification's folder. Parameters are addressed
``plant.NAME`` or ``controller.NAME`` (a parameter of every controller of the
study). A plant value that the controllers copy (:data:`dht_harness.vehicle.LINKS`,
e.g. ``plant.m`` and the controllers' ``m_veh``) sets the copies too, as a
vehicle file does; an explicit ``controller.NAME`` wins over a linked copy.

Every error in a specification (unknown key, parameter or file, a value outside
the variable's min/max, a sample count of zero) is a :class:`StudyError`, one
line, found before any task runs (exit status 2).

Results in ``OUT`` (``--out``, default ``results/study``): ``results.csv`` (``--format parquet``:
``results.parquet``, the same columns typed, with pyarrow), one
row per task (inputs, the metrics of the paper's event on WLTC class 3b or
else the first event, the worst values over all events, ``events_json`` with
every event's metrics, ``status`` ok/failed and ``message``), ``study.json``
(the provenance block, the counts, the specification), and ``cache/KEY.json``
per task, KEY the SHA-256 of its inputs (FMU hashes, every start value set,
scenario, step, and the engine unless it is FMPy): a rerun takes every finished task from there, and a
task that failed is recorded once as failed and not run again. :class:`Runner` runs batches of tasks on one
client with this cache; :mod:`dht_harness.calibrate` runs its generations through it.
"""

# the package's entry points: load a specification, run it (ClusterOptions: where), its one error type
from .checks import StudyError
from .cluster import ClusterOptions
from .execute import run
from .spec import load

__all__ = ["ClusterOptions", "StudyError", "load", "run"]
