"""Write DhtSystem.ssp: the plant, a controller and the drive cycle wired by name as an SSP 1.0 system.

The archive holds SystemStructure.ssd and the FMUs under resources/. With the
drive-cycle FMU (DhtDriveCycle.fmu, ``write_ssp(..., cycle_fmu=...)``, what
``dht-harness ssp`` writes) the system drives itself: the cycle component's
output ``v_target`` [m/s] is wired by name to the controller's input, so any
SSP tool runs the car along the trace with no input of its own; the trace is
the FMU's WLTC class 3b, or a CSV baked into the cycle FMU's copy in the
archive as ``resources/cycle.csv`` (``cycle_csv=``, ``dht-harness ssp --cycle
CSV``; the file is checked by the eval crate's reader first). Without a cycle FMU
the system has a top-level input connector ``v_target`` instead (the cycle's
target speed, wired to the controller's input of that name). A few
top-level outputs are there for inspection (vehicle speed and acceleration, mode,
clutch torque and speeds). Every controller input that has a plant output of
the same name, and every plant input that has a controller output of the same
name, is a Connection; the evaluation outputs (the plant's T_clutch, E_slip, the controller's T_dem) are
declared as component connectors so that SSP tools record them.

FMPy runs it with no code of ours and no input::

    from fmpy.ssp.simulation import simulate_ssp
    res = simulate_ssp('dist/DhtSystem.ssp', stop_time=620.0, step_size=0.01)

What FMPy's simulate_ssp does (fmpy/ssp/simulation.py): it steps the
components in the order of the Elements, each one reading its inputs from the
connector values, and copies outputs along the connections only after all
components have stepped (Jacobi exchange). So each component sees the
other's outputs one communication step late: compared to the harness's
Gauss-Seidel order (controller, then plant with the fresh commands), the
plant receives the commands 10 ms later. The cycle component's output after
its step to t_k is v_target(t_k), which the controller reads at its step
from t_k: the same timing as the harness's Jacobi exchange (docs/design.md
section 2). A master-side input through the top-level connector (the
archive without a cycle FMU, ``input={'v_target': f}``) takes one more
connection hop and reaches the controller one step late. Row k of its
result holds the values after the step that starts at ``time`` (i.e. at
time + h). It starts every FMU at rest
at start_time, which is consistent only where the trace stands still (t = 0,
or 590 s before the paper's event).

OMSimulator: the system carries the vendor annotation its SSD importer reads the system type
from (:func:`oms_annotation`: a weakly coupled system with the fixed-step master ``oms-ma`` at
:data:`STEP_SIZE`), and the DefaultExperiment carries the one its importer reads the result
settings from (:func:`oms_experiment_annotation`; without it the importer warns "Wrong/deprecated
content detected"); the SSD stays valid SSP 1.0 (``ssc:Annotation`` may hold any element) and
its root holds only the elements that importer accepts there (System, Units, DefaultExperiment).

Parameters (``write_ssp(..., plant_preset=..., controller_preset=...)``,
``dht-harness ssp --plant-params``, ``--controller-params``): each SSV file
goes into the archive as ``resources/<stem>.ssv`` and its component gets an
SSP 1.0 parameter binding to it
(``ssd:ParameterBindings/ssd:ParameterBinding source=...``).
FMPy's ``read_ssd`` reads the binding and validates the file against the SSV
schema, but ``simulate_ssp`` does not apply bindings: it sets only the
values of its ``parameter_set`` argument (names prefixed with the
component, ``plant.m``, ``controller.kp0``). :func:`simulate` therefore passes the bound values
as that argument (:func:`binding_parameter_set`); a plain ``simulate_ssp``
call on such an archive runs with the FMUs' own start values.
"""

from __future__ import annotations

import io
import os
import re
import zipfile
from pathlib import Path
from typing import Dict, List, Optional, Tuple
from xml.sax.saxutils import quoteattr

import numpy as np
from fmpy import read_model_description

from .cycle import load_cycle

SSD_NS = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC_NS = "http://ssp-standard.org/SSP1/SystemStructureCommon"
#: OMSimulator's namespace for its vendor annotations (the URI its own exports declare)
OMS_NS = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"
#: the type of OMSimulator's vendor annotation (reverse domain name, as SSP 1.0 asks)
OMS_ANNOTATION_TYPE = "org.openmodelica"
#: OMSimulator's fixed-step master algorithm
OMS_FIXED_STEP_MASTER = "oms-ma"
#: communication step of the system [s] (the controllers' sample period; they accept any step)
STEP_SIZE = 0.01

