"""Each imported robot's generated code (and the Rust numeric RNEA/CRBA) against Pinocchio
loading the robot's ORIGINAL URDF, on 1,000 random states.

The two sides share nothing but the URDF: quadbal reads its model file (imported, folded and
merged by quadbal_codegen.urdf), Pinocchio parses the URDF itself and merges the fixed links its
own way. q and v are mapped explicitly: Pinocchio's root is a composite of PX, PY, PZ, RZ, RY, RX
(so its q and v are quadbal's x, y, z, yaw, pitch, roll and their rates), and its leg joints are
matched to LF/RF/LH/RH x HAA/HFE/KFE by their names. The foot point is the centre of the foot's
collision sphere, added to Pinocchio as a frame on the link that holds the sphere.

Needs the release binary (`cargo build --release`, which `make test` does first).
"""

import json
import os
import subprocess
import tomllib
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from conftest import pinocchio_on_urdf
from quadbal_codegen.urdf import import_model, load_recipe

ROOT = Path(__file__).resolve().parents[3]
BIN = Path(os.environ.get("QUADBAL_BIN", ROOT / "target" / "release" / "quadbal"))
ROBOTS = ("solo12", "go1", "anymal_c", "hyq")
LEGS = ("LF", "RF", "LH", "RH")
N_STATES = 1000
TOL = 1e-9


def rel(a, b):
    return float(np.linalg.norm(np.asarray(a) - np.asarray(b)) / max(1.0, np.linalg.norm(b)))


def pinocchio_robot(robot):
    """Pinocchio on the original URDF, the index of each quadbal coordinate in its q, and the
    frame ids of the four foot-sphere centres."""
    imported, _ = import_model(load_recipe(str(ROOT / "models" / "import" / f"{robot}.toml")))
    assert imported.root_in_body.is_identity(), "Pinocchio's root joint would move another frame"
    pm = pinocchio_on_urdf(imported.options.urdf.path)
    assert pm.nq == pm.nv == 18
    index = list(range(6))
    for leg in LEGS:
        for joint in imported.legs[leg].joints:
            index.append(pm.joints[pm.getJointId(joint.name)].idx_q)
    assert sorted(index) == list(range(18))
    feet = []
    for leg in LEGS:
        foot = imported.legs[leg].foot
        link = pm.frames[pm.getFrameId(foot.link, pin.BODY)]
        placement = link.placement * pin.SE3(np.eye(3), np.array(foot.local))
        feet.append(pm.addFrame(pin.Frame(f"{leg}_sphere", link.parentJoint, placement,
                                          pin.OP_FRAME)))
    return pm, np.array(index), feet


def random_states(model, n, seed):
    """(q, v) in quadbal's coordinates: the body anywhere within a metre and +-1.2 rad, the
    joints anywhere within their limits, v standard normal."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        q = np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-1.2, 1.2, 3),
                            [rng.uniform(*model["legs"][leg]["position_limits"][k])
                             for leg in LEGS for k in range(3)]])
        yield q, rng.standard_normal(18)


def quadbal_dynamics(robot, states, numeric, tmp_path):
    path = tmp_path / f"{robot}-states.csv"
    path.write_text("".join(",".join(repr(float(x)) for x in (*q, *v)) + "\n"
                            for q, v in states))
    args = [str(BIN), "dynamics", "--model", str(ROOT / "models" / f"{robot}.toml"),
            "--stance", "none", "--states", str(path)]
    if numeric:
        args.append("--numeric")
    out = subprocess.run(args, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)



@pytest.mark.parametrize("numeric", [False, True], ids=["generated", "numeric"])
@pytest.mark.parametrize("robot", ROBOTS)
def test_against_pinocchio_on_the_original_urdf(robot, numeric, tmp_path, worst):
    assert BIN.exists(), f"{BIN} is missing: run `cargo build --release` first"
    model = tomllib.loads((ROOT / "models" / f"{robot}.toml").read_text())
    pm, index, feet = pinocchio_robot(robot)
    data = pm.createData()
    states = list(random_states(model, N_STATES, seed=11))
    reports = quadbal_dynamics(robot, states, numeric, tmp_path)
    assert len(reports) == N_STATES
    errors = dict.fromkeys(["M", "h", "G", "foot_positions", "J", "Jdot_v"], 0.0)
    for (q, v), r in zip(states, reports):
        qp, vp = np.zeros(18), np.zeros(18)
        qp[index], vp[index] = q, v
        # Pinocchio's M, h, G permuted into quadbal's coordinate order.
        mp = pin.crba(pm, data, qp)
        mp = np.triu(mp) + np.triu(mp, 1).T
        errors["M"] = max(errors["M"], rel(r["M"], mp[np.ix_(index, index)]))
        errors["h"] = max(errors["h"], rel(r["h"], pin.rnea(pm, data, qp, vp, np.zeros(18))[index]))
        errors["G"] = max(errors["G"], rel(r["G"], pin.computeGeneralizedGravity(pm, data, qp)[index]))
        pin.forwardKinematics(pm, data, qp, vp, np.zeros(18))
        pin.updateFramePlacements(pm, data)
        pin.computeJointJacobians(pm, data, qp)
        jac = np.array(r["foot_jacobians"])
        jdv = np.array(r["foot_jdot_v"])
        for l, fid in enumerate(feet):
            e = rel(r["foot_positions"][l], data.oMf[fid].translation)
            errors["foot_positions"] = max(errors["foot_positions"], e)
            jp = pin.getFrameJacobian(pm, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3][:, index]
            errors["J"] = max(errors["J"], rel(jac[3 * l:3 * l + 3], jp))
            acc = pin.getFrameClassicalAcceleration(pm, data, fid, pin.LOCAL_WORLD_ALIGNED).linear
            errors["Jdot_v"] = max(errors["Jdot_v"], rel(jdv[3 * l:3 * l + 3], acc))
    implementation = "numeric" if numeric else "generated"
    for term, e in errors.items():
        worst[f"{robot} {implementation} {term}"] = e
    bad = {t: e for t, e in errors.items() if not e < TOL}
    assert not bad, f"{robot} ({implementation}) differs from Pinocchio: {bad}"
