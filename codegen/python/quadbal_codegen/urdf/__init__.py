"""URDF importer: a quadruped's URDF (and SRDF standing pose) -> a quadbal model file.

``python -m quadbal_codegen import-urdf --recipe models/import/go1.toml --out models/go1.toml``
or ``... import-urdf --urdf robot.urdf --name robot [options] --out models/robot.toml``.

Standard library only, every number from a fixed order of plain float operations (``vec3``,
``trig``), so that an import comes out bit for bit on any CPU; Pinocchio is the independent
oracle the tests compare with.
The steps, one module each: ``parse`` (XML -> dataclasses, :class:`UrdfError`), ``tree``
(fixed-link merging), ``mapping`` (joint names -> legs), ``srdf`` (standing pose), ``build``
(folding, foot, limits, base height), ``write`` (TOML text), ``report`` (what was decided);
``options`` holds the overrides.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from .build import Model, build
from .options import OptionError, Options, load_recipe
from .parse import UrdfError, parse_urdf
from .report import decisions
from .write import model_text

__all__ = ["Model", "OptionError", "Options", "UrdfError", "decisions", "import_model",
           "load_recipe", "write_atomically"]


def import_model(options: Options) -> tuple[Model, str]:
    """The model and its file text; raises :class:`UrdfError` on anything it cannot import."""
    model = build(parse_urdf(options.urdf.path), options)
    return model, model_text(model)


def write_atomically(path, text: str) -> None:
    """Writes ``text`` to ``path`` through a temporary file in the same directory, so that an
    error never leaves a partial file behind."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    umask = os.umask(0)
    os.umask(umask)
    try:
        # mkstemp's 0600 would make the model file unreadable to others.
        os.fchmod(fd, 0o666 & ~umask)
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
