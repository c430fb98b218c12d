"""The URDF importer (quadbal_codegen.urdf): synthetic URDFs with known answers, the error of
each kind of bad URDF, determinism, and the four shipped robots against Pinocchio loading their
original URDFs (feet, mass, centre of mass, kinetic energy at random states)."""

import math
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from conftest import pinocchio_on_urdf
from quadbal_codegen.__main__ import main
from quadbal_codegen.urdf import import_model, load_recipe
from quadbal_codegen.urdf.options import Options, Source, erd_share
from quadbal_codegen.urdf import transform


def rpy_matrix(roll, pitch, yaw) -> np.ndarray:
    return np.array(transform.rpy_matrix(roll, pitch, yaw))


def axis_angle_matrix(axis, angle) -> np.ndarray:
    return np.array(transform.axis_angle_matrix(tuple(axis), angle))

ROOT = Path(__file__).resolve().parents[3]
ROBOTS = ("solo12", "go1", "anymal_c", "hyq")
LEGS = ("LF", "RF", "LH", "RH")
KINDS = ("HAA", "HFE", "KFE")
TOL = 1e-9

# ------------------------------------------------------------------- a synthetic quadruped

HIPS = {"LF": (0.3, 0.15), "RF": (0.3, -0.15), "LH": (-0.3, 0.15), "RH": (-0.3, -0.15)}
STYLES = {
    "anymal": lambda leg, kind: f"{leg}_{kind}",
    "solo": lambda leg, kind: {"LF": "FL", "RF": "FR", "LH": "HL", "RH": "HR"}[leg] + f"_{kind}",
    "unitree": lambda leg, kind: ({"LF": "FL", "RF": "FR", "LH": "RL", "RH": "RR"}[leg] + "_"
                                  + {"HAA": "hip", "HFE": "thigh", "KFE": "calf"}[kind] + "_joint"),
    "hyq": lambda leg, kind: f"{leg.lower()}_{kind.lower()}_joint",
}
#: Unitree's file order (FR FL RR RL): the mapping must not depend on it.
UNITREE_ORDER = ("RF", "LF", "RH", "LH")

#: Folded (body-parallel) leg: joint offsets, axes, link (mass, com, inertia diagonal).
OFFSETS = [None, (0.0, 0.05, 0.0), (0.0, 0.0, -0.2)]
AXES = [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 1.0, 0.0)]
LINKS = [(0.5, (0.01, 0.0, 0.0), (1e-3, 8e-4, 9e-4)),
         (1.0, (0.0, 0.01, -0.1), (2e-3, 2e-3, 1e-4)),
         (0.2, (0.0, 0.0, -0.1), (8e-4, 8e-4, 2e-5))]
FOOT = (0.1, (0.0, 0.0, -0.2), 0.02)   # mass, position in the shank, sphere radius
#: Written rotations of each joint (HyQ-like): pi/2 turns, every axis along z as written.
HYQ_RPY = [(0.0, math.pi / 2, 0.0), (-math.pi / 2, 0.0, 0.0), (0.0, 0.0, 0.0)]


def xyz(v):
    return " ".join(repr(float(x)) for x in v)


INERTIA_ATTRS = (("ixx", (0, 0)), ("ixy", (0, 1)), ("ixz", (0, 2)), ("iyy", (1, 1)),
                 ("iyz", (1, 2)), ("izz", (2, 2)))


def inertial(mass, com, inertia, rpy=(0.0, 0.0, 0.0)):
    i = np.asarray(inertia, dtype=float)
    return (f'<inertial><origin xyz="{xyz(com)}" rpy="{xyz(rpy)}"/><mass value="{mass!r}"/>'
            '<inertia ' + " ".join(f'{a}="{float(i[r, c])!r}"' for a, (r, c) in INERTIA_ATTRS)
            + "/></inertial>")


def joint(name, kind, parent, child, origin=(0, 0, 0), rpy=(0, 0, 0), axis=(1, 0, 0),
          limit=(-1.5, 1.5)):
    lim = (f'<limit lower="{limit[0]!r}" upper="{limit[1]!r}" effort="40.0" velocity="10.0"/>'
           if kind != "fixed" else "")
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz(origin)}" rpy="{xyz(rpy)}"/><axis xyz="{xyz(axis)}"/>{lim}</joint>')


