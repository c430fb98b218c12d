"""What the importer decided, for the user to check: which joints became which leg, the foot
it took (a point foot said out loud: a robot whose real foot is a ball stands that much low), the
limits' and the standing pose's sources. Printed by ``import-urdf``; the model file's comments
say the same."""

from __future__ import annotations

from .build import Model
from .mapping import LEGS


def decisions(model: Model) -> list[str]:
    lines = [f'body: link "{model.body.frame}"; drawn as {model.size_how}',
             f"standing pose: {model.nominal_how}"]
    for name in LEGS:
        leg = model.legs[name]
        joints = ", ".join(j.name for j in leg.joints)
        limits = ("the URDF's" if not leg.overrides else
                  "the URDF's, but " + "; ".join(leg.overrides) + " from options")
        angles = ", ".join(f"{a:g}" for a in leg.nominal)
        lines.append(f"{name}: joints {joints}; foot: {leg.foot.how}; limits: {limits}; "
                     f"standing angles {angles} rad")
    points = [name for name in LEGS if model.legs[name].foot.radius == 0.0]
    if points:
        lines.append(f"warning: point feet (radius 0) on {', '.join(points)}: if the real foot is "
                     "a ball (a mesh in the URDF), the model stands its radius too low; give "
                     "--foot-radius R (its centre is the point above)")
    return lines
