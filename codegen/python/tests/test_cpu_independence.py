"""What the project commits and re-derives comes out bit for bit whatever CPU runs it.

A user's machine differs from the one that wrote ``models/`` and ``generated/``. The libraries
that pick code paths by CPU can be told to take another CPU's paths, and each import and each
derivation here runs under several such choices in a fresh process:

- ``OPENBLAS_CORETYPE``: OpenBLAS's kernels (numpy's matrix products) of an old SSE3 CPU
  (Prescott), an AVX2 one (Haswell) and an AVX-512 one (SkylakeX);
- ``GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA``: glibc's non-FMA builds of ``sin``, ``cos``,
  ``exp`` (what Python's ``math``, CasADi and Rust call), as on a CPU without FMA; these do give
  other last bits (``test_glibc_tunable_takes_effect``);
- ``NPY_DISABLE_CPU_FEATURES``: numpy's SIMD loops of an AVX2-less CPU.

The importer must give every recipe's committed model file byte for byte, and the model
validator (Rust) plus the derivation (CasADi) the same model JSON and IR under each, for every
robot. The IR is what the Rust emitter renders (no arithmetic of its own), so equal IR means
equal generated code.
"""

import hashlib
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from conftest import ROOT

RECIPES = sorted(p.stem for p in (ROOT / "models" / "import").glob("*.toml"))
ROBOTS = sorted(p.stem for p in (ROOT / "models").glob("*.toml"))
CODEGEN = ROOT / "target" / "release" / "quadbal-codegen"

NO_FMA = "glibc.cpu.hwcaps=-AVX2,-FMA"
CPUS = {
    "default": {},
    "prescott": {"OPENBLAS_CORETYPE": "Prescott", "GLIBC_TUNABLES": NO_FMA,
                 "NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR"},
    "haswell": {"OPENBLAS_CORETYPE": "Haswell"},
    "skylakex": {"OPENBLAS_CORETYPE": "SkylakeX"},
}

# Every recipe imported in one process, each file's SHA-256 printed; numpy must not even load.
IMPORT_ALL = """
import hashlib, sys
from quadbal_codegen.urdf import import_model, load_recipe
for recipe in sys.argv[1:]:
    _, text = import_model(load_recipe(recipe))
    print(hashlib.sha256(text.encode()).hexdigest())
print("numpy loaded" if "numpy" in sys.modules else "numpy not loaded")
"""


def env_for(cpu: str) -> dict:
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_CORETYPE", "GLIBC_TUNABLES", "NPY_DISABLE_CPU_FEATURES")}
    env["PYTHONPATH"] = str(ROOT / "codegen" / "python")
    env.update(CPUS[cpu])
    return env


def run(args, cpu: str) -> str:
    r = subprocess.run(args, cwd=ROOT, env=env_for(cpu), capture_output=True, text=True)
    assert r.returncode == 0, f"{' '.join(map(str, args))} under {cpu} failed:\n{r.stderr[-2000:]}"
    return r.stdout


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_glibc_tunable_takes_effect():
    """The no-FMA choice really changes libm's last bits here (else the test below proves
    nothing about libm): a hash of many ``math.sin``/``math.exp`` values differs."""
    probe = ("import hashlib, math, struct\nh = hashlib.sha256()\n"
             "for i in range(100000):\n    x = -10.0 + i * 2e-4\n"
             "    h.update(struct.pack('dd', math.sin(x), math.exp(x)))\nprint(h.hexdigest())")
    fma = run([sys.executable, "-c", probe], "default")
    no_fma = run([sys.executable, "-c", probe], "prescott")
    if fma == no_fma:
        pytest.skip("this CPU has no FMA/AVX2 paths in glibc to turn off")
    assert fma != no_fma


@pytest.mark.parametrize("cpu", sorted(CPUS))
def test_import_is_the_committed_file_on_any_cpu(cpu):
    recipes = [f"models/import/{r}.toml" for r in RECIPES]
    lines = run([sys.executable, "-c", IMPORT_ALL, *recipes], cpu).split()
    assert lines[-2:] == ["not", "loaded"], "the importer loaded numpy: its arithmetic is by CPU"
    for robot, digest in zip(RECIPES, lines):
        assert digest == sha256(ROOT / "models" / f"{robot}.toml"), (
            f"models/{robot}.toml differs from what its recipe imports under {cpu} "
            f"({CPUS[cpu]}); `make import ROBOT={robot}` regenerates it")


def derive(robot: str, cpu: str, out: Path) -> tuple[str, str]:
    """(model JSON, IR) SHA-256 of one robot, validated and derived under ``cpu``."""
    d = out / cpu / robot
    d.mkdir(parents=True)
    run([CODEGEN, "model-json", "--model", f"models/{robot}.toml", "--out", d / "model.json"], cpu)
    run([sys.executable, "-m", "quadbal_codegen", "derive", "--model-json", d / "model.json",
         "--out", d / "ir.json"], cpu)
    return sha256(d / "model.json"), sha256(d / "ir.json")


def test_derivation_is_the_same_on_any_cpu(tmp_path):
    """The model validator's JSON and the IR of every robot, under the default choices and the
    two farthest from them (an SSE3 CPU without FMA, an AVX-512 one): two at a time."""
    assert CODEGEN.exists(), "build it first: cargo build --release -p quadbal-codegen"
    cpus = ["default", "prescott", "skylakex"]
    jobs = [(robot, cpu) for robot in ROBOTS for cpu in cpus]
    with ThreadPoolExecutor(max_workers=2) as pool:
        digests = dict(zip(jobs, pool.map(lambda job: derive(*job, tmp_path), jobs)))
    for robot in ROBOTS:
        for cpu in cpus[1:]:
            model_json, ir = digests[(robot, cpu)]
            assert model_json == digests[(robot, "default")][0], (
                f"the model JSON of {robot} differs under {cpu} ({CPUS[cpu]})")
            assert ir == digests[(robot, "default")][1], (
                f"the IR of {robot} differs under {cpu} ({CPUS[cpu]})")