def leg_xml(leg, style="anymal", rotated=False, minus_x=False, types=("revolute",) * 3,
            overrides=None):
    """One leg; ``rotated`` writes it as HyQ does (joint rotations, z axes), which folds back to
    the same model; ``overrides`` replaces pieces by key (``"KFE.axis"``, ``"shank"``, ...)."""
    o = overrides or {}
    names = [o.get(f"{k}.name", STYLES[style](leg, k)) for k in KINDS]
    links = [f"{leg}_hip", f"{leg}_thigh", f"{leg}_shank"]
    sy = 1.0 if HIPS[leg][1] > 0 else -1.0
    parts, parent, r_parent = [], "base", np.eye(3)
    for k, kind in enumerate(KINDS):
        offset = np.array((*HIPS[leg], 0.0) if k == 0 else OFFSETS[k])
        offset = offset * ([1, sy, 1] if k == 1 else 1)
        rpy = HYQ_RPY[k] if rotated else (0.0, 0.0, 0.0)
        r = r_parent @ rpy_matrix(*rpy)
        axis = np.array(AXES[k]) * (-1.0 if minus_x and k == 0 else 1.0)
        mass, com, diag = LINKS[k]
        com = np.array(com) * [1, sy, 1]
        parts.append(joint(names[k], types[k], parent, links[k], r_parent.T @ offset, rpy,
                           o.get(f"{kind}.axis", r.T @ axis), o.get(f"{kind}.limit", (-1.5, 1.5))))
        body = o.get(links[k].split("_")[1], inertial(o.get(f"{kind}.mass", mass), r.T @ com,
                                                      r.T @ np.diag(diag) @ r))
        parts.append(f'<link name="{links[k]}">{body}</link>')
        parent, r_parent = links[k], r
    m, p, radius = FOOT
    parts.append(joint(f"{leg}_foot_fixed", "fixed", links[2], f"{leg}_foot", r_parent.T @ p))
    foot = o.get("foot", inertial(m, (0, 0, 0), np.eye(3) * 1e-6))
    parts.append(f'<link name="{leg}_foot">{foot}<collision><geometry>'
                 f'<sphere radius="{radius!r}"/></geometry></collision></link>')
    return "\n".join(parts)


def robot_xml(legs="", extra="", root=""):
    body = inertial(10.0, (0.01, 0.0, 0.02), np.diag((0.1, 0.3, 0.35)))
    return (f'<?xml version="1.0"?>\n<robot name="test">{root}\n<link name="base">{body}'
            f'<collision><geometry><box size="0.7 0.3 0.1"/></geometry></collision></link>\n'
            f"{legs}\n{extra}\n</robot>\n")


def quadruped(order=LEGS, **kw):
    return robot_xml("\n".join(leg_xml(leg, **kw) for leg in order))


NOMINAL = ["--nominal", "LF=0,0.7,-1.4", "--nominal", "RF=0,0.7,-1.4",
           "--nominal", "LH=0,0.7,-1.4", "--nominal", "RH=0,0.7,-1.4"]


def run(tmp_path, text, *args, name="robot.urdf"):
    """Imports ``text`` (written to ``name``) through the command line; (status, out path)."""
    urdf = tmp_path / name
    urdf.write_text(text)
    out = tmp_path / "out.toml"
    status = main(["import-urdf", "--urdf", str(urdf), "--name", "test", *NOMINAL, *args,
                   "--out", str(out)])
    return status, out


def imported(tmp_path, text, *args):
    status, out = run(tmp_path, text, *args)
    assert status == 0
    return tomllib.loads(out.read_text())


# ----------------------------------------------------------------- synthetic: known answers


