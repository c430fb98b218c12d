"""Build-time symbolic derivation of the quadruped's dynamics (CasADi SX) into the quadbal IR.

Modules, one concept each:

* ``model``: the TOML model file, validated exactly like the Rust runtime does;
* ``spatial``: spatial (6D) algebra on floats and SX scalars, constants folded;
* ``derive``: the recursive algorithms (RNEA, CRBA, kinematics, contact maps) and the functions;
* ``ir``: the JSON IR of ``codegen/IR.md``.

Run as ``python -m quadbal_codegen derive --model models/starleth.toml --out target/codegen/ir.json``.
"""

from .model import ModelError, load_model

__all__ = ["ModelError", "load_model"]
