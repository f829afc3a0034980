"""A calibration's specification: a study specification with one controller, [calibration] and
[[heldout]], checked; the tasks of one candidate."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import List, Mapping, Optional

from ..study import spec as study_spec
from ..study.checks import StudyError, check_keys, check_number, check_value, check_variable
from ..study.model import Study, Task
from ..study.spec import add_tasks, parse_scenarios

AGGREGATES = ("worst", "p95")
CHOICES = ("utopia", "jerk-within-default-slip")


@dataclass
class Calibration:
    study: Study  # the optimisation's scenarios x samples, the one controller
    heldout: Optional[Study]  # the held-out scenarios (nominal plant), or None
    variables: List[str]
    lower: List[float]
    upper: List[float]
    aggregate: str
    pop_size: int
    generations: int
    seed: int
    choice: str


def _int(where: str, x, lo: int) -> int:
    if isinstance(x, bool) or not isinstance(x, int) or x < lo:
        raise StudyError(f"{where}: {x!r}: expected a whole number >= {lo}")
    return x


def load(path: str, engine_override: Optional[str] = None) -> Calibration:
    """Read and check a calibration SPEC (StudyError, one line, on anything wrong)."""
    study = study_spec.load(path, engine_override, extra_keys=("calibration", "heldout"))
    where = f"SPEC {path}"
    if len(study.controllers) != 1:
        raise StudyError(f"{where}: a calibration tunes one controller; controllers lists {len(study.controllers)}")
    cal = study.doc.get("calibration")
    if not isinstance(cal, dict):
        raise StudyError(f"{where}: no [calibration] table (variables, aggregate, pop_size, generations, ...)")
    w = f"{where}: calibration"
    check_keys(w, cal, ("variables", "aggregate", "pop_size", "generations", "seed", "choice"))
    how = cal.get("aggregate", "worst")
    if how not in AGGREGATES:
        raise StudyError(f"{w}: aggregate {how!r}: expected one of {', '.join(AGGREGATES)}")
    rule = cal.get("choice", "utopia")
    if rule not in CHOICES:
        raise StudyError(f"{w}: choice {rule!r}: expected one of {', '.join(CHOICES)}")
    pop = _int(f"{w}: pop_size", cal.get("pop_size", 16), 2)
    gens = _int(f"{w}: generations", cal.get("generations", 10), 1)
    seed = _int(f"{w}: seed", cal.get("seed", 1), 0)
    var = cal.get("variables")
    if not isinstance(var, dict) or not var:
        raise StudyError(f"{w}: no [calibration.variables] (controller parameter = {{min = .., max = ..}})")
    md = study.ctrl_mds[0]
    names, lo, hi = [], [], []
    for n, b in var.items():
        v = check_variable(f"{w}: variables", md, n, "controller")
        if v.type != "Real":
            raise StudyError(f"{w}: variables: {n} is a {v.type}; the optimiser tunes Real parameters")
        if not isinstance(b, dict):
            raise StudyError(f"{w}: variables: {n} = {b!r}: give {{min = .., max = ..}}")
        check_keys(f"{w}: variables: {n}", b, ("min", "max"))
        if "min" not in b or "max" not in b:
            raise StudyError(f"{w}: variables: {n}: give min and max")
        a, z = (
            check_number(f"{w}: variables: {n}: min", b["min"]),
            check_number(f"{w}: variables: {n}: max", b["max"]),
        )
        if not a < z:
            raise StudyError(f"{w}: variables: {n}: min {a:g} must be below max {z:g}")
        for x in (a, z):
            check_value(f"{w}: variables: {n}", v, x)
        names.append(n)
        lo.append(a)
        hi.append(z)
    # window scenarios replay from a checkpoint unless they say start = "t0": every candidate meets the
    # event from the same state; the held-out scenarios run from t = 0
    for sc in study.scenarios:
        if sc.window is not None and sc.start is None:
            sc.start = "checkpoint"
    heldout = None
    if "heldout" in study.doc:
        items = study.doc["heldout"]
        sc = parse_scenarios(f"{where}: heldout", Path(study.path).parent, items, study.plant_md, study.ctrl_mds)
        heldout = replace(study, scenarios=sc, samples=[{}], columns=[], parameters=[], tasks=[], method="none")
    return Calibration(study, heldout, names, lo, hi, how, pop, gens, seed, rule)


def candidate_tasks(study: Study, values: Mapping[str, float]) -> List[Task]:
    """The tasks of one candidate: every scenario x sample of the study with the values set."""
    out: List[Task] = []
    for si in range(len(study.scenarios)):
        for ki in range(len(study.samples)):
            add_tasks(study, si, ki, values, into=out)
    return out