def test_plain_quadruped_values(tmp_path):
    m = imported(tmp_path, quadruped())
    assert m["format_version"] == 2 and m["name"] == "test"
    lf = m["legs"]["LF"]
    assert lf["origins"] == [[0.3, 0.15, 0.0], [0.0, 0.05, 0.0], [0.0, 0.0, -0.2]]
    assert lf["axes"] == [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]]
    assert lf["foot"] == [0.0, 0.0, -0.2] and lf["foot_radius"] == 0.02
    assert m["body"]["size"] == [0.7, 0.3, 0.1]
    assert m["body"]["com"] == [0.01, 0.0, 0.02]
    # at 0, 0.7, -1.4 the foot is at z = -(0.2 cos 0.7 + 0.2 cos 0.7): the same on all legs
    assert m["nominal"]["base_height"] == pytest.approx(0.4 * math.cos(0.7) + 0.02, abs=1e-15)


def test_merged_shank_by_hand(tmp_path):
    """Shank 0.2 kg (com z -0.1) + foot 0.1 kg (z -0.2, inertia 1e-6 I): the parallel-axis
    theorem about the merged centre of mass."""
    s = imported(tmp_path, quadruped())["legs"]["RH"]["shank"]
    z = (0.2 * -0.1 + 0.1 * -0.2) / 0.3
    d_s, d_f = -0.1 - z, -0.2 - z
    ixx = 8e-4 + 1e-6 + 0.2 * d_s**2 + 0.1 * d_f**2
    assert s["mass"] == pytest.approx(0.3, abs=1e-15)
    assert s["com"] == pytest.approx([0.0, 0.0, z], abs=1e-15)
    assert np.allclose(s["inertia"], np.diag([ixx, ixx, 2e-5 + 1e-6]), atol=1e-15, rtol=0)


def test_fixed_chain_with_rotation_by_hand(tmp_path):
    """A fixed chain thigh -> knee cover (yawed 90 degrees) -> cover cap: merged into the thigh
    with the cover's inertia rotated, up to the fixpoint."""
    extra = (joint("cover_fixed", "fixed", "LF_thigh", "cover", (0, 0, -0.1), (0, 0, math.pi / 2))
             + '<link name="cover">' + inertial(0.05, (0, 0, 0), np.diag((1e-5, 2e-5, 3e-5)))
             + "</link>" + joint("cap_fixed", "fixed", "cover", "cap", (0.1, 0, 0))
             + '<link name="cap">' + inertial(0.05, (0, 0, 0), np.zeros((3, 3))) + "</link>")
    legs = "\n".join(leg_xml(leg) for leg in LEGS)
    t = imported(tmp_path, robot_xml(legs, extra))["legs"]["LF"]["thigh"]
    # cover at (0, 0, -0.1) with diag(2, 1, 3)e-5 after the yaw; cap at (0, 0.1, -0.1)
    parts = [(1.0, np.array([0.0, 0.01, -0.1]), np.diag((2e-3, 2e-3, 1e-4))),
             (0.05, np.array([0.0, 0.0, -0.1]), np.diag((2e-5, 1e-5, 3e-5))),
             (0.05, np.array([0.0, 0.1, -0.1]), np.zeros((3, 3)))]
    mass = sum(p[0] for p in parts)
    com = sum(p[0] * p[1] for p in parts) / mass
    inertia = sum(i + m * ((c - com) @ (c - com) * np.eye(3) - np.outer(c - com, c - com))
                  for m, c, i in parts)
    assert t["mass"] == pytest.approx(1.1, abs=1e-15)
    assert t["com"] == pytest.approx([0.0, (1.0 * 0.01 + 0.05 * 0.1) / 1.1, -0.1], abs=1e-15)
    assert t["com"] == pytest.approx(list(com), abs=1e-15)
    assert np.allclose(t["inertia"], inertia, atol=1e-16, rtol=0)


def test_hyq_like_rotations_fold_to_the_same_model(tmp_path):
    """Joint rotations of pi/2 with every axis along z, as HyQ writes its legs, and the link
    inertias written in the rotated frames: folding gives back the plain model, axes snapped to
    exactly +-x, +-y."""
    plain = imported(tmp_path, quadruped())
    rotated = imported(tmp_path, quadruped(rotated=True))
    for leg in LEGS:
        a, b = plain["legs"][leg], rotated["legs"][leg]
        assert b["axes"] == a["axes"]
        for key in ("origins", "foot"):
            assert np.allclose(b[key], a[key], atol=1e-15, rtol=0)
        for link in ("hip", "thigh", "shank"):
            assert np.allclose(b[link]["com"], a[link]["com"], atol=1e-15, rtol=0)
            assert np.allclose(b[link]["inertia"], a[link]["inertia"], atol=1e-17, rtol=0)


