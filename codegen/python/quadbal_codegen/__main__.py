"""Command line: ``python -m quadbal_codegen derive --model-json MODEL_JSON --out IR_JSON``, and
``python -m quadbal_codegen import-urdf (--recipe RECIPE | --urdf URDF --name NAME) --out MODEL``.

``MODEL_JSON`` is the validated model that ``quadbal-codegen model-json`` (Rust) wrote from the
model file; the model file itself is never read here. ``import-urdf`` writes a model file from a
robot's URDF (see ``quadbal_codegen.urdf``).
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

    derivation = derive(model, use_cse=not args.no_cse, with_chidot=args.with_chidot)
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


def import_urdf_command(args) -> int:
    from . import urdf
    from .urdf import options as opts

    try:
        options = urdf.load_recipe(args.recipe) if args.recipe else _import_options(args, opts)
        model, text = urdf.import_model(options)
        urdf.write_atomically(args.out, text)
    except (urdf.UrdfError, urdf.OptionError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    masses = [model.body_mass.mass] + [p.mass for leg in model.legs.values() for p in leg.links]
    print(f"imported {options.urdf.label} as {model.name}: body \"{model.body.frame}\", "
          f"total mass {sum(masses):.4f} kg, base height {model.base_height:.4f} m; "
          f"wrote {args.out}")
    if not args.quiet:
        for line in urdf.decisions(model):
            print(f"  {line}")
    return 0


def _import_options(args, opts):
    """The options of a generic import, from the command line."""
    if not (args.urdf and args.name):
        raise opts.OptionError("give --recipe, or --urdf and --name")
    return opts.Options(
        name=opts.check_name(args.name),
        urdf=opts.given_source(args.urdf),
        srdf=opts.given_source(args.srdf) if args.srdf else None,
        pose=args.pose,
        friction=args.friction,
        joints=opts.joint_mapping(args.joint),
        position_limits=opts.per_joint(args.position_limit, "--position-limit", opts.range_value),
        velocity_limits=opts.per_joint(args.velocity_limit, "--velocity-limit", opts.number),
        torque_limits=opts.per_joint(args.torque_limit, "--torque-limit", opts.number),
        nominal=opts.nominal_values(args.nominal),
        foot_frames=opts.per_leg(args.foot_frame, "--foot-frame"),
        foot_radii=opts.foot_radii(args.foot_radius),
    )


def add_import_parser(sub) -> None:
    i = sub.add_parser("import-urdf", help="write a model file from a quadruped's URDF")
    src = i.add_mutually_exclusive_group(required=True)
    src.add_argument("--recipe", help="an import recipe, e.g. models/import/go1.toml (the robot "
                     "is named after the file; every option below comes from it)")
    src.add_argument("--urdf", help="the URDF file")
    i.add_argument("--name", help="model name, [a-z0-9_]+ (with --urdf)")
    i.add_argument("--srdf", help="SRDF with the standing pose as a group state")
    i.add_argument("--pose", default="standing", help="the SRDF group state (default standing)")
    i.add_argument("--friction", type=float, default=0.25, help="friction coefficient (0.25)")
    i.add_argument("--joint", action="append", default=[], metavar="LEG.JOINT=NAME",
                   help="explicit joint mapping, all 12 (e.g. LF.HAA=my_joint), instead of "
                   "recognising the names")
    i.add_argument("--position-limit", action="append", default=[], metavar="[KEY=]LO:HI,...",
                   help="override position limits (rad); KEY is HAA, HFE, KFE or LEG.JOINT; "
                   "write --position-limit=-3:3 for a value starting with '-'")
    i.add_argument("--velocity-limit", action="append", default=[], metavar="[KEY=]V,...",
                   help="override velocity limits (rad/s)")
    i.add_argument("--torque-limit", action="append", default=[], metavar="[KEY=]T,...",
                   help="override torque limits (N m)")
    i.add_argument("--nominal", action="append", default=[], metavar="LEG=HAA,HFE,KFE",
                   help="standing angles of one leg (rad), instead of the SRDF's; LEG is "
                   "quadbal's (LF, RF, LH, RH) or the URDF's (FL, FR, RL, RR, HL, HR)")
    i.add_argument("--foot-frame", action="append", default=[], metavar="LEG=LINK",
                   help="point foot at the origin of LINK, instead of the shank's sphere")
    i.add_argument("--foot-radius", action="append", default=[], metavar="[LEG=]R,...",
                   help="contact sphere radius (m) of every leg or of one, instead of the "
                   "URDF's collision sphere (a point foot's origin becomes the centre)")
    i.add_argument("--out", required=True, help="model file to write, e.g. models/go1.toml")
    i.add_argument("--quiet", action="store_true",
                   help="print only the summary line, not what the importer decided")
    i.set_defaults(run=import_urdf_command)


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
    d.add_argument("--with-chidot", action="store_true",
                   help="also derive the chidot_<set> matrices (18 x n_ind), which nothing in "
                   "quadbal calls and the default build leaves out")
    d.set_defaults(run=derive_command)
    add_import_parser(sub)
    args = parser.parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