SYSTEM_NAME = "DhtSystem"
PLANT = "plant"
CONTROLLER = "controller"
#: the drive-cycle component (DhtDriveCycle.fmu)
CYCLE = "cycle"
#: where the cycle FMU finds a trace baked into its copy in the archive (fmu_cycle::BAKED_FILENAME)
BAKED_CYCLE_RESOURCE = "resources/cycle.csv"
#: plant outputs exposed as component connectors although the controller does not read them
PLANT_EVALUATION_OUTPUTS = ("T_clutch", "E_slip", "T_eng", "T_isg", "T_tm")
#: controller outputs exposed the same way: the driver's demand, which the whole-drive metrics read
CONTROLLER_EVALUATION_OUTPUTS = ("T_dem",)
#: top-level outputs (element, connector)
SYSTEM_OUTPUTS = (
    (PLANT, "v_veh"),
    (PLANT, "a_veh"),
    (CONTROLLER, "mode"),
    (PLANT, "T_clutch"),
    (PLANT, "w_eng"),
    (PLANT, "w_in"),
)


def _vars(md, causality):
    return {v.name: v for v in md.modelVariables if v.causality == causality}


def _typ(v):
    return "Integer" if v.type == "Enumeration" else v.type


def connections_by_name(plant_md, ctrl_md, cycle_md=None) -> List[Tuple[str, str, str, str]]:
    """(start element, start connector, end element, end connector) by the contract's name rule;
    ``v_target`` from the cycle component's output of that name, or from the system's input
    connector (start element "") without a cycle."""
    p_out, p_in = _vars(plant_md, "output"), _vars(plant_md, "input")
    c_out, c_in = _vars(ctrl_md, "output"), _vars(ctrl_md, "input")
    y_out = _vars(cycle_md, "output") if cycle_md is not None else {}
    if cycle_md is not None and "v_target" not in y_out:
        raise ValueError("the cycle FMU has no output v_target")
    cons = []
    for name, v in c_in.items():
        if name == "v_target":
            if cycle_md is not None and _typ(y_out[name]) != _typ(v):
                raise ValueError(f"type mismatch on {name}: cycle {y_out[name].type}, controller {v.type}")
            cons.append((CYCLE if cycle_md is not None else "", "v_target", CONTROLLER, name))
        elif name in p_out:
            if _typ(p_out[name]) != _typ(v):
                raise ValueError(f"type mismatch on {name}: plant {p_out[name].type}, controller {v.type}")
            cons.append((PLANT, name, CONTROLLER, name))
    for name, v in p_in.items():
        if name in c_out:
            if _typ(c_out[name]) != _typ(v):
                raise ValueError(f"type mismatch on {name}: controller {c_out[name].type}, plant {v.type}")
            cons.append((CONTROLLER, name, PLANT, name))
    if not any(c[1] == "v_target" for c in cons):
        raise ValueError("the controller has no input v_target")
    return cons


def _connector(name, kind, v, unit_ok=True, indent="        "):
    typ = _typ(v)
    unit = getattr(v, "unit", None) or (getattr(v, "declaredType", None) and getattr(v.declaredType, "unit", None))
    attr = f" unit={quoteattr(unit)}" if (typ == "Real" and unit and unit_ok) else ""
    return f'{indent}<ssd:Connector name={quoteattr(name)} kind="{kind}"><ssc:{typ}{attr}/></ssd:Connector>'


def preset_resource(preset) -> str:
    """Where the archive holds the SSV file of a preset (``dht_harness.ssv.Preset``)."""
    stem = re.sub(r"[^A-Za-z0-9._-]", "_", Path(preset.path).stem) or "plant"
    return f"resources/{stem}.ssv"


