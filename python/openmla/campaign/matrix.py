"""Campaign matrices (docs/campaign.md): a base scenario per arm plus overrides, over the axes
Hs x period x heading x arm x planner x reference x joints x seeds. Every case is one closed-loop
connection (`mla run`) of the scenario file the matrix gives it.

Every error names the matrix file, the line and the key (an unknown key, an empty axis, a value
of the wrong type or out of range, an arm without a base) and is raised before any case runs.
"""
import dataclasses
import itertools
import json
import math
import re

import yaml

from .. import sea

# The full-scale sea states the scenario files accept (mla/sea/spectrum.hpp), checked here too
# so that the error names the matrix's axis.
HS_RANGE_M = sea.HS_RANGE_M
PERIOD_RANGE_S = sea.PERIOD_RANGE_S
HEADING_RANGE_DEG = sea.DIRECTION_RANGE_DEG
SEED_MAX = 2**64 - 1
PLANNERS = ("reactive", "feedforward", "predictive")
REFERENCES = ("oracle", "persistence", "predicted")
JOINTS = ("hydraulic", "ideal")
PERIOD_KINDS = ("tp", "tz", "t1")

AXES = ("hs_m", "period_s", "heading_deg", "arm", "planner", "reference", "joints", "seeds")
TOP_KEYS = ("name", "description", "arms", "sea", "axes")
ARM_KEYS = ("base", "scale", "overrides")
SEA_KEYS = ("period_kind", "gamma", "vessels", "spreading_s", "directions")


class MatrixError(ValueError):
    """A matrix file that cannot be run: the message names the file, the line and the key."""


@dataclasses.dataclass(frozen=True)
class Case:
    """One closed-loop connection run of a campaign."""

    arm: str
    hs_m: float
    period_s: float
    heading_deg: float
    planner: str
    reference: str
    joints: str
    seed: int

    @property
    def id(self):
        """Stable case id: the same parameters give the same id in every run and resume."""
        return (f"{self.arm}-hs{_num(self.hs_m)}-t{_num(self.period_s)}-dir{_num(self.heading_deg)}"
                f"-{self.planner}-{self.reference}-{self.joints}-seed{self.seed}")

    def params(self):
        return dataclasses.asdict(self)


@dataclasses.dataclass
class ArmBase:
    base: str  # a built-in connection scenario
    scale: float  # Froude scale denominator of the sea (4: 1/4 scale)
    overrides: dict


@dataclasses.dataclass
class Matrix:
    source: str
    name: str
    description: str
    arms: dict  # arm name -> ArmBase
    sea: dict  # motion keys common to every case
    axes: dict  # axis -> list of values

    def cases(self):
        """Every case, in a fixed order (arm, heading, period, Hs, planner, ..., seed)."""
        a = self.axes
        for arm, heading, period, hs, planner, reference, joints, seed in itertools.product(
                a["arm"], a["heading_deg"], a["period_s"], a["hs_m"], a["planner"],
                a["reference"], a["joints"], a["seeds"]):
            yield Case(arm, hs, period, heading, planner, reference, joints, seed)

    def scenario_text(self, case):
        """The scenario file of a case (docs/sim.md): the arm's base and overrides, the sea of
        the case and its planner, reference and joints."""
        arm = self.arms[case.arm]
        doc = {"name": case.id, "base": arm.base}
        doc.update(arm.overrides)
        planning = dict(doc.get("planning", {}))
        planning["planner"] = case.planner
        planning["reference"] = case.reference
        doc["planning"] = planning
        doc["joints"] = case.joints
        motion = {"type": "sea", "hs_m": case.hs_m, "period_s": case.period_s,
                  "period_kind": self.sea.get("period_kind", "tp"),
                  "direction_deg": case.heading_deg, "scale": arm.scale,
                  "vessels": self.sea.get("vessels", "parametric")}
        for key in ("gamma", "spreading_s", "directions"):
            if key in self.sea:
                motion[key] = self.sea[key]
        doc["motion"] = motion
        return "".join(f"{k}: {_yaml_value(v)}\n" for k, v in doc.items())


def _num(x):
    text = repr(float(x)) if not float(x).is_integer() else str(int(x))
    return text.replace("-", "m")


