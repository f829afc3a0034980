"""Calibration: multi-objective optimisation of a controller's parameters over a scenario set, on the study
machinery (:mod:`dht_harness.study`: the same SPEC keys, tasks, checks, cache, Dask client and engines).

``dht-harness calibrate SPEC.toml --out OUT`` reads a study specification with one controller and two
more keys::

    controllers = ["coordinated"]          # exactly one: the controller tuned
    [[scenarios]] ...                      # the optimisation's scenario set (study scenarios)
    [samples] ...                          # optional: plant spread samples (study samples), crossed with them

    [calibration]
    aggregate = "worst"                    # or "p95": each objective over the scenario set's tasks
    pop_size = 16                          # NSGA-II population
    generations = 10
    seed = 1
    choice = "utopia"                      # or "jerk-within-default-slip" (see below)
    [calibration.variables]                # controller parameters (Real), bounds inside the FMU's min/max
    adrc_beta1 = { min = 100.0, max = 400.0 }

    [[heldout]]                            # held-out scenarios (study scenario keys), nominal plant
    name = "wltc"                          # e.g. the whole WLTC: the events the optimisation did not see
    extra_cmd_delay_s = 0.02

The optimiser is pymoo's NSGA-II (Deb et al. 2002) with its default operators (SBX crossover, polynomial
mutation), three objectives to minimise and one constraint. A candidate is evaluated as one task per
scenario and plant sample (the candidate's values set on top of the controller's start values); per task
the worst over its complete E-to-H events of max |jerk| [m/s^3], slip work [J] and switch time [s], then
the worst (or the 95th percentile) over the tasks. A window scenario replays from its checkpoint by default
(``start = "checkpoint"`` of :mod:`dht_harness.study`, ``start = "t0"`` in the scenario runs from t = 0): the
candidates' values are tunable, so every candidate meets the event from the same state, not from a history
its own values changed; the held-out figures come from runs from t = 0. The constraint counts the
candidate's failed tasks, tasks without an E-to-H event and incomplete events: a candidate is feasible only with none.

The front is the non-dominated set of every feasible candidate evaluated (all generations). The chosen
point: ``utopia`` (default) takes the front's point nearest the utopia point after scaling each objective
to [0, 1] over the front (Euclidean distance); ``jerk-within-default-slip`` the front's smallest max
|jerk| among the points whose slip work is at most the shipped defaults' (else ``utopia``).

Outputs in OUT (atomic): ``front.csv`` (the front: variables and objectives, the chosen point marked),
``candidates.csv`` (every candidate evaluated, with generation and feasibility), ``front.png`` (max |jerk|
against slip work, colour the switch time; the shipped defaults and the chosen point marked; with
``--compare-front STUDY/results.csv`` a study's points and their non-dominated front on the same axes),
``chosen.ssv`` (the chosen values as an SSP 1.0 parameter-value file for ``--controller-params``),
``heldout.csv`` and ``heldout.md`` (the chosen point against the shipped defaults on the held-out
scenarios), ``calibration.json`` (provenance, specification, settings, every figure) and ``cache/``
(the study cache: a rerun with the same seed recomputes nothing).
"""