def oms_annotation(step_size: float = STEP_SIZE, indent: str = "    ") -> List[str]:
    """The system's vendor annotation for OMSimulator: its SSD importer takes the type of a system
    (weakly coupled co-simulation, a fixed-step master) from
    ``ssd:Annotations/ssc:Annotation[@type="org.openmodelica"]/oms:Annotations/oms:SimulationInformation``
    and refuses a system without it; ``oms:FixedStepMaster`` names the algorithm (``oms-ma``) and
    the communication step. SSP 1.0 allows any element inside ``ssc:Annotation`` (lax), so the SSD
    still validates against the SSP schema; other tools skip the annotation."""
    i = indent
    return [
        f"{i}<ssd:Annotations>",
        f'{i}  <ssc:Annotation type="{OMS_ANNOTATION_TYPE}">',
        f"{i}    <oms:Annotations>",
        f"{i}      <oms:SimulationInformation>",
        f'{i}        <oms:FixedStepMaster description="{OMS_FIXED_STEP_MASTER}" stepSize="{float(step_size)!r}"/>',
        f"{i}      </oms:SimulationInformation>",
        f"{i}    </oms:Annotations>",
        f"{i}  </ssc:Annotation>",
        f"{i}</ssd:Annotations>",
    ]


def oms_experiment_annotation(indent: str = "    ") -> List[str]:
    """The DefaultExperiment's vendor annotation for OMSimulator: its importer reads the result
    settings (result file, logging interval, buffer size; no signal filter: every signal) from
    ``ssd:Annotations/ssc:Annotation[@type="org.openmodelica"]/oms:Annotations/oms:SimulationInformation``
    there and warns "Wrong/deprecated content detected" when a DefaultExperiment has none."""
    i = indent
    return [
        f"{i}<ssd:Annotations>",
        f'{i}  <ssc:Annotation type="{OMS_ANNOTATION_TYPE}">',
        f"{i}    <oms:Annotations>",
        f'{i}      <oms:SimulationInformation resultFile="{SYSTEM_NAME}_res.mat" loggingInterval="0.0" '
        'bufferSize="10"/>',
        f"{i}    </oms:Annotations>",
        f"{i}  </ssc:Annotation>",
        f"{i}</ssd:Annotations>",
    ]


def _unit_of(v) -> Optional[str]:
    """A variable's unit, its own or its declared type's."""
    u = getattr(v, "unit", None)
    if not u and getattr(v, "declaredType", None) is not None:
        u = getattr(v.declaredType, "unit", None)
    return u


def _component_connectors(cons, p_all, c_all):
    """Each component's connectors (everything that takes part in a connection, plus the
    evaluation outputs) and the system outputs: (connectors by component, system outputs)."""
    comp_conn: Dict[str, List[Tuple[str, str]]] = {PLANT: [], CONTROLLER: [], CYCLE: []}
    for se, sc, ee, ec in cons:
        if se:
            comp_conn[se].append((sc, "output"))
        comp_conn[ee].append((ec, "input"))
    for elem, names, md_vars in (
        (PLANT, PLANT_EVALUATION_OUTPUTS, p_all),
        (CONTROLLER, CONTROLLER_EVALUATION_OUTPUTS, c_all),
    ):
        for name in names:
            if name in md_vars and md_vars[name].causality == "output" and (name, "output") not in comp_conn[elem]:
                comp_conn[elem].append((name, "output"))
    sys_outputs = []
    for elem, name in SYSTEM_OUTPUTS:
        md_vars = p_all if elem == PLANT else c_all
        if name in md_vars and md_vars[name].causality == "output":
            sys_outputs.append((elem, name, md_vars[name]))
            if (name, "output") not in comp_conn[elem]:
                comp_conn[elem].append((name, "output"))
    return comp_conn, sys_outputs


def _units_used(comp_conn, p_all, c_all, y_all) -> set:
    """The units the connectors written refer to."""
    units = set()
    for elem, lst in comp_conn.items():
        md_vars = {PLANT: p_all, CONTROLLER: c_all, CYCLE: y_all}[elem]
        for name, _kind in lst:
            v = md_vars[name]
            if _typ(v) == "Real" and _unit_of(v):
                units.add(_unit_of(v))
    if _unit_of(c_all["v_target"]):
        units.add(_unit_of(c_all["v_target"]))
    return units


def _units_xml(units, unit_defs) -> List[str]:
    """The ssd:Units block (empty without units)."""
    if not units:
        return []
    L = ["  <ssd:Units>"]
    for u in sorted(units):
        d = unit_defs.get(u)
        bu = getattr(d, "baseUnit", None) if d is not None else None
        attrs = ""
        if bu is not None:
            for key in ("kg", "m", "s", "A", "K", "mol", "cd", "rad"):
                val = getattr(bu, key, 0)
                if val:
                    attrs += f' {key}="{int(val)}"'
            for key in ("factor", "offset"):
                val = getattr(bu, key, None)
                if val not in (None, 1.0 if key == "factor" else 0.0):
                    attrs += f' {key}="{val}"'
        L.append(f"    <ssc:Unit name={quoteattr(u)}><ssc:BaseUnit{attrs}/></ssc:Unit>")
    L.append("  </ssd:Units>")
    return L


