"""The quadbal IR (``codegen/IR.md``): CasADi functions as JSON instruction streams."""

from __future__ import annotations

import json
import os
import platform
import tempfile
from pathlib import Path

import casadi as ca

from .derive import N_BASE, N_LEGS, NQ, NV, FunctionSpec
from .model import JOINT_DOCS, JOINT_NAMES, JOINTS_PER_LEG, LEG_DOCS, LEG_NAMES, Model

FORMAT = "quadbal-ir"
VERSION = 3


def op_names() -> dict[int, str]:
    """CasADi's op ids and their names, from the casadi module's ``OP_*`` constants."""
    out = {}
    for name in dir(ca):
        if name.startswith("OP_"):
            value = getattr(ca, name)
            if isinstance(value, int) and not isinstance(value, bool):
                out.setdefault(value, name)
    return out


def port(name: str, sparsity: ca.Sparsity) -> dict:
    colind, row = sparsity.get_ccs()
    return {
        "name": name,
        "nrow": sparsity.size1(),
        "ncol": sparsity.size2(),
        "colind": [int(x) for x in colind],
        "row": [int(x) for x in row],
    }


def function_ir(spec: FunctionSpec) -> dict:
    f = spec.function
    n = f.n_instructions()
    ids = [int(f.instruction_id(k)) for k in range(n)]
    return {
        "name": spec.name,
        "module": spec.module,
        "doc": spec.doc,
        "contact_set": spec.contact_set,
        "kind": spec.kind,
        "inputs": [port(nm, f.sparsity_in(i)) for i, nm in enumerate(spec.input_names)],
        "outputs": [port(nm, f.sparsity_out(i)) for i, nm in enumerate(spec.output_names)],
        "n_instructions": n,
        "instruction_id": ids,
        "instruction_input": [[int(x) for x in f.instruction_input(k)] for k in range(n)],
        "instruction_output": [[int(x) for x in f.instruction_output(k)] for k in range(n)],
        # instruction_constant is only meaningful for OP_CONST (CasADi returns garbage otherwise)
        "instruction_constant": [
            float(f.instruction_constant(k)) if ids[k] == ca.OP_CONST else 0 for k in range(n)
        ],
    }


def build_ir(model: Model, model_path: str, specs: list[FunctionSpec]) -> dict:
    functions = [function_ir(s) for s in specs]
    names = op_names()
    used = sorted({i for fn in functions for i in fn["instruction_id"]})
    unknown = [i for i in used if i not in names]
    if unknown:
        raise ValueError(f"CasADi op ids without an OP_* name: {unknown}")
    return {
        "format": FORMAT,
        "version": VERSION,
        "model": {"name": model.name, "path": model_path, "sha256": model.sha256},
        "generator": {"casadi": ca.__version__, "python": platform.python_version()},
        "dims": {
            "nq": NQ,
            "nv": NV,
            "n_base": N_BASE,
            "n_legs": N_LEGS,
            "joints_per_leg": JOINTS_PER_LEG,
        },
        "legs": [{"name": n, "doc": d} for n, d in zip(LEG_NAMES, LEG_DOCS)],
        "joints": [{"name": n, "doc": d} for n, d in zip(JOINT_NAMES, JOINT_DOCS)],
        "op_names": {str(i): names[i] for i in used},
        "functions": functions,
    }


def write_atomic(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same directory."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def write_ir(path: str | os.PathLike, ir: dict) -> None:
    # json's float repr is the shortest round-trip form; NaN/inf are not JSON and must not occur.
    write_atomic(path, json.dumps(ir, allow_nan=False, separators=(",", ":")) + "\n")
