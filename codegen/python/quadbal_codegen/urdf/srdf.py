"""The standing pose from an SRDF: a ``<group_state>``'s joint values, by joint name."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from .parse import UrdfError


def group_state(path, name: str) -> dict[str, float]:
    """Joint name -> value of the group state ``name``; multi-valued joints (the SRDF's
    ``root_joint`` pose) are left out, they are not leg joints."""
    try:
        root = ET.parse(path).getroot()
    except FileNotFoundError:
        raise UrdfError(path, "", "no such file") from None
    except ET.ParseError as e:
        raise UrdfError(path, "", f"not well-formed XML: {e}") from None
    states = root.findall("group_state")
    state = next((s for s in states if s.get("name") == name), None)
    if state is None:
        have = ", ".join(sorted({s.get("name", "") for s in states})) or "none"
        raise UrdfError(path, f'group_state "{name}"',
                        f"no such group state (the file has: {have}); choose one with --pose")
    values = {}
    for j in state.findall("joint"):
        where = f'group_state "{name}" joint "{j.get("name")}"'
        try:
            numbers = [float(t) for t in j.get("value", "").split()]
        except ValueError:
            raise UrdfError(path, where, f"value \"{j.get('value')}\" is not a number") from None
        if len(numbers) == 1:
            values[j.get("name")] = numbers[0]
    return values
