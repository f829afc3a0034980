"""What a loaded study is: its scenarios, sampled columns and tasks (dataclasses, no I/O)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

from . import summary as tables

#: default time of a checkpoint before the window's start [s]
CHECKPOINT_BEFORE_S = 5.0


@dataclass
class Scenario:
    name: str
    cycle_arg: Optional[str]  # None: the bundled WLTC
    cycle: object  # dht_harness.cycle.Cycle
    window: Optional[Tuple[float, float]]
    plant_params: Optional[str]  # the preset name or file as given
    preset: object  # ssv.Preset or None
    extra_cmd_delay_s: float
    master: str
    start: Optional[str] = None  # "t0" or "checkpoint" (None: t0, unless a calibration chooses)
    checkpoint_s: Optional[float] = None  # None: CHECKPOINT_BEFORE_S before the window's start
    controller_params: Optional[str] = None  # the profile name or file as given
    controller_presets: List[object] = field(default_factory=list)  # ssv.Preset per controller, or empty

    @property
    def replay(self) -> bool:
        return self.start == "checkpoint" and self.window is not None

    @property
    def checkpoint_time(self) -> Optional[float]:
        if not self.replay:
            return None
        return self.checkpoint_s if self.checkpoint_s is not None else max(0.0, self.window[0] - CHECKPOINT_BEFORE_S)

    def record(self) -> Dict[str, object]:
        return {
            "name": self.name,
            "cycle": self.cycle.name,
            "cycle_values_sha256": self.cycle.values_sha256,
            "window_s": list(self.window) if self.window else None,
            "plant_params": self.plant_params,
            "plant_params_sha256": self.preset.sha256 if self.preset else None,
            "extra_cmd_delay_s": self.extra_cmd_delay_s,
            "master": self.master,
            "start": self.start or "t0",
            "checkpoint_s": self.checkpoint_time,
            "controller_params": self.controller_params,
            "controller_params_sha256": self.controller_presets[0].sha256 if self.controller_presets else None,
        }


@dataclass
class Task:
    index: int
    controller: int  # index into Study.controllers
    scenario: int
    sample: int
    plant_values: Dict[str, object]  # every plant start value set
    controller_values: Dict[str, object]
    key: str = ""
    start: str = "t0"  # "checkpoint": replayed from the scenario's checkpoint
    base_plant_values: Dict[str, object] = field(default_factory=dict)  # the prefix's (checkpoint)
    base_controller_values: Dict[str, object] = field(default_factory=dict)
    tune_plant_values: Dict[str, object] = field(default_factory=dict)  # set at the checkpoint
    tune_controller_values: Dict[str, object] = field(default_factory=dict)


@dataclass
class Study:
    path: str
    sha256: str
    doc: Dict[str, object]
    name: str
    plant: str
    plant_sha256: str
    controllers: List[str]
    controller_sha256: List[str]
    labels: List[str]
    scenarios: List[Scenario]
    parameters: List[str]  # "plant.NAME" / "controller.NAME", the sampled ones
    samples: List[Dict[str, object]]  # address -> value
    method: str
    tasks: List[Task] = field(default_factory=list)
    warnings: List[str] = field(default_factory=list)
    columns: List[Column] = field(default_factory=list)
    link_copies: bool = True  # sampled plant values set the controllers' copies too
    engine: str = "fmpy"  # "native" (dht-master serve) or "fmpy"
    master_binary: Optional[str] = None  # the dht-master binary of the native engine
    timeout_s: Optional[float] = None  # a native task's limit [s] (None: native.TIMEOUT_DEFAULT_S)
    plant_md: object = None
    ctrl_mds: List[object] = field(default_factory=list)
    summary: tables.Summary = field(default_factory=tables.Summary)  # the [summary] table: OUT/summary.md


@dataclass
class Column:
    """One sampled quantity: its name (the key under [samples.parameters], a column of results.csv), the
    parameters it sets and how: ``value`` sets each to the sampled number, ``factor`` multiplies each one's
    nominal value (the scenario's preset value, else the FMU's start value) by it."""

    name: str
    targets: List[str]  # "plant.NAME" / "controller.NAME"
    kind: str = "value"  # "value" | "factor"

    def record(self) -> Dict[str, object]:
        return {"name": self.name, "sets": self.targets, "kind": self.kind}