def _yaml_value(v):
    if isinstance(v, Raw):
        return str(v)
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_yaml_value(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_yaml_value(x) for x in v) + "]"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        plain = re.fullmatch(r"[A-Za-z_][A-Za-z0-9_.\-]*", v) and v.lower() not in (
            "true", "false", "yes", "no", "on", "off", "null")
        return v if plain else json.dumps(v)
    return str(v)


def _fail(source, node, key, message):
    line = node.start_mark.line + 1 if node is not None else 0
    raise MatrixError(f"{source}:{line}: {key}: {message}")


def _mapping(source, node, key, allowed):
    if not isinstance(node, yaml.MappingNode):
        _fail(source, node, key, "expected a mapping")
    out = {}
    for k, v in node.value:
        name = k.value
        path = f"{key}.{name}" if key else name
        if allowed is not None and name not in allowed:
            _fail(source, k, path, f"unknown key (expected one of {', '.join(allowed)})")
        if name in out:
            _fail(source, k, path, "given twice")
        out[name] = (k, v)
    return out


def _scalar(source, node, key):
    if not isinstance(node, yaml.ScalarNode):
        _fail(source, node, key, "expected a single value")
    return node.value


def _number(source, node, key, lo, hi):
    text = _scalar(source, node, key)
    try:
        x = float(text)
    except ValueError:
        _fail(source, node, key, f"expected a decimal number, got '{text}'")
    if not math.isfinite(x) or text.strip().lower().startswith(("0x", "+0x", "-0x")):
        _fail(source, node, key, f"expected a finite decimal number, got '{text}'")
    if not lo <= x <= hi:
        _fail(source, node, key, f"= {text} is out of range [{lo:g}, {hi:g}]")
    return x


def _integer(source, node, key, lo, hi):
    text = _scalar(source, node, key)
    if not text.strip().isdigit():
        _fail(source, node, key, f"expected a non-negative integer, got '{text}'")
    x = int(text)
    if not lo <= x <= hi:
        _fail(source, node, key, f"= {text} is out of range [{lo}, {hi}]")
    return x


def _name(source, node, key, names):
    text = _scalar(source, node, key)
    if names is not None and text not in names:
        _fail(source, node, key, f"expected one of {', '.join(names)}, got '{text}'")
    return text


def _axis(source, node, key, parse):
    if not isinstance(node, yaml.SequenceNode):
        _fail(source, node, key, "expected a list of values")
    if not node.value:
        _fail(source, node, key, "empty axis: give at least one value")
    values = []
    for i, item in enumerate(node.value):
        v = parse(source, item, f"{key}[{i}]")
        if v in values:
            _fail(source, item, f"{key}[{i}]", f"value {item.value} given twice")
        values.append(v)
    return values


class Raw(str):
    """YAML text of an override, passed to the scenario file as it was written."""


def _emit(node):
    """The flow-style YAML text of a node, every scalar as written (the scenario reader, not
    this one, decides what a value means)."""
    if isinstance(node, yaml.MappingNode):
        return "{" + ", ".join(f"{k.value}: {_emit(v)}" for k, v in node.value) + "}"
    if isinstance(node, yaml.SequenceNode):
        return "[" + ", ".join(_emit(v) for v in node.value) + "]"
    if node.style in ("'", '"'):
        return json.dumps(node.value)
    return node.value