def _elements_xml(comp_conn, components, bindings: Dict[str, str]) -> List[str]:
    """The ssd:Elements block: (name, source, variables) per component; ``bindings``: component name -> archive
    path of the SSV file bound to it."""
    L = ["    <ssd:Elements>"]
    for elem, res, md_vars in components:
        L.append(f'      <ssd:Component name="{elem}" type="application/x-fmu-sharedlibrary" source={quoteattr(res)}>')
        L.append("        <ssd:Connectors>")
        for name, kind in comp_conn[elem]:
            L.append(_connector(name, kind, md_vars[name], indent="          "))
        L.append("        </ssd:Connectors>")
        if bindings.get(elem):
            L.append("        <ssd:ParameterBindings>")
            L.append(
                f'          <ssd:ParameterBinding type="application/x-ssp-parameter-set" '
                f"source={quoteattr(bindings[elem])}/>"
            )
            L.append("        </ssd:ParameterBindings>")
        L.append("      </ssd:Component>")
    L.append("    </ssd:Elements>")
    return L


def build_ssd(
    plant_md,
    ctrl_md,
    plant_res: str,
    ctrl_res: str,
    stop_time: float = 1800.0,
    plant_binding: Optional[str] = None,
    step_size: float = STEP_SIZE,
    controller_binding: Optional[str] = None,
    cycle_md=None,
    cycle_res: Optional[str] = None,
) -> str:
    """The SSD text; plant_binding, controller_binding: archive paths of SSV files bound to the plant and
    controller components; step_size: the communication step of OMSimulator's master (:func:`oms_annotation`);
    cycle_md, cycle_res: the drive-cycle FMU's model description and archive path (the system then has no
    input: the cycle component feeds v_target)."""
    cons = connections_by_name(plant_md, ctrl_md, cycle_md)
    p_all = {v.name: v for v in plant_md.modelVariables}
    c_all = {v.name: v for v in ctrl_md.modelVariables}
    y_all = {v.name: v for v in cycle_md.modelVariables} if cycle_md is not None else {}
    comp_conn, sys_outputs = _component_connectors(cons, p_all, c_all)
    units = _units_used(comp_conn, p_all, c_all, y_all)
    mds = [plant_md, ctrl_md] + ([cycle_md] if cycle_md is not None else [])
    unit_defs = {u.name: u for md in mds for u in getattr(md, "unitDefinitions", [])}
    description = (
        "DHT plant, hybrid control unit and drive cycle, connected by name; the cycle feeds v_target [m/s]"
        if cycle_md is not None
        else "DHT plant and hybrid control unit, connected by name; input v_target [m/s] is the cycle target speed"
    )

    L = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<ssd:SystemStructureDescription xmlns:ssc="{SSC_NS}" xmlns:ssd="{SSD_NS}" xmlns:oms="{OMS_NS}" version="1.0" '
        f'name="{SYSTEM_NAME}" generationTool="dht-harness">',
        f"  <ssd:System name={quoteattr(SYSTEM_NAME)} description={quoteattr(description)}>",
        "    <ssd:Connectors>",
    ]
    if cycle_md is None:
        L.append(_connector("v_target", "input", c_all["v_target"], indent="      "))
    for _elem, name, v in sys_outputs:
        L.append(_connector(name, "output", v, indent="      "))
    L.append("    </ssd:Connectors>")
    bindings = {PLANT: plant_binding, CONTROLLER: controller_binding}
    components = [(CONTROLLER, ctrl_res, c_all), (PLANT, plant_res, p_all)]
    if cycle_md is not None:
        components.insert(0, (CYCLE, cycle_res, y_all))
    L.extend(_elements_xml(comp_conn, components, bindings))
    L.append("    <ssd:Connections>")
    for se, sc, ee, ec in cons:
        start = f'startElement="{se}" ' if se else ""
        L.append(f'      <ssd:Connection {start}startConnector="{sc}" endElement="{ee}" endConnector="{ec}"/>')
    for elem, name, _v in sys_outputs:
        L.append(f'      <ssd:Connection startElement="{elem}" startConnector="{name}" endConnector="{name}"/>')
    L.append("    </ssd:Connections>")
    L.extend(oms_annotation(step_size))
    L.append("  </ssd:System>")
    L.extend(_units_xml(units, unit_defs))
    L.append(f'  <ssd:DefaultExperiment startTime="0.0" stopTime="{float(stop_time)}">')
    L.extend(oms_experiment_annotation())
    L.append("  </ssd:DefaultExperiment>")
    L.append("</ssd:SystemStructureDescription>")
    return "\n".join(L) + "\n"


