"""The robot model file (TOML, ``format_version = 1``): loading and strict validation.

This mirrors the Rust parser in ``src/model/file.rs`` rule for rule, so that the code generator
and the runtime accept exactly the same files and report errors the same way: every error names
the dotted path of the offending field, e.g. ``legs.LF.thigh.mass``, and its ``str`` is
``"<path>: field `<field>`: <message>"``.

Two layers, as in Rust:

* the *syntax* layer (serde in Rust): unknown keys, missing keys, wrong types, wrong array
  lengths. Keys are checked in document order, missing keys after a table's own keys, in
  declaration order. The legs are kept as raw tables at first: their names are checked (unknown
  legs, then missing ones) before each leg's contents, leg by leg in the order LF, RF, LH, RH,
  each just before that leg's validation;
* the *validation* layer: finite numbers, positive quantities, physical inertias, unit axes,
  limits, exactly the legs LF, RF, LH, RH.

Differences from Rust that cannot be helped: TOML parse errors carry tomllib's wording and no
``(line N)`` suffix is added to syntax errors. One deliberate difference: an array with *more*
elements than expected (e.g. a 4-vector for a 3-vector) is rejected here; the Rust toml
deserializer of ``[f64; 3]`` ignores trailing elements.
"""

from __future__ import annotations

import hashlib
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

FORMAT_VERSION = 1

#: Leg names in coordinate order (SPEC section 1).
LEG_NAMES = ("LF", "RF", "LH", "RH")
LEG_DOCS = ("left front", "right front", "left hind", "right hind")
#: Joint names per leg, from the body outwards.
JOINT_NAMES = ("HAA", "HFE", "KFE")
JOINT_DOCS = (
    "hip abduction/adduction, about the body x axis",
    "hip flexion/extension",
    "knee flexion/extension",
)
#: Links moved by the joints HAA, HFE, KFE.
LINK_NAMES = ("hip", "thigh", "shank")
JOINTS_PER_LEG = 3


class ModelError(Exception):
    """A model file was rejected. ``field`` is the dotted path of the offending field."""

    def __init__(self, path: str | Path, field: str, message: str, *, io: bool = False):
        self.path = str(path)
        self.field = field
        self.message = message
        text = f"{self.path}: {message}" if io else f"{self.path}: field `{field}`: {message}"
        super().__init__(text)


# ------------------------------------------------------------------------------------------ data


@dataclass(frozen=True)
class Inertial:
    """Mass properties of one rigid body in its own frame."""

    mass: float
    com: tuple[float, float, float]
    #: rotational inertia about the centre of mass, in the link frame (rows)
    inertia: tuple[tuple[float, float, float], ...]


@dataclass(frozen=True)
class Body:
    inertial: Inertial
    size: tuple[float, float, float]


@dataclass(frozen=True)
class LegModel:
    name: str
    #: origin of each joint frame in its parent frame (HAA: in the body frame)
    origins: tuple[tuple[float, float, float], ...]
    #: unit rotation axis of each joint, in its own frame
    axes: tuple[tuple[float, float, float], ...]
    #: foot point in the KFE frame
    foot: tuple[float, float, float]
    #: links moved by HAA, HFE, KFE (hip, thigh, shank)
    links: tuple[Inertial, Inertial, Inertial]
    position_limits: tuple[tuple[float, float], ...]
    torque_limits: tuple[float, float, float]


@dataclass(frozen=True)
class Nominal:
    base_height: float
    kfe_sign: float


@dataclass(frozen=True)
class Model:
    name: str
    gravity: float
    friction_coefficient: float
    body: Body
    #: legs in the order LF, RF, LH, RH
    legs: tuple[LegModel, LegModel, LegModel, LegModel]
    nominal: Nominal
    path: str
    sha256: str

    @property
    def total_mass(self) -> float:
        return self.body.inertial.mass + sum(l.mass for leg in self.legs for l in leg.links)