def test_minus_x_axis_kept(tmp_path):
    m = imported(tmp_path, quadruped(minus_x=True))
    assert m["legs"]["RH"]["axes"][0] == [-1.0, 0.0, 0.0]


@pytest.mark.parametrize("style", sorted(STYLES))
def test_name_conventions(tmp_path, style):
    """ANYmal, Solo, Unitree (in its file order FR FL RR RL) and HyQ names map to the same legs."""
    order = UNITREE_ORDER if style == "unitree" else LEGS
    m = imported(tmp_path, quadruped(order=order, style=style))
    for leg in LEGS:
        assert m["legs"][leg]["origins"][0] == [*HIPS[leg], 0.0]
        assert STYLES[style](leg, "HAA") in (tmp_path / "out.toml").read_text()


def test_explicit_mapping(tmp_path):
    names = {(leg, k): f"j{i}" for i, (leg, k) in enumerate((l, k) for l in LEGS for k in KINDS)}
    legs = "\n".join(leg_xml(leg, overrides={f"{k}.name": names[(leg, k)] for k in KINDS})
                     for leg in LEGS)
    args = [a for (leg, k), n in names.items() for a in ("--joint", f"{leg}.{k}={n}")]
    m = imported(tmp_path, robot_xml(legs), *args)
    assert m["legs"]["LH"]["origins"][0] == [-0.3, 0.15, 0.0]


def test_dummy_root(tmp_path):
    """A massless root fixed to the real base, not at the identity: the body frame is the
    base's, and Pinocchio's floating base (on the URDF root) agrees once placed at the body
    pose times that transform."""
    root = ('<link name="dummy"/>'
            + joint("dummy_to_base", "fixed", "dummy", "base", (0.1, 0.0, -0.05), (0, 0, 0.3)))
    text = robot_xml("\n".join(leg_xml(leg) for leg in LEGS), root=root)
    plain = imported(tmp_path, quadruped())
    m = imported(tmp_path, text)
    assert m["legs"] == plain["legs"] and m["body"] == plain["body"]
    doc = (tmp_path / "out.toml").read_text()
    assert 'The body frame is the frame of URDF link "base"' in doc and 'root "dummy"' in doc
    options = Options(name="test", urdf=Source(tmp_path / "robot.urdf", "robot.urdf"),
                      nominal={leg: (0.0, 0.7, -1.4) for leg in LEGS})
    model, _ = import_model(options)
    pm = pinocchio_on_urdf(tmp_path / "robot.urdf")
    data = pm.createData()
    index = [pm.joints[pm.getJointId(j.name)].idx_q for leg in LEGS for j in model.legs[leg].joints]
    rng = np.random.default_rng(3)
    for _ in range(10):
        q = np.concatenate([rng.uniform(-1, 1, 6), rng.uniform(-1.5, 1.5, 12)])
        body = pin.SE3(rpy_matrix(q[5], q[4], q[3]), q[:3])
        world_root = body * pin.SE3(np.array(model.root_in_body.rotation),
                                   np.array(model.root_in_body.translation))
        yaw, pitch, roll = zyx_angles(world_root.rotation)
        qp = np.concatenate([world_root.translation, [yaw, pitch, roll], np.zeros(12)])
        qp[index] = q[6:]
        pin.forwardKinematics(pm, data, qp)
        pin.updateFramePlacements(pm, data)
        _, feet = quadbal_kinematics(m, q, np.zeros(18))
        for leg, foot in zip(LEGS, feet):
            fid = pm.getFrameId(f"{leg}_foot", pin.BODY)
            assert rel(foot, data.oMf[fid].translation) < TOL


def zyx_angles(r):
    """yaw, pitch, roll with r = Rz(yaw) Ry(pitch) Rx(roll)."""
    return math.atan2(r[1, 0], r[0, 0]), -math.asin(r[2, 0]), math.atan2(r[2, 1], r[2, 2])


