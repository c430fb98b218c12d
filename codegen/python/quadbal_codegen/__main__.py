"""Command line: ``python -m quadbal_codegen derive --model-json MODEL_JSON --out IR_JSON``.

``MODEL_JSON`` is the validated model that ``quadbal-codegen model-json`` (Rust) wrote from the
model file; the model file itself is never read here.
"""

from __future__ import annotations

import argparse
import sys
import time

from .model import ModelJsonError, load_model_json


def format_table(derivation) -> str:
    """One line per function: instruction count, and the alternatives tried if any."""
    lines = [f"{'function':<40} {'instructions':>12}  alternatives (kept first)"]
    total = 0
    count = {s.name: s.function.n_instructions() for s in derivation.specs}
    for s in derivation.specs:
        n = count[s.name]
        total += n
        alt = ""
        choice = derivation.choices.get(s.name)
        parts = derivation.fusions.get(s.name)
        if choice:
            others = ", ".join(f"{k} {v}" for k, v in choice.counts.items() if k != choice.kept)
            alt = f"{choice.kept}; {others}"
        elif parts:
            kept = ", ".join(derivation.built[p].kept for p in parts)
            alt = f"fused ({kept}); separately {sum(count[p] for p in parts)}"
        lines.append(f"{s.name:<40} {n:>12}  {alt}")
    lines.append(f"{'total (' + str(len(derivation.specs)) + ' functions)':<40} {total:>12}")
    return "\n".join(lines)


def derive_command(args) -> int:
    t0 = time.perf_counter()
    try:
        model = load_model_json(args.model_json)
    except ModelJsonError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    from .derive import derive
    from .ir import build_ir, write_ir

    derivation = derive(model, use_cse=not args.no_cse, with_chidot=not args.no_chidot)
    t1 = time.perf_counter()
    # The model file's path as the Rust validator was given it, e.g. models/starleth.toml.
    ir = build_ir(model, model.path, derivation.specs)
    write_ir(args.out, ir)
    t2 = time.perf_counter()
    print(format_table(derivation))
    print(
        f"derived {len(derivation.specs)} functions from {model.path} "
        f"(sha256 {model.sha256[:12]}...) in {t1 - t0:.2f} s, wrote {args.out} in {t2 - t1:.2f} s"
    )
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m quadbal_codegen", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("derive", help="derive the symbolic functions and write the IR")
    d.add_argument(
        "--model-json",
        required=True,
        help="the validated model, written by `quadbal-codegen model-json`, "
        "e.g. target/codegen/model.json",
    )
    d.add_argument("--out", required=True, help="IR file to write, e.g. target/codegen/ir.json")
    d.add_argument("--no-cse", action="store_true", help="skip CasADi's common subexpression elimination")
    d.add_argument("--no-chidot", action="store_true", help="leave out the chidot_<set> matrices")
    d.set_defaults(run=derive_command)
    args = parser.parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