# ---------------------------------------------------------------------------------- formatting


def _fmt(x: float) -> str:
    """Rust's ``Display`` for f64: shortest round-trip digits, never an exponent."""
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return np.format_float_positional(x, trim="-")


def _fmt_exp(x: float) -> str:
    """Rust's ``LowerExp`` for f64 (``{:e}``), e.g. ``-1.5e-3``, ``0e0``."""
    if not math.isfinite(x):
        return _fmt(x)
    mantissa, exponent = np.format_float_scientific(x, trim="-", exp_digits=1).split("e")
    return f"{mantissa}e{int(exponent)}"


# ------------------------------------------------------------------------------- syntax layer

# Schema: a table is a dict of key -> schema (declaration order = Rust struct order);
# leaves: "f64", "u32", "str"; ("array", n, item); ("map", item) for BTreeMap<String, _>.
_VEC3 = ("array", 3, "f64")
_MAT3 = ("array", 3, _VEC3)
_INERTIAL = {"mass": "f64", "com": _VEC3, "inertia": _MAT3}
_LEG = {
    "origins": ("array", JOINTS_PER_LEG, _VEC3),
    "axes": ("array", JOINTS_PER_LEG, _VEC3),
    "foot": _VEC3,
    "position_limits": ("array", JOINTS_PER_LEG, ("array", 2, "f64")),
    "torque_limits": ("array", JOINTS_PER_LEG, "f64"),
    "hip": _INERTIAL,
    "thigh": _INERTIAL,
    "shank": _INERTIAL,
}
_SCHEMA = {
    "format_version": "u32",
    "name": "str",
    "gravity": "f64",
    "contact": {"friction_coefficient": "f64"},
    "nominal": {"base_height": "f64", "kfe_sign": "f64"},
    "body": {"mass": "f64", "size": _VEC3, "com": _VEC3, "inertia": _MAT3},
    # Kept as raw tables (as in Rust) so that leg names are checked before their contents.
    "legs": ("map", "any"),
}


def _describe(value) -> str:
    """serde's description of an unexpected value."""
    if isinstance(value, bool):
        return f"boolean `{str(value).lower()}`"
    if isinstance(value, int):
        return f"integer `{value}`"
    if isinstance(value, float):
        return f"floating point `{value!r}`"
    if isinstance(value, str):
        return f'string "{value}"'
    if isinstance(value, list):
        return "sequence"
    if isinstance(value, dict):
        return "map"
    return "value"


def _expecting(schema) -> str:
    if schema == "f64":
        return "f64"
    if schema == "u32":
        return "u32"
    if schema == "str":
        return "a string"
    if isinstance(schema, dict):
        return "struct"
    if schema[0] == "array":
        return f"an array of length {schema[1]}"
    return "a map"


def _join(parent: str, key: str) -> str:
    return f"{parent}.{key}" if parent else key