def parse_matrix(text, source="<matrix>"):
    """The Matrix of a YAML text. MatrixError names the source, line and key."""
    try:
        root = yaml.compose(text)
    except yaml.YAMLError as e:
        raise MatrixError(f"{source}: not YAML: {e}") from None
    if root is None:
        raise MatrixError(f"{source}: empty matrix file")
    top = _mapping(source, root, "", TOP_KEYS)
    for required in ("arms", "axes"):
        if required not in top:
            _fail(source, root, required, "missing")
    arms = {}
    for arm, (knode, vnode) in _mapping(source, top["arms"][1], "arms", None).items():
        entries = _mapping(source, vnode, f"arms.{arm}", ARM_KEYS)
        if "base" not in entries:
            _fail(source, vnode, f"arms.{arm}.base", "missing (a built-in connection scenario)")
        base = _scalar(source, entries["base"][1], f"arms.{arm}.base")
        scale = 1.0
        if "scale" in entries:
            scale = _number(source, entries["scale"][1], f"arms.{arm}.scale", *sea.FROUDE_SCALE_RANGE)
        overrides = {}
        if "overrides" in entries:
            onode = entries["overrides"][1]
            o = _mapping(source, onode, f"arms.{arm}.overrides", None)
            for forbidden in ("name", "base", "motion", "joints", "seed"):
                if forbidden in o:
                    _fail(source, o[forbidden][0], f"arms.{arm}.overrides.{forbidden}",
                          "set by the campaign (base, axes); not an override")
            for key, (_, value) in o.items():
                overrides[key] = Raw(_emit(value))
            if "planning" in o:
                planning = _mapping(source, o["planning"][1], f"arms.{arm}.overrides.planning", None)
                for forbidden in ("planner", "reference"):
                    if forbidden in planning:
                        _fail(source, planning[forbidden][0],
                              f"arms.{arm}.overrides.planning.{forbidden}",
                              "an axis of the matrix (axes.planner, axes.reference); not an override")
                overrides["planning"] = {k: Raw(_emit(v)) for k, (_, v) in planning.items()}
        arms[arm] = ArmBase(base, scale, overrides)
    sea_keys = {}
    if "sea" in top:
        s = _mapping(source, top["sea"][1], "sea", SEA_KEYS)
        if "period_kind" in s:
            sea_keys["period_kind"] = _name(source, s["period_kind"][1], "sea.period_kind", PERIOD_KINDS)
        if "vessels" in s:
            sea_keys["vessels"] = _name(source, s["vessels"][1], "sea.vessels", ("parametric", "wamit"))
        if "gamma" in s:
            sea_keys["gamma"] = _number(source, s["gamma"][1], "sea.gamma", *sea.GAMMA_RANGE)
        if "spreading_s" in s:
            sea_keys["spreading_s"] = _number(source, s["spreading_s"][1], "sea.spreading_s",
                                              *sea.SPREADING_S_RANGE)
        if "directions" in s:
            sea_keys["directions"] = _integer(source, s["directions"][1], "sea.directions",
                                              *sea.DIRECTIONS_RANGE)
    ax = _mapping(source, top["axes"][1], "axes", AXES)
    for axis in AXES:
        if axis not in ax:
            _fail(source, top["axes"][1], f"axes.{axis}", "missing (give at least one value)")

    def number(lo, hi):
        return lambda s, n, k: _number(s, n, k, lo, hi)

    def name(names):
        return lambda s, n, k: _name(s, n, k, names)

    axes = {
        "hs_m": _axis(source, ax["hs_m"][1], "axes.hs_m", number(*HS_RANGE_M)),
        "period_s": _axis(source, ax["period_s"][1], "axes.period_s", number(*PERIOD_RANGE_S)),
        "heading_deg": _axis(source, ax["heading_deg"][1], "axes.heading_deg",
                             number(*HEADING_RANGE_DEG)),
        "arm": _axis(source, ax["arm"][1], "axes.arm", name(tuple(arms))),
        "planner": _axis(source, ax["planner"][1], "axes.planner", name(PLANNERS)),
        "reference": _axis(source, ax["reference"][1], "axes.reference", name(REFERENCES)),
        "joints": _axis(source, ax["joints"][1], "axes.joints", name(JOINTS)),
        "seeds": _axis(source, ax["seeds"][1], "axes.seeds",
                       lambda s, n, k: _integer(s, n, k, 0, SEED_MAX)),
    }
    name_ = _scalar(source, top["name"][1], "name") if "name" in top else source
    description = _scalar(source, top["description"][1], "description") if "description" in top else ""
    return Matrix(source, name_, description, arms, sea_keys, axes)


def load_matrix(path):
    """The Matrix of a file; MatrixError for a missing file or a folder."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as e:
        raise MatrixError(f"{path}: cannot read the matrix file: {e}") from None
    return parse_matrix(text, str(path))


def check_scenarios(matrix):
    """Parses the scenario of every distinct case (all seeds share one) with the library's
    strict reader, so that an override or base the scenario files refuse is named before any
    case runs: MatrixError with the case and the reader's message."""
    from .. import sim

    seen = set()
    for case in matrix.cases():
        key = dataclasses.replace(case, seed=0)
        if key in seen:
            continue
        seen.add(key)
        try:
            sim.parse_connection_scenario(matrix.scenario_text(case), f"case {case.id}", case.seed)
        except ValueError as e:
            raise MatrixError(f"{matrix.source}: arms.{case.arm} (base "
                              f"{matrix.arms[case.arm].base}): {e}") from None
