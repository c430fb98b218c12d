"""What an import is asked to do: the files, and the overrides for what a URDF gets wrong or
leaves out. Parsed from the command line or from a recipe (``models/import/<name>.toml``)."""

from __future__ import annotations

import importlib.metadata
import math
import re
import sysconfig
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .mapping import KIND_TOKENS, KINDS, LEG_TOKENS, LEGS
from .parse import UrdfError

NAME = re.compile(r"[a-z0-9_]+")


class OptionError(ValueError):
    """A command-line option the importer cannot use."""


@dataclass(frozen=True)
class Source:
    """A file to read, and how the output records where it came from (no path of this
    machine: example-robot-data's version and relative path, or the path as the user gave it)."""

    path: Path
    label: str


@dataclass(frozen=True)
class Options:
    """One import. Limit overrides are keyed by joint kind (``"HAA"``), by leg and kind
    (``"LF.HAA"``) or by the URDF's joint name (``"FL_hip_joint"``); the more specific key wins.
    Legs and kinds may be given in the URDF's words too (``FL``, ``RR``, ``hip``, ``calf``):
    they are stored as quadbal's (:func:`leg_key`, :func:`joint_key`)."""

    name: str
    urdf: Source
    srdf: Source | None = None
    pose: str = "standing"
    friction: float = 0.25
    joints: dict[str, str] = field(default_factory=dict)
    position_limits: dict[str, tuple[float, float]] = field(default_factory=dict)
    velocity_limits: dict[str, float] = field(default_factory=dict)
    torque_limits: dict[str, float] = field(default_factory=dict)
    nominal: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    foot_frames: dict[str, str] = field(default_factory=dict)
    #: contact sphere radius per leg (m), replacing the URDF's (or a point foot's 0)
    foot_radii: dict[str, float] = field(default_factory=dict)
    #: the recipe file as given, if the import came from one
    recipe: str | None = None

    def override(self, table: dict, leg: str, kind: str, joint: str):
        """The override of ``table`` for joint ``kind`` of ``leg``, named ``joint`` in the
        URDF, or None."""
        return table.get(joint, table.get(f"{leg}.{kind}", table.get(kind)))

    def joint_name_keys(self) -> set[str]:
        """The override keys that are URDF joint names (resolved against the file)."""
        return {k for table in (self.position_limits, self.velocity_limits, self.torque_limits)
                for k in table if k not in KINDS and "." not in k}

    def regenerate(self) -> str:
        """The command that regenerates the output."""
        if self.recipe is not None:
            return f"`make import ROBOT={self.name}`"
        return "the same import-urdf command (make import-urdf, with these options)"

    def describe(self) -> str:
        """The options in command-line form, in a fixed order."""
        parts = [f"--recipe {self.recipe}"] if self.recipe else []
        if self.srdf:
            parts.append(f"--pose {self.pose}")
        parts.append(f"--friction {self.friction!r}")
        parts += [f"--joint {k}={v}" for k, v in _ordered(self.joints)]
        for flag, table, fmt in (
            ("--position-limit", self.position_limits, lambda v: f"{v[0]!r}:{v[1]!r}"),
            ("--velocity-limit", self.velocity_limits, repr),
            ("--torque-limit", self.torque_limits, repr),
        ):
            if table:
                parts.append(f"{flag} " + ",".join(f"{k}={fmt(v)}" for k, v in _ordered(table)))
        parts += [f"--nominal {leg}=" + ",".join(repr(a) for a in self.nominal[leg])
                  for leg in LEGS if leg in self.nominal]
        parts += [f"--foot-frame {leg}={self.foot_frames[leg]}"
                  for leg in LEGS if leg in self.foot_frames]
        parts += [f"--foot-radius {leg}={self.foot_radii[leg]!r}"
                  for leg in LEGS if leg in self.foot_radii]
        return " ".join(parts)


def _ordered(table: dict):
    """Items keyed by kind or leg.kind, kinds first, in quadbal's leg and joint order, then
    those keyed by a URDF joint name, alphabetically."""
    order = list(KINDS) + [f"{leg}.{k}" for leg in LEGS for k in KINDS]
    return sorted(table.items(),
                  key=lambda kv: (order.index(kv[0]), "") if kv[0] in order else (len(order), kv[0]))


