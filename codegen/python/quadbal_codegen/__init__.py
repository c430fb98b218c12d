"""Build-time symbolic derivation of the quadruped's dynamics (CasADi SX) into the quadbal IR.

Modules, one concept each:

* ``model``: the validated model, read from the JSON the Rust validator writes
  (``quadbal-codegen model-json``; no rules on the model live here);
* ``spatial``: spatial (6D) algebra on floats and SX scalars, constants folded;
* ``derive``: the recursive algorithms (RNEA, CRBA, kinematics, contact maps) and the functions;
* ``ir``: the JSON IR of ``codegen/IR.md``.

Run as ``python -m quadbal_codegen derive --model-json target/codegen/model.json --out
target/codegen/ir.json`` after ``quadbal-codegen model-json --model models/starleth.toml --out
target/codegen/model.json``.
"""

from .model import ModelJsonError, load_model_json

__all__ = ["ModelJsonError", "load_model_json"]