V2_KEYS = {
    "": {"format_version", "name", "gravity", "source", "contact", "nominal", "body", "legs"},
    "source": {"urdf", "urdf_sha256", "srdf", "srdf_sha256", "importer"},
    "contact": {"friction_coefficient"},
    "nominal": {"base_height"},
    "body": {"mass", "size", "com", "inertia"},
    "leg": {"origins", "axes", "foot", "foot_radius", "position_limits", "velocity_limits",
            "torque_limits", "nominal_angles", "hip", "thigh", "shank"},
    "link": {"mass", "com", "inertia"},
}


@pytest.mark.parametrize("robot", ROBOTS)
def test_format_2_keys(robot):
    """Exactly the keys of format 2 (the Rust validator rejects unknown ones)."""
    m = tomllib.loads((ROOT / "models" / f"{robot}.toml").read_text())
    assert set(m) == V2_KEYS[""] and m["format_version"] == 2
    for table in ("source", "contact", "nominal", "body"):
        assert set(m[table]) == V2_KEYS[table]
    assert list(m["legs"]) == list(LEGS)
    for leg in m["legs"].values():
        assert set(leg) == V2_KEYS["leg"]
        assert all(set(leg[link]) == V2_KEYS["link"] for link in ("hip", "thigh", "shank"))
    assert len(m["source"]["urdf_sha256"]) == 64


def test_foot_frame_option(tmp_path):
    m = imported(tmp_path, quadruped(), *[a for leg in LEGS for a in
                                          ("--foot-frame", f"{leg}={leg}_foot")])
    assert m["legs"]["LF"]["foot"] == [0.0, 0.0, -0.2] and m["legs"]["LF"]["foot_radius"] == 0.0


def test_foot_radius_option(tmp_path, capsys):
    """A point foot is said out loud; --foot-radius makes it a ball about the same centre, and
    the robot stands that much higher."""
    frames = [a for leg in LEGS for a in ("--foot-frame", f"{leg}={leg}_foot")]
    point = imported(tmp_path, quadruped(), *frames)
    assert "warning: point feet (radius 0) on LF, RF, LH, RH" in capsys.readouterr().out
    ball = imported(tmp_path, quadruped(), *frames, "--foot-radius", "0.022",
                    "--foot-radius", "FR=0.03")
    assert "warning" not in capsys.readouterr().out
    assert ball["legs"]["LF"]["foot"] == point["legs"]["LF"]["foot"]
    assert [ball["legs"][leg]["foot_radius"] for leg in LEGS] == [0.022, 0.03, 0.022, 0.022]
    mean = (0.022 * 3 + 0.03) / 4
    assert abs(ball["nominal"]["base_height"] - point["nominal"]["base_height"] - mean) < 1e-15
    assert "--foot-radius LF=0.022 --foot-radius RF=0.03" in ball["source"]["importer"]


def test_urdf_names_in_options(tmp_path):
    """Legs and joints may be named as the URDF names them: FL/RR legs, hip/calf kinds, joint
    names; the model is the one quadbal's own names give."""
    unitree = quadruped(style="unitree")
    ours = imported(tmp_path, unitree, "--torque-limit", "LF.KFE=7", "--position-limit",
                    "LH.HAA=-0.5:0.5", "--velocity-limit", "HFE=3")
    theirs = imported(tmp_path, unitree, "--torque-limit", "FL_calf_joint=7", "--position-limit",
                      "RL.hip=-0.5:0.5", "--velocity-limit", "thigh=3")
    for key in ("legs", "body", "nominal"):
        assert ours[key] == theirs[key]
    assert ours["legs"]["LF"]["torque_limits"][2] == 7.0
    assert ours["legs"]["LH"]["position_limits"][0] == [-0.5, 0.5]
    by_urdf_leg = tmp_path / "fl.toml"
    args = ["import-urdf", "--urdf", str(tmp_path / "robot.urdf"), "--name", "test",
            "--nominal", "FL=0,0.7,-1.4", "--nominal", "FR=0,0.7,-1.4", "--nominal",
            "RL=0,0.7,-1.4", "--nominal", "RR=0,0.7,-1.4", "--out", str(by_urdf_leg)]
    assert main(args) == 0
    assert tomllib.loads(by_urdf_leg.read_text())["legs"] == imported(tmp_path, unitree)["legs"]