# ------------------------------------------------------------------------ example-robot-data


def erd_share() -> Path:
    """example-robot-data's ``share/example-robot-data`` in this Python environment."""
    return Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share" / "example-robot-data"


def erd_source(relative: str) -> Source:
    """A file of example-robot-data, by its path relative to ``share/example-robot-data``."""
    version = importlib.metadata.version("example-robot-data")
    return Source(erd_share() / relative, f"example-robot-data {version}: {relative}")


def given_source(given: str) -> Source:
    """A file as the user named it; inside example-robot-data, recorded as one of its files."""
    path = Path(given)
    try:
        relative = path.resolve().relative_to(erd_share().resolve())
    except (ValueError, OSError):
        return Source(path, given)
    return erd_source(relative.as_posix())


# ---------------------------------------------------------------------- command-line values


def number(text: str, what: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise OptionError(f"{what}: \"{text}\" is not a number") from None
    if not math.isfinite(x):
        raise OptionError(f"{what}: {text} is not finite")
    return x


def leg_key(text: str) -> str | None:
    """quadbal's leg for ``text``: its own (LF, RF, LH, RH) or a URDF's word for it (FL, FR,
    RL, RR, HL, HR, any case), else None."""
    t = text.strip()
    return t if t in LEGS else LEG_TOKENS.get(t.lower())


def joint_key(text: str) -> str | None:
    """quadbal's joint kind for ``text``: HAA, HFE, KFE (any case) or hip, thigh, calf, knee."""
    t = text.strip()
    return t.upper() if t.upper() in KINDS else KIND_TOKENS.get(t.lower())


def _key(key: str, what: str) -> str:
    """A limit override's key: a kind, LEG.KIND (either in quadbal's or the URDF's words), or
    else a URDF joint name, checked against the file when the import maps its joints."""
    key = key.strip()
    if not key:
        raise OptionError(f"{what}: an empty joint key")
    if joint_key(key):
        return joint_key(key)
    leg, dot, kind = key.partition(".")
    if dot and leg_key(leg) and joint_key(kind):
        return f"{leg_key(leg)}.{joint_key(kind)}"
    return key


def per_joint(texts: list[str], what: str, value) -> dict:
    """``--torque-limit 2.7`` (every joint) or ``--torque-limit HAA=2.7,LF.KFE=3`` (repeatable);
    ``value`` parses one value."""
    table = {}
    for text in texts:
        if "=" not in text:
            table.update({k: value(text, what) for k in KINDS})
            continue
        for item in text.split(","):
            key, _, v = item.partition("=")
            table[_key(key.strip(), what)] = value(v.strip(), what)
    return table


def range_value(text: str, what: str) -> tuple[float, float]:
    lo, sep, hi = text.partition(":")
    if not sep:
        raise OptionError(f"{what}: \"{text}\" is not LOWER:UPPER")
    return (number(lo, what), number(hi, what))


def per_leg(texts: list[str], what: str) -> dict[str, str]:
    """``LEG=VALUE`` items, one leg each; LEG in quadbal's words or the URDF's."""
    table = {}
    for text in texts:
        leg, sep, value = text.partition("=")
        if not sep or leg_key(leg) is None:
            raise OptionError(f"{what}: \"{text}\" is not LEG=VALUE with LEG one of "
                              f"{', '.join(LEGS)} (or the URDF's FL, FR, RL/HL, RR/HR)")
        table[leg_key(leg)] = value
    return table


def foot_radii(texts: list[str]) -> dict[str, float]:
    """``--foot-radius 0.022`` (every leg) or ``--foot-radius LF=0.02,FR=0.021``."""
    table = {}
    for text in texts:
        items = [f"{leg}={text}" for leg in LEGS] if "=" not in text else text.split(",")
        for leg, value in per_leg(items, "--foot-radius").items():
            r = number(value, f"--foot-radius {leg}")
            if not 0.0 <= r <= 0.5:
                raise OptionError(f"--foot-radius {leg}: {r!r} m is not in [0, 0.5]")
            table[leg] = r
    return table


def nominal_values(texts: list[str]) -> dict[str, tuple[float, float, float]]:
    """``--nominal LF=0,0.8,-1.6``: HAA, HFE, KFE angles of one leg."""
    table = {}
    for leg, text in per_leg(texts, "--nominal").items():
        angles = tuple(number(t, f"--nominal {leg}") for t in text.split(","))
        if len(angles) != 3:
            raise OptionError(f"--nominal {leg}: \"{text}\" is not 3 angles HAA,HFE,KFE")
        table[leg] = angles
    return table


def joint_mapping(texts: list[str]) -> dict[str, str]:
    """``--joint LF.HAA=name``, all 12 or none."""
    table = {}
    for text in texts:
        key, sep, name = text.partition("=")
        key = _key(key, "--joint") if sep else ""
        if not sep or "." not in key:
            raise OptionError(f"--joint: \"{text}\" is not LEG.JOINT=NAME (e.g. LF.HAA=my_joint)")
        table[key] = name
    if table and len(table) != len(LEGS) * len(KINDS):
        missing = [f"{l}.{k}" for l in LEGS for k in KINDS if f"{l}.{k}" not in table]
        raise OptionError(f"--joint maps {len(table)} joints, not 12: missing {', '.join(missing)}")
    return table


def check_name(name: str) -> str:
    if not NAME.fullmatch(name):
        raise OptionError(f"--name \"{name}\": a model name is [a-z0-9_]+")
    return name


# -------------------------------------------------------------------------------- recipes

RECIPE_KEYS = {"urdf", "srdf", "pose", "friction", "joints", "position_limit", "velocity_limit",
               "torque_limit", "nominal", "foot_frame", "foot_radius"}


def load_recipe(path: str) -> Options:
    """A recipe ``models/import/<name>.toml``: the robot is named after the file. Paths in it
    are relative to example-robot-data's ``share/example-robot-data``, or absolute."""
    try:
        with open(path, "rb") as f:
            raw = tomllib.load(f)
    except FileNotFoundError:
        raise UrdfError(path, "", "no such recipe") from None
    except tomllib.TOMLDecodeError as e:
        raise UrdfError(path, "", f"not TOML: {e}") from None
    unknown = sorted(set(raw) - RECIPE_KEYS)
    if unknown:
        raise UrdfError(path, unknown[0], f"unknown key (known: {', '.join(sorted(RECIPE_KEYS))})")
    if "urdf" not in raw:
        raise UrdfError(path, "urdf", "missing")

    def source(given: str) -> Source:
        return Source(Path(given), given) if Path(given).is_absolute() else erd_source(given)

    def table(key: str, value) -> dict:
        try:
            return {k: value(v, f"{key}.{k}") for k, v in raw.get(key, {}).items()}
        except (TypeError, ValueError) as e:
            raise UrdfError(path, key, str(e)) from None

    try:
        return Options(
            name=check_name(Path(path).stem),
            urdf=source(raw["urdf"]),
            srdf=source(raw["srdf"]) if "srdf" in raw else None,
            pose=raw.get("pose", "standing"),
            friction=float(raw.get("friction", 0.25)),
            joints=joint_mapping([f"{k}={v}" for k, v in raw.get("joints", {}).items()]),
            position_limits={_key(k, "position_limit"): v for k, v in table(
                "position_limit", lambda v, w: (float(v[0]), float(v[1]))).items()},
            velocity_limits={_key(k, "velocity_limit"): v for k, v in table(
                "velocity_limit", lambda v, w: float(v)).items()},
            torque_limits={_key(k, "torque_limit"): v for k, v in table(
                "torque_limit", lambda v, w: float(v)).items()},
            nominal=nominal_values([f"{k}=" + ",".join(repr(float(a)) for a in v)
                                    for k, v in raw.get("nominal", {}).items()]),
            foot_frames=per_leg([f"{k}={v}" for k, v in raw.get("foot_frame", {}).items()],
                                "foot_frame"),
            foot_radii=foot_radii([f"{k}={float(v)!r}"
                                   for k, v in raw.get("foot_radius", {}).items()]),
            recipe=path,
        )
    except OptionError as e:
        raise UrdfError(path, "", str(e)) from None
