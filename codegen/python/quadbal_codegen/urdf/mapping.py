"""URDF joint names -> quadbal's legs and joints, by name (never by file order), and the check
that the 12 joints form four legs of three joints each on one base."""

from __future__ import annotations

from dataclasses import dataclass

from .parse import Joint, Urdf, UrdfError
from .tree import fixed_ancestors, fixed_top

LEGS = ("LF", "RF", "LH", "RH")
KINDS = ("HAA", "HFE", "KFE")

#: First ``_``-separated token of a joint name -> leg: ANYmal/HyQ (LF, lf), Solo (FL, HL),
#: Unitree (FL, RR).
LEG_TOKENS = {"lf": "LF", "fl": "LF", "rf": "RF", "fr": "RF",
              "lh": "LH", "hl": "LH", "rl": "LH", "rh": "RH", "hr": "RH", "rr": "RH"}
#: Any later token -> joint: ANYmal/Solo/HyQ (HAA, haa), Unitree (hip, thigh, calf).
KIND_TOKENS = {"haa": "HAA", "hip": "HAA", "hfe": "HFE", "thigh": "HFE",
               "kfe": "KFE", "calf": "KFE", "knee": "KFE"}

#: Where each leg's hip is in the body frame: (sign of x, sign of y).
QUADRANTS = {"LF": (1, 1), "RF": (1, -1), "LH": (-1, 1), "RH": (-1, -1)}
QUADRANT_DOCS = {"LF": "front left (x > 0, y > 0)", "RF": "front right (x > 0, y < 0)",
                 "LH": "hind left (x < 0, y > 0)", "RH": "hind right (x < 0, y < 0)"}


@dataclass(frozen=True)
class Legs:
    """The 12 joints: ``joints[leg][k]`` for k = HAA, HFE, KFE, and the body-frame link."""

    joints: dict[str, tuple[Joint, Joint, Joint]]
    base: str


def classify(name: str) -> tuple[str, str] | None:
    """(leg, joint kind) from a joint name: ``LF_HAA``, ``FL_hip_joint``, ``lf_kfe_joint``..."""
    tokens = name.lower().split("_")
    leg = LEG_TOKENS.get(tokens[0])
    kind = next((KIND_TOKENS[t] for t in tokens[1:] if t in KIND_TOKENS), None)
    return (leg, kind) if leg and kind else None


def map_joints(urdf: Urdf, explicit: dict[str, str]) -> Legs:
    """The 12 leg joints of ``urdf``: by ``explicit`` (``"LF.HAA" -> joint name``, all 12) if
    given, else by name; every non-fixed joint must be one of them."""
    by_name = {name: tuple(key.split(".")) for key, name in explicit.items()}
    for key, name in explicit.items():
        if name not in urdf.joints:
            raise UrdfError(urdf.path, f'joint "{name}"', f"named by --joint {key}={name}, "
                                                          "but the file has no such joint")
    found: dict[tuple[str, str], Joint] = {}
    for joint in urdf.joints.values():
        if joint.type == "fixed":
            continue
        _check_type(urdf, joint)
        slot = by_name.get(joint.name) if explicit else classify(joint.name)
        if slot is None:
            hint = ("it is not in the --joint mapping" if explicit else
                    "cannot tell its leg (LF/FL, RF/FR, LH/HL/RL, RH/HR/RR) and joint "
                    "(HAA/hip, HFE/thigh, KFE/calf/knee) from its name")
            raise UrdfError(urdf.path, f'joint "{joint.name}"',
                            f"{hint}; map all 12 joints with --joint LEG.KIND=NAME")
        if slot in found:
            raise UrdfError(urdf.path, f'joint "{joint.name}"',
                            f'is {slot[0]} {slot[1]} again (so is joint "{found[slot].name}")')
        found[slot] = joint
    for leg in LEGS:
        have = [k for k in KINDS if (leg, k) in found]
        if not have:
            raise UrdfError(urdf.path, f"leg {leg}", "has no joints")
        if len(have) != len(KINDS):
            missing = ", ".join(k for k in KINDS if k not in have)
            raise UrdfError(urdf.path, f"leg {leg}",
                            f"has {len(have)} joints ({', '.join(have)}), not 3: no {missing}")
    joints = {leg: tuple(found[(leg, k)] for k in KINDS) for leg in LEGS}
    base = _check_chains(urdf, joints)
    return Legs(joints, base)


def _check_type(urdf: Urdf, joint: Joint) -> None:
    where = f'joint "{joint.name}"'
    if joint.type == "continuous":
        raise UrdfError(urdf.path, where, "continuous joint where a revolute one is needed "
                                          "(quadbal joints have position limits)")
    if joint.type != "revolute":
        raise UrdfError(urdf.path, where, f"{joint.type} joint: quadbal legs have revolute "
                                          "joints only")


def _check_chains(urdf: Urdf, joints) -> str:
    """Each HFE hangs from its HAA's link and each KFE from its HFE's (through fixed joints
    only), and all HAAs from one rigid base; the base link: the nearest common ancestor of the
    HAAs' parent links within that rigid body."""
    for leg, chain in joints.items():
        for upper, lower in zip(chain, chain[1:]):
            if fixed_top(urdf, lower.parent) != upper.child:
                raise UrdfError(urdf.path, f'joint "{lower.name}"',
                                f'its parent link "{lower.parent}" is not moved by '
                                f'"{upper.name}" (through fixed joints only), as leg {leg} needs')
    haas = [joints[leg][0] for leg in LEGS]
    tops = {fixed_top(urdf, j.parent) for j in haas}
    if len(tops) != 1:
        raise UrdfError(urdf.path, "", "the HAA joints do not all hang from one rigid base: "
                        + ", ".join(f'"{j.name}" from "{j.parent}"' for j in haas))
    chains = [fixed_ancestors(urdf, j.parent) for j in haas]
    return next(link for link in chains[0] if all(link in c for c in chains[1:]))