def test_every_missing_item_in_one_error(tmp_path, capsys):
    """ANYmal B's placeholder limits on all 12 joints and Laikago's missing standing pose on all
    4 legs each come as one error that lists every one, not one run per item."""
    placeholder = {f"{k}.limit": (-9.42, 9.42) for k in KINDS}
    text = robot_xml("\n".join(leg_xml(leg, overrides=placeholder) for leg in LEGS))
    status, _ = run(tmp_path, text)
    err = capsys.readouterr().err
    assert status == 1 and "12 problems, all of them" in err, err
    for leg in LEGS:
        for k in KINDS:
            assert f'joint "{leg}_{k}" ({leg} {k}): position limits [-9.42, 9.42]' in err
    (tmp_path / "robot.urdf").write_text(quadruped(style="unitree"))
    status = main(["import-urdf", "--urdf", str(tmp_path / "robot.urdf"), "--name", "test",
                   "--nominal", "FL=0,0.7,-1.4", "--position-limit", "no_such_joint=-1:1",
                   "--out", str(tmp_path / "out.toml")])
    err = capsys.readouterr().err
    assert status == 1 and "4 problems, all of them" in err, err
    assert 'option key "no_such_joint": is not a kind' in err
    for leg, urdf_leg in (("RF", "FR"), ("LH", "RL"), ("RH", "RR")):
        assert f"leg {leg} ({urdf_leg}_hip_joint," in err and f"or {urdf_leg}=..." in err
    assert "leg LF" not in err


# ---------------------------------------------------------------------------- bad URDFs


def bad(tmp_path, capsys, text, element, words, *args):
    status, out = run(tmp_path, text, *args)
    err = capsys.readouterr().err
    assert status == 1
    assert "robot.urdf" in err and element in err and words in err, err
    assert not out.exists() and not list(tmp_path.glob(".out.toml*"))


def three_legs():
    return robot_xml("\n".join(leg_xml(leg) for leg in LEGS[:3]))


@pytest.mark.parametrize("case", [
    "two_joints", "missing_leg", "duplicated_leg", "prismatic", "continuous", "unmappable",
    "negative_mass", "not_positive_definite", "axis_along_z", "swapped_legs", "limit_beyond_turn",
])
def test_error(tmp_path, capsys, case):
    legs = {leg: {} for leg in LEGS}
    types = {leg: ("revolute",) * 3 for leg in LEGS}
    element, words, args, extra = "", "", [], ""
    if case == "two_joints":
        types["LF"] = ("revolute", "revolute", "fixed")
        element, words = "leg LF", "has 2 joints (HAA, HFE), not 3: no KFE"
    elif case == "duplicated_leg":
        legs["RF"] = {f"{k}.name": f"FL_{k}" for k in KINDS}
        element, words = 'joint "FL_HAA"', "is LF HAA again"
    elif case == "prismatic":
        types["LF"] = ("revolute", "revolute", "prismatic")
        element, words = 'joint "LF_KFE"', "prismatic joint"
    elif case == "continuous":
        types["LF"] = ("revolute", "revolute", "continuous")
        element, words = 'joint "LF_KFE"', "continuous joint where a revolute one is needed"
    elif case == "unmappable":
        extra = joint("tail_joint", "revolute", "base", "tail") + '<link name="tail"/>'
        element, words = 'joint "tail_joint"', "--joint LEG.KIND=NAME"
    elif case == "negative_mass":
        legs["LF"] = {"HFE.mass": -1.0}
        element, words = 'link "LF_thigh"', "negative mass"
    elif case == "not_positive_definite":
        legs["LF"] = {"shank": inertial(0.2, (0, 0, -0.1), np.zeros((3, 3))),
                      "foot": inertial(0.1, (0, 0, 0), np.zeros((3, 3)))}
        element, words = 'link "LF_shank" (merged with LF_foot)', "not positive definite"
    elif case == "axis_along_z":
        legs["LF"] = {"HFE.axis": (0.0, 0.0, 1.0)}
        element, words = 'joint "LF_HFE"', "is not along x or y"
    elif case == "swapped_legs":
        names = {(leg, k): f"{leg}_{k}" for leg in LEGS for k in KINDS}
        swap = {"LF": "RF", "RF": "LF", "LH": "LH", "RH": "RH"}
        args = [a for (leg, k), n in names.items() for a in ("--joint", f"{swap[leg]}.{k}={n}")]
        element, words = 'joint "RF_HAA"', "mapped to leg LF"
    elif case == "limit_beyond_turn":
        legs["LF"] = {"KFE.limit": (-10.0, 10.0)}
        element, words = 'joint "LF_KFE"', "--position-limit KFE=LOWER:UPPER"
    present = LEGS[:3] if case == "missing_leg" else LEGS
    if case == "missing_leg":
        element, words = "leg RH", "has no joints"
    text = robot_xml("\n".join(leg_xml(leg, types=types[leg], overrides=legs[leg])
                               for leg in present), extra)
    bad(tmp_path, capsys, text, element, words, *args)