class _Syntax:
    def __init__(self, path: str):
        self.path = path

    def fail(self, field: str, message: str) -> ModelError:
        return ModelError(self.path, field, message)

    def check(self, value, schema, field: str):
        """Check ``value`` against ``schema``; return it with integers converted to floats."""
        if isinstance(schema, dict):
            if not isinstance(value, dict):
                raise self.fail(field, f"invalid type: {_describe(value)}, expected struct")
            out = {}
            for key, item in value.items():
                if key not in schema:
                    names = [f"`{k}`" for k in schema]
                    expected = (
                        f"expected {names[0]}"
                        if len(names) == 1
                        else f"expected one of {', '.join(names)}"
                    )
                    raise self.fail(_join(field, key), f"unknown field `{key}`, {expected}")
                out[key] = self.check(item, schema[key], _join(field, key))
            for key in schema:
                if key not in value:
                    raise self.fail(field, f"missing field `{key}`")
            return out
        if schema == "f64":
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise self.fail(field, f"invalid type: {_describe(value)}, expected f64")
            return float(value)
        if schema == "u32":
            if isinstance(value, bool) or not isinstance(value, int):
                raise self.fail(field, f"invalid type: {_describe(value)}, expected u32")
            if not 0 <= value <= 0xFFFF_FFFF:
                raise self.fail(field, f"invalid value: integer `{value}`, expected u32")
            return value
        if schema == "any":
            return value
        if schema == "str":
            if not isinstance(value, str):
                raise self.fail(field, f"invalid type: {_describe(value)}, expected a string")
            return value
        if schema[0] == "array":
            _, n, item = schema
            if not isinstance(value, list):
                raise self.fail(field, f"invalid type: {_describe(value)}, expected {_expecting(schema)}")
            if len(value) != n:
                raise self.fail(field, f"invalid length {len(value)}, expected {_expecting(schema)}")
            return tuple(self.check(x, item, f"{field}[{i}]") for i, x in enumerate(value))
        if schema[0] == "map":
            if not isinstance(value, dict):
                raise self.fail(field, f"invalid type: {_describe(value)}, expected a map")
            return {k: self.check(v, schema[1], _join(field, k)) for k, v in value.items()}
        raise AssertionError(schema)


# --------------------------------------------------------------------------- validation layer


