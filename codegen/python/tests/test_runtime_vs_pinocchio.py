"""The Rust runtime's two implementations (generated code and the hand-written numeric
RNEA/CRBA), called through `quadbal dynamics`, against Pinocchio on the same model file.

Needs the release binary (`cargo build --release`, which `make test` does first) or the path in
QUADBAL_BIN.
"""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from test_pinocchio import build_pinocchio, random_states, rel

ROOT = Path(__file__).resolve().parents[3]
BIN = Path(os.environ.get("QUADBAL_BIN", ROOT / "target" / "release" / "quadbal"))
TOL = 1e-9


def dynamics(q, v, numeric):
    args = [str(BIN), "dynamics", "--model", str(ROOT / "models" / "starleth.toml"),
            "--q", ",".join(repr(float(x)) for x in q), "--v", ",".join(repr(float(x)) for x in v)]
    if numeric:
        args.append("--numeric")
    out = subprocess.run(args, capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


@pytest.mark.parametrize("numeric", [False, True], ids=["generated", "numeric"])
def test_runtime_against_pinocchio(model, numeric):
    assert BIN.exists(), f"{BIN} is missing: run `cargo build --release` first"
    pm, feet = build_pinocchio(model)
    data = pm.createData()
    for q, v in random_states(model, 15, seed=5):
        r = dynamics(q, v, numeric)
        Mp = pin.crba(pm, data, q)
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        assert rel(r["M"], Mp) < TOL
        assert rel(r["h"], pin.rnea(pm, data, q, v, np.zeros(len(q)))) < TOL
        assert rel(r["G"], pin.computeGeneralizedGravity(pm, data, q)) < TOL
        pin.forwardKinematics(pm, data, q, v, np.zeros(len(q)))
        pin.updateFramePlacements(pm, data)
        pin.computeJointJacobians(pm, data, q)
        J = np.array(r["foot_jacobians"])
        jdv = np.array(r["foot_jdot_v"])
        for l, fid in enumerate(feet):
            assert rel(r["foot_positions"][l], data.oMf[fid].translation) < TOL
            Jp = pin.getFrameJacobian(pm, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
            assert rel(J[3 * l:3 * l + 3], Jp) < TOL
            acc = pin.getFrameClassicalAcceleration(pm, data, fid, pin.LOCAL_WORLD_ALIGNED).linear
            assert rel(jdv[3 * l:3 * l + 3], acc) < TOL