def test_error_broken_xml(tmp_path, capsys):
    bad(tmp_path, capsys, quadruped()[:-40], "", "not well-formed XML")


def test_error_file_not_found(tmp_path, capsys):
    out = tmp_path / "out.toml"
    assert main(["import-urdf", "--urdf", str(tmp_path / "robot.urdf"), "--name", "x",
                 "--out", str(out)]) == 1
    assert "robot.urdf: no such file" in capsys.readouterr().err and not out.exists()


def test_error_leaves_an_existing_file_alone(tmp_path, capsys):
    out = tmp_path / "out.toml"
    out.write_text("before")
    bad_text = quadruped(types=("revolute", "revolute", "continuous"))
    (tmp_path / "robot.urdf").write_text(bad_text)
    assert main(["import-urdf", "--urdf", str(tmp_path / "robot.urdf"), "--name", "x",
                 *NOMINAL, "--out", str(out)]) == 1
    assert out.read_text() == "before"


# ------------------------------------------------------------------------------ determinism


def test_import_twice_same_bytes(tmp_path):
    options = load_recipe(str(ROOT / "models" / "import" / "anymal_c.toml"))
    assert import_model(options)[1] == import_model(options)[1]


@pytest.mark.parametrize("robot", ROBOTS)
def test_committed_model_is_fresh(tmp_path, monkeypatch, robot):
    """models/<robot>.toml is what its recipe imports today (as `make import-check` checks)."""
    monkeypatch.chdir(ROOT)
    out = tmp_path / f"{robot}.toml"
    assert main(["import-urdf", "--recipe", f"models/import/{robot}.toml", "--out", str(out)]) == 0
    committed = (ROOT / "models" / f"{robot}.toml").read_bytes()
    assert out.read_bytes() == committed
    assert str(ROOT) not in committed.decode() and str(erd_share()) not in committed.decode()


# -------------------------------------------------------------- the real robots vs Pinocchio


def quadbal_kinematics(m, q, v):
    """World poses and velocities of the 13 bodies of model file ``m`` at (q, v), quadbal's
    convention q = [x, y, z, yaw, pitch, roll, legs...], v = dq/dt: a list of
    (mass props, R, p, omega, pdot) per body, and the 4 foot centres."""
    yaw, pitch, roll = q[3:6]
    rz, ry = rpy_matrix(0, 0, yaw), rpy_matrix(0, pitch, 0)
    rb = rz @ ry @ rpy_matrix(roll, 0, 0)
    wb = (v[3] * np.array([0, 0, 1.0]) + rz @ np.array([0, v[4], 0])
          + rz @ ry @ np.array([v[5], 0, 0]))
    bodies = [(m["body"], rb, np.array(q[:3]), wb, np.array(v[:3]))]
    feet = []
    for l, leg in enumerate(LEGS):
        d = m["legs"][leg]
        r, p, w, pd = rb, np.array(q[:3]), wb, np.array(v[:3])
        for k, link in enumerate(("hip", "thigh", "shank")):
            offset = r @ np.array(d["origins"][k])
            p, pd = p + offset, pd + np.cross(w, offset)
            axis = np.array(d["axes"][k])
            r = r @ axis_angle_matrix(axis, q[6 + 3 * l + k])
            w = w + r @ axis * v[6 + 3 * l + k]
            bodies.append((d[link], r, p, w, pd))
        feet.append(p + r @ np.array(d["foot"]))
    return bodies, feet