class _Validator:
    def __init__(self, path: str):
        self.path = path

    def fail(self, field: str, message: str) -> ModelError:
        return ModelError(self.path, field, message)

    def finite(self, field: str, values) -> None:
        for x in values:
            if not math.isfinite(x):
                raise self.fail(field, f"{_fmt(x)} is not a finite number")

    def positive(self, field: str, x: float) -> float:
        self.finite(field, [x])
        if not x > 0.0:
            raise self.fail(field, f"must be positive, got {_fmt(x)}")
        return x

    def vector(self, field: str, v) -> tuple[float, float, float]:
        self.finite(field, v)
        return tuple(v)

    def inertia(self, field: str, rows, massless: bool):
        flat = [x for row in rows for x in row]
        self.finite(field, flat)
        m = np.array(rows, dtype=float)
        scale = max(np.abs(m).max(), np.finfo(float).tiny)
        if np.abs(m - m.T).max() > 1e-12 * scale:
            raise self.fail(field, "inertia matrix is not symmetric")
        if massless:
            if np.abs(m).max() != 0.0:
                raise self.fail(field, "a massless link must have zero inertia")
            return tuple(tuple(r) for r in rows)
        # nalgebra's symmetric_eigenvalues reads the lower triangle; m is symmetric to 1e-12.
        e = np.linalg.eigvalsh(m, UPLO="L")
        min_eig = float(e.min())
        if min_eig <= 0.0:
            raise self.fail(
                field,
                f"inertia matrix is not positive definite (smallest eigenvalue {_fmt_exp(min_eig)})",
            )
        a, b, c = (float(x) for x in e)
        tol = 1e-9 * (a + b + c)
        if a > b + c + tol or b > a + c + tol or c > a + b + tol:
            raise self.fail(
                field,
                "principal moments violate the triangle inequality (no rigid body has this inertia)",
            )
        return tuple(tuple(r) for r in rows)

    def inertial(self, field: str, raw: dict) -> Inertial:
        mass_field = f"{field}.mass"
        mass = raw["mass"]
        self.finite(mass_field, [mass])
        if mass < 0.0:
            raise self.fail(mass_field, f"must not be negative, got {_fmt(mass)}")
        return Inertial(
            mass=mass,
            com=self.vector(f"{field}.com", raw["com"]),
            inertia=self.inertia(f"{field}.inertia", raw["inertia"], mass == 0.0),
        )

    def leg(self, name: str, raw: dict) -> LegModel:
        def f(key: str) -> str:
            return f"legs.{name}.{key}"

        origins, axes = [], []
        for j in range(JOINTS_PER_LEG):
            origins.append(self.vector(f("origins"), raw["origins"][j]))
            axis = self.vector(f("axes"), raw["axes"][j])
            norm = math.sqrt(sum(x * x for x in axis))
            if abs(norm - 1.0) > 1e-9:
                raise self.fail(f("axes"), f"axis {j} must be a unit vector, its norm is {_fmt(norm)}")
            axes.append(axis)
        for j, (lo, hi) in enumerate(raw["position_limits"]):
            self.finite(f("position_limits"), [lo, hi])
            if lo >= hi:
                raise self.fail(
                    f("position_limits"),
                    f"joint {j}: lower limit {_fmt(lo)} is not below upper limit {_fmt(hi)}",
                )
        for t in raw["torque_limits"]:
            self.positive(f("torque_limits"), t)
        return LegModel(
            name=name,
            origins=tuple(origins),
            axes=tuple(axes),
            foot=self.vector(f("foot"), raw["foot"]),
            links=tuple(self.inertial(f(link), raw[link]) for link in LINK_NAMES),
            position_limits=tuple(tuple(lim) for lim in raw["position_limits"]),
            torque_limits=tuple(raw["torque_limits"]),
        )

    def model(self, raw: dict, sha256: str, syntax: "_Syntax") -> Model:
        if raw["format_version"] != FORMAT_VERSION:
            raise self.fail(
                "format_version",
                f"this runtime reads format {FORMAT_VERSION}, the file has {raw['format_version']}",
            )
        if not raw["name"].strip():
            raise self.fail("name", "must not be empty")
        gravity = self.positive("gravity", raw["gravity"])
        mu = self.positive("contact.friction_coefficient", raw["contact"]["friction_coefficient"])
        base_height = self.positive("nominal.base_height", raw["nominal"]["base_height"])
        kfe_sign = raw["nominal"]["kfe_sign"]
        if kfe_sign not in (1.0, -1.0):
            raise self.fail("nominal.kfe_sign", "must be 1 or -1")
        rb = raw["body"]
        body_mass = self.positive("body.mass", rb["mass"])
        for s in rb["size"]:
            self.positive("body.size", s)
        body = Body(
            inertial=Inertial(
                mass=body_mass,
                com=self.vector("body.com", rb["com"]),
                inertia=self.inertia("body.inertia", rb["inertia"], False),
            ),
            size=tuple(rb["size"]),
        )
        expected = ", ".join(LEG_NAMES)
        # Rust keeps the legs in a BTreeMap: the first unknown leg in sorted order is reported.
        for key in sorted(raw["legs"]):
            if key not in LEG_NAMES:
                raise self.fail(f"legs.{key}", f"unknown leg (a model has exactly the legs {expected})")
        legs = []
        for name in LEG_NAMES:
            if name not in raw["legs"]:
                raise self.fail(f"legs.{name}", f"missing (a model has exactly the legs {expected})")
            table = syntax.check(raw["legs"][name], _LEG, f"legs.{name}")
            legs.append(self.leg(name, table))
        return Model(
            name=raw["name"],
            gravity=gravity,
            friction_coefficient=mu,
            body=body,
            legs=tuple(legs),
            nominal=Nominal(base_height=base_height, kfe_sign=kfe_sign),
            path=self.path,
            sha256=sha256,
        )


# ----------------------------------------------------------------------------------------- API


def parse_model(data: bytes, path: str | Path) -> Model:
    """Parse and validate the bytes of a model file; ``path`` is used in messages only."""
    path = str(path)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ModelError(path, "", f"invalid UTF-8: {e}") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ModelError(path, "", str(e)) from None
    syntax = _Syntax(path)
    raw = syntax.check(doc, _SCHEMA, "")
    return _Validator(path).model(raw, hashlib.sha256(data).hexdigest(), syntax)


def load_model(path: str | Path) -> Model:
    """Read, parse and validate a model file."""
    try:
        data = Path(path).read_bytes()
    except OSError as e:
        raise ModelError(path, "", f"cannot read model file: {e}", io=True) from None
    return parse_model(data, path)