def write_ssp(
    plant_fmu: str,
    controller_fmu: str,
    out_path: str,
    stop_time: float = 1800.0,
    plant_preset=None,
    controller_preset=None,
    cycle_fmu: Optional[str] = None,
    cycle_csv: Optional[str] = None,
) -> str:
    """Write the SSP archive; returns its path.

    plant_preset, controller_preset: checked ``dht_harness.ssv.Preset`` objects (``ssv.load``,
    ``ssv.load_controller``); each file is stored as :func:`preset_resource` and bound to its component.
    cycle_fmu: the drive-cycle FMU, whose output v_target feeds the controller (no system input);
    cycle_csv: a trace baked into the archive's copy of that FMU as :data:`BAKED_CYCLE_RESOURCE`, which
    the FMU plays instead of its WLTC (checked first by the eval crate's reader: a malformed or undrivable
    file raises ``CycleError`` and nothing is written).
    """
    for p in (plant_fmu, controller_fmu) + ((cycle_fmu,) if cycle_fmu else ()):
        if not os.path.isfile(p):
            raise FileNotFoundError(f"FMU not found: {p}")
    if cycle_csv is not None and cycle_fmu is None:
        raise ValueError("a trace to bake (cycle_csv) needs the drive-cycle FMU (cycle_fmu)")
    cycle_bytes = None
    if cycle_csv is not None:
        load_cycle(cycle_csv)  # the FMU's own reader: refuse here what it would refuse at initialization
        cycle_bytes = Path(cycle_csv).read_bytes()
    plant_md = read_model_description(plant_fmu, validate=False)
    ctrl_md = read_model_description(controller_fmu, validate=False)
    cycle_md = read_model_description(cycle_fmu, validate=False) if cycle_fmu else None
    plant_res = "resources/" + os.path.basename(plant_fmu)
    ctrl_res = "resources/" + os.path.basename(controller_fmu)
    cycle_res = "resources/" + os.path.basename(cycle_fmu) if cycle_fmu else None
    presets = {elem: p for elem, p in ((PLANT, plant_preset), (CONTROLLER, controller_preset)) if p is not None}
    bound = {elem: preset_resource(p) for elem, p in presets.items()}  # component -> archive path
    if len(set(bound.values())) < len(bound):
        raise ValueError(f"{out_path}: the plant's and the controller's parameter files have the same name")
    ssd = build_ssd(
        plant_md,
        ctrl_md,
        plant_res,
        ctrl_res,
        stop_time,
        plant_binding=bound.get(PLANT),
        controller_binding=bound.get(CONTROLLER),
        cycle_md=cycle_md,
        cycle_res=cycle_res,
    )
    os.makedirs(os.path.dirname(os.path.abspath(out_path)), exist_ok=True)
    tmp = out_path + ".tmp"
    try:
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("SystemStructure.ssd", ssd)
            z.write(plant_fmu, plant_res)
            z.write(controller_fmu, ctrl_res)
            if cycle_fmu:
                z.writestr(cycle_res, _cycle_fmu_bytes(cycle_fmu, cycle_bytes))
            for elem, res in bound.items():
                z.write(presets[elem].path, res)
        # check it the way FMPy reads it (schema validation of the SSD and the bound SSV included)
        from fmpy.ssp.ssd import read_ssd

        try:
            read_ssd(tmp, validate=True)
        except Exception as e:
            raise ValueError(f"{out_path}: FMPy refuses the archive: {e}") from None
        os.replace(tmp, out_path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return out_path


def _cycle_fmu_bytes(cycle_fmu: str, trace: Optional[bytes]) -> bytes:
    """The cycle FMU as stored in the archive: the file itself, or with ``trace`` as
    :data:`BAKED_CYCLE_RESOURCE` (replacing one the FMU already holds)."""
    if trace is None:
        return Path(cycle_fmu).read_bytes()
    buf = io.BytesIO()
    with zipfile.ZipFile(cycle_fmu) as src, zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as dst:
        for info in src.infolist():
            if info.filename != BAKED_CYCLE_RESOURCE:
                dst.writestr(info, src.read(info.filename))
        dst.writestr(BAKED_CYCLE_RESOURCE, trace)
    return buf.getvalue()


def has_system_input(ssp_path: str) -> bool:
    """Whether the archive's system has the top-level input v_target (no cycle component)."""
    from fmpy.ssp.ssd import read_ssd

    return any(c.kind == "input" and c.name == "v_target" for c in read_ssd(ssp_path, validate=False).system.connectors)


def binding_parameter_set(ssp_path: str):
    """The values bound by the SSD's ParameterBindings as an FMPy ParameterSet for simulate_ssp's
    parameter_set argument (names prefixed with the component path, values converted from the SSV
    text), or None when the SSD binds none. simulate_ssp reads bindings but does not apply them."""
    from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd

    ssd = read_ssd(ssp_path, validate=False)
    out = []

    def walk(element, path):
        for b in getattr(element, "parameterBindings", []):
            prefix = path + (b.prefix or "")
            for ps in b.parameterValues:
                for p in ps.parameters:
                    if p.type == "Real":
                        value = float(p.value)
                    elif p.type in ("Integer", "Enumeration"):
                        value = int(p.value)
                    elif p.type == "Boolean":
                        value = p.value.strip() in ("true", "1")
                    else:
                        raise ValueError(
                            f"{ssp_path}: parameter {p.name} of type {p.type} cannot be passed to simulate_ssp"
                        )
                    out.append(Parameter(name=prefix + p.name, type=p.type, value=value))
        for child in getattr(element, "elements", []):
            walk(child, path + child.name + ".")

    walk(ssd.system, "")
    return ParameterSet(name="bindings", parameters=out) if out else None


def simulate(
    ssp_path: str, v_target, stop_time: float, step_size: float = 0.01, start_time: float = 0.0, plant_params=None
):
    """Run the SSP with FMPy's simulate_ssp (a thin convenience; the archive does not need it).

    v_target: the target speed [m/s] as a function of time for an archive with the top-level input
    (no cycle component); ignored (may be None) for an archive whose cycle component feeds it.
    simulate_ssp does not apply the SSD's parameter bindings, so their values are handed to it as
    its parameter_set (:func:`binding_parameter_set`), followed by plant_params: start values of
    the plant by name, which win over a bound value of the same name.
    """
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    bound = binding_parameter_set(ssp_path)
    params = list(bound.parameters) if bound is not None else []
    if plant_params:
        names = {f"{PLANT}.{k}" for k in plant_params}
        params = [p for p in params if p.name not in names]
        params += [Parameter(name=f"{PLANT}.{k}", value=v) for k, v in plant_params.items()]
    pset = ParameterSet(name="start values", parameters=params) if params else None
    return simulate_ssp(
        ssp_path,
        start_time=start_time,
        stop_time=stop_time,
        step_size=step_size,
        input={"v_target": v_target} if has_system_input(ssp_path) else {},
        parameter_set=pset,
    )


def record_from_result(res, h: float = 0.01):
    """A structured array in the harness's layout from simulate_ssp's result, for dht_harness.metrics.

    simulate_ssp stores, in the row labelled ``time``, the values after the step
    that starts there; they are placed at time + h here.
    """

    cols = {
        "v_veh": "plant.v_veh",
        "a_veh": "plant.a_veh",
        "w_eng": "plant.w_eng",
        "w_in": "plant.w_in",
        "T_clutch": "plant.T_clutch",
        "E_slip": "plant.E_slip",
        "mode": "controller.mode",
        "v_target": "controller.v_target",
        "T_dem": "controller.T_dem",
        "T_brake_req": "controller.T_brake_req",
        "p_clutch": "plant.p_clutch",
        "T_eng": "plant.T_eng",
        "T_isg": "plant.T_isg",
        "T_tm": "plant.T_tm",
    }
    names = res.dtype.names
    present = {k: v for k, v in cols.items() if v in names}
    dtype = [("time", np.float64)] + [(k, np.int32 if k == "mode" else np.float64) for k in present]
    out = np.empty(len(res), dtype=dtype)
    out["time"] = np.round((res["time"] + h) / h) * h
    for k, v in present.items():
        out[k] = res[v]
    return out
