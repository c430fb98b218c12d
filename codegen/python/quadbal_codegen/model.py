"""The robot model, as the Rust validator hands it over: a reader of the validated model JSON.

The model file (TOML) is read and validated in one place only, the Rust crate ``quadbal-model``
(``model/src/file.rs``); ``quadbal-codegen model-json --model MODEL.toml --out MODEL.json``
writes the validated model in the format ``"quadbal-model"`` version 2, whose layout is
documented in ``model/src/json.rs``. This module trusts that file: it checks the format name and
version and nothing else, so there is no second set of rules that could accept a different file.

Numbers in the JSON are shortest round-trip decimals, so the derivation sees the very floats the
Rust validator parsed.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

#: The ``format`` and ``version`` of the model JSON this reader understands.
JSON_FORMAT = "quadbal-model"
JSON_VERSION = 2

#: Leg names in coordinate order (docs/method.md section 1).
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


class ModelJsonError(Exception):
    """The model JSON could not be read, or is not ``quadbal-model`` version 2."""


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
    #: centre of the foot's contact sphere in the KFE frame (the point the kinematics give)
    foot: tuple[float, float, float]
    #: the sphere's radius (0 for a point foot): the contact is this far below ``foot``
    foot_radius: float
    #: links moved by HAA, HFE, KFE (hip, thigh, shank)
    links: tuple[Inertial, Inertial, Inertial]
    position_limits: tuple[tuple[float, float], ...]
    velocity_limits: tuple[float, float, float]
    torque_limits: tuple[float, float, float]
    #: the standing pose's angles as the file gives them (``Nominal.joint_angles`` is solved)
    nominal_angles: tuple[float, float, float]


@dataclass(frozen=True)
class Nominal:
    base_height: float
    #: the nominal stance's joint angles (HAA, HFE, KFE) per leg, solved by the Rust validator
    joint_angles: tuple[tuple[float, float, float], ...]


@dataclass(frozen=True)
class Model:
    name: str
    gravity: float
    friction_coefficient: float
    body: Body
    #: legs in the order LF, RF, LH, RH
    legs: tuple[LegModel, LegModel, LegModel, LegModel]
    nominal: Nominal
    #: the model file's path as it was given to the validator (recorded in the IR)
    path: str
    #: SHA-256 of the model file's bytes, lowercase hex
    sha256: str

    @property
    def total_mass(self) -> float:
        return self.body.inertial.mass + sum(l.mass for leg in self.legs for l in leg.links)


# --------------------------------------------------------------------------------------- reader


def _vec(v) -> tuple[float, ...]:
    return tuple(float(x) for x in v)


def _rows(m) -> tuple[tuple[float, ...], ...]:
    return tuple(_vec(r) for r in m)


def _inertial(d: dict) -> Inertial:
    return Inertial(mass=float(d["mass"]), com=_vec(d["com"]), inertia=_rows(d["inertia"]))


def _leg(d: dict) -> LegModel:
    return LegModel(
        name=d["name"],
        origins=_rows(d["origins"]),
        axes=_rows(d["axes"]),
        foot=_vec(d["foot"]),
        foot_radius=float(d["foot_radius"]),
        links=tuple(_inertial(link) for link in d["links"]),
        position_limits=_rows(d["position_limits"]),
        velocity_limits=_vec(d["velocity_limits"]),
        torque_limits=_vec(d["torque_limits"]),
        nominal_angles=_vec(d["nominal_angles"]),
    )


def parse_model_json(text: str, origin: str | Path = "<model JSON>") -> Model:
    """The model in ``text``, a ``quadbal-model`` JSON document; ``origin`` names it in errors."""
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise ModelJsonError(f"{origin}: not JSON: {e}") from None
    found = (doc.get("format"), doc.get("version")) if isinstance(doc, dict) else (None, None)
    if found != (JSON_FORMAT, JSON_VERSION):
        raise ModelJsonError(
            f"{origin}: this reader takes format `{JSON_FORMAT}` version {JSON_VERSION}, the file "
            f"has format `{found[0]}` version {found[1]} (write it with "
            "`quadbal-codegen model-json --model MODEL.toml --out MODEL.json`)"
        )
    try:
        b = doc["body"]
        n = doc["nominal"]
        return Model(
            name=doc["name"],
            gravity=float(doc["gravity"]),
            friction_coefficient=float(doc["friction_coefficient"]),
            body=Body(inertial=_inertial(b), size=_vec(b["size"])),
            legs=tuple(_leg(leg) for leg in doc["legs"]),
            nominal=Nominal(
                base_height=float(n["base_height"]),
                joint_angles=_rows(n["joint_angles"]),
            ),
            path=doc["source"]["path"],
            sha256=doc["source"]["sha256"],
        )
    except (KeyError, TypeError, ValueError) as e:
        # Not a rule on the model: the writer (model/src/json.rs) never leaves a key out.
        raise ModelJsonError(f"{origin}: malformed `{JSON_FORMAT}` JSON: {e!r}") from None


def load_model_json(path: str | Path) -> Model:
    """Read the model JSON that ``quadbal-codegen model-json`` wrote."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise ModelJsonError(f"{path}: cannot read the model JSON: {e}") from None
    return parse_model_json(text, path)