def quadbal_energy_and_com(m, q, v):
    bodies, _ = quadbal_kinematics(m, q, v)
    energy, first, total = 0.0, np.zeros(3), 0.0
    for props, r, p, w, pd in bodies:
        c = r @ np.array(props["com"])
        vc = pd + np.cross(w, c)
        inertia = r @ np.array(props["inertia"]) @ r.T
        energy += 0.5 * props["mass"] * vc @ vc + 0.5 * w @ inertia @ w
        first += props["mass"] * (p + c)
        total += props["mass"]
    return energy, first / total, total


def rel(a, b):
    return float(np.linalg.norm(np.asarray(a) - np.asarray(b)) / max(1.0, np.linalg.norm(b)))



@pytest.mark.parametrize("robot", ROBOTS)
def test_against_pinocchio(robot, worst):
    model, text = import_model(load_recipe(str(ROOT / "models" / "import" / f"{robot}.toml")))
    m = tomllib.loads(text)
    assert model.root_in_body.is_identity(), "Pinocchio's free flyer would move another frame"
    pm = pinocchio_on_urdf(model.options.urdf.path)
    data = pm.createData()
    assert pm.nq == pm.nv == 18
    # quadbal coordinate -> Pinocchio's, by joint name
    index = list(range(6))
    for leg in LEGS:
        for joint in model.legs[leg].joints:
            index.append(pm.joints[pm.getJointId(joint.name)].idx_q)
    feet = []
    for leg in LEGS:
        foot = model.legs[leg].foot
        feet.append((pm.getFrameId(foot.link, pin.BODY), np.array(foot.local)))
        if foot.radius > 0.0:
            assert_sphere_in_urdf(model.options.urdf.path, foot.link, foot.local, foot.radius)
    rng = np.random.default_rng(7)
    errors = {"feet": 0.0, "mass": 0.0, "com": 0.0, "energy": 0.0}
    for _ in range(40):
        q = np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-1.2, 1.2, 3),
                            [rng.uniform(*m["legs"][leg]["position_limits"][k])
                             for leg in LEGS for k in range(3)]])
        v = rng.standard_normal(18)
        qp, vp = np.zeros(18), np.zeros(18)
        qp[index], vp[index] = q, v
        pin.forwardKinematics(pm, data, qp)
        pin.updateFramePlacements(pm, data)
        _, ours = quadbal_kinematics(m, q, v)
        for (fid, local), mine in zip(feet, ours):
            errors["feet"] = max(errors["feet"], rel(mine, data.oMf[fid].act(local)))
        energy, com, mass = quadbal_energy_and_com(m, q, v)
        mm = pin.crba(pm, data, qp)
        mm = np.triu(mm) + np.triu(mm, 1).T
        e = abs(energy - 0.5 * vp @ mm @ vp) / max(1.0, energy)
        errors["energy"] = max(errors["energy"], e)
        errors["com"] = max(errors["com"], rel(com, pin.centerOfMass(pm, data, qp)))
        errors["mass"] = max(errors["mass"], abs(mass - pin.computeTotalMass(pm)) / mass)
    for key, e in errors.items():
        worst[f"{robot} {key}"] = e
        assert e < TOL, f"{robot}: {key} differs from Pinocchio by {e:.2e} (relative)"


def assert_sphere_in_urdf(path, link, local, radius):
    """The foot the importer chose is a collision sphere of that link in the original file."""
    el = ET.parse(path).getroot().find(f"link[@name='{link}']")
    def centre(origin):
        return [float(x) for x in (origin.get("xyz") if origin is not None else "0 0 0").split()]

    spheres = [(c.find("origin"), c.find("geometry/sphere")) for c in el.findall("collision")]
    assert any(s is not None and float(s.get("radius")) == radius and centre(o) == list(local)
               for o, s in spheres)
