"""Builds each robot's Pinocchio model for benches/pinocchio/tick_set.cpp, as
codegen/python/tests/test_generated_vs_pinocchio_urdf.py does (the original URDF, a composite
PX, PY, PZ, RZ, RY, RX root so that Pinocchio's first six q and v are quadbal's, the four
foot-sphere centres as OP_FRAMEs on the links that hold the spheres), and saves it with Boost
serialization: the wheel ships no urdfdom headers, so C++ cannot include Pinocchio's URDF parser.
A robot without an import recipe (the paper's, written by hand) is built from its model file
instead, as codegen/python/tests/test_pinocchio.py builds it (needs `quadbal-codegen` built:
`make codegen` or `cargo build --release -p quadbal-codegen`).

    python benches/pinocchio/robots.py OUT_DIR ROBOT...

Writes OUT_DIR/<robot>.bin and OUT_DIR/robots.txt: per robot the model file, where each quadbal
coordinate is in Pinocchio's q, the feet's frame ids and quadbal's nominal configuration.
"""

import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pinocchio as pin

from quadbal_codegen.urdf import import_model, load_recipe

ROOT = Path(__file__).resolve().parents[2]
LEGS = ("LF", "RF", "LH", "RH")


def describe(robot, out):
    recipe = ROOT / "models" / "import" / f"{robot}.toml"
    if not recipe.exists():
        return describe_model_file(robot, out)
    imported, _ = import_model(load_recipe(str(recipe)))
    if not imported.root_in_body.is_identity():
        sys.exit(f"{robot}: a floating root on the URDF root would not move quadbal's body frame")
    root = pin.JointModelComposite()
    for j in (pin.JointModelPX(), pin.JointModelPY(), pin.JointModelPZ(),
              pin.JointModelRZ(), pin.JointModelRY(), pin.JointModelRX()):
        root.addJoint(j)
    pm = pin.buildModelFromUrdf(str(imported.options.urdf.path), root)
    index = list(range(6))
    for leg in LEGS:
        index += [pm.joints[pm.getJointId(j.name)].idx_q for j in imported.legs[leg].joints]
    if pm.nq != 18 or sorted(index) != list(range(18)):
        sys.exit(f"{robot}: Pinocchio's coordinates do not map one to one onto quadbal's")
    feet = []
    for leg in LEGS:
        foot = imported.legs[leg].foot
        link = pm.frames[pm.getFrameId(foot.link, pin.BODY)]
        placement = link.placement * pin.SE3(np.eye(3), np.array(foot.local))
        feet.append(pm.addFrame(pin.Frame(f"{leg}_sphere", link.parentJoint, placement,
                                          pin.OP_FRAME)))
    path = out / f"{robot}.bin"
    pm.saveToBinary(str(path))
    model = tomllib.loads((ROOT / "models" / f"{robot}.toml").read_text())
    # The file's angles, not the model's (which the Rust validator moves by at most a few
    # milliradians to put the feet exactly on the ground): the states are random around them.
    nominal = [0.0, 0.0, model["nominal"]["base_height"], 0.0, 0.0, 0.0]
    nominal += [a for leg in LEGS for a in model["legs"][leg]["nominal_angles"]]
    return "".join([f"robot {robot}\n", f"model {path}\n",
                    "index " + " ".join(map(str, index)) + "\n",
                    "feet " + " ".join(map(str, feet)) + "\n",
                    "nominal " + " ".join(repr(float(x)) for x in nominal) + "\n"])


def describe_model_file(robot, out):
    """A robot without a URDF (the paper's): Pinocchio's model built from the model file as
    codegen/python/tests/test_pinocchio.py builds it (the same root chain, joints, inertias and
    foot points, so Pinocchio's coordinates are quadbal's)."""
    sys.path.insert(0, str(ROOT / "codegen" / "python" / "tests"))
    from test_pinocchio import build_pinocchio

    from quadbal_codegen.model import load_model_json

    model_json = out / f"{robot}.model.json"
    subprocess.run([str(ROOT / "target" / "release" / "quadbal-codegen"), "model-json",
                    "--model", f"models/{robot}.toml", "--out", str(model_json)],
                   cwd=ROOT, check=True, capture_output=True)
    pm, feet = build_pinocchio(load_model_json(model_json))
    path = out / f"{robot}.bin"
    pm.saveToBinary(str(path))
    model = tomllib.loads((ROOT / "models" / f"{robot}.toml").read_text())
    nominal = [0.0, 0.0, model["nominal"]["base_height"], 0.0, 0.0, 0.0]
    nominal += [a for leg in LEGS for a in model["legs"][leg]["nominal_angles"]]
    return "".join([f"robot {robot}\n", f"model {path}\n",
                    "index " + " ".join(map(str, range(18))) + "\n",
                    "feet " + " ".join(map(str, feet)) + "\n",
                    "nominal " + " ".join(repr(float(x)) for x in nominal) + "\n"])


def main():
    out = Path(sys.argv[1])
    (out / "robots.txt").write_text("".join(describe(r, out) for r in sys.argv[2:]))


if __name__ == "__main__":
    main()
