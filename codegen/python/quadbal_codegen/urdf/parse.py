"""URDF XML -> plain dataclasses, and the one error type of the importer.

Only what the importer needs is read: links (inertial, collision and visual geometry), joints
(type, parent, child, origin, axis, limit). Every value is checked where it is read, so that an
error names the file and the element it came from.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import math

from . import vec3 as v3
from .transform import Transform
from .vec3 import Mat3, Vec3


class UrdfError(Exception):
    """A URDF (or SRDF, recipe, option) the importer cannot turn into a quadbal model.

    ``path`` is the file as the user named it, ``element`` the offending element (e.g.
    ``joint "LF_KFE"``, empty for the whole file), ``message`` what is wrong with it.

    An import that finds several problems of the same stage (missing or placeholder limits,
    standing angles, feet) reports them all in one error: ``problems`` lists every
    ``(element, message)``, the first of which is also ``element`` and ``message``.
    """

    def __init__(self, path, element: str, message: str, more: tuple = ()):
        self.path = str(path)
        self.element = element
        self.message = message
        self.problems = [(element, message), *more]
        if len(self.problems) == 1:
            where = f"{self.path}: {element}" if element else self.path
            super().__init__(f"{where}: {message}")
        else:
            lines = [f"  {e}: {m}" if e else f"  {m}" for e, m in self.problems]
            super().__init__(f"{self.path}: {len(self.problems)} problems, all of them:\n"
                             + "\n".join(lines))


class Problems:
    """The problems of one import stage, collected so that one :class:`UrdfError` names all."""

    def __init__(self, path):
        self.path = str(path)
        self.items: list[tuple[str, str]] = []

    def add(self, element: str, message: str) -> None:
        self.items.append((element, message))

    def check(self) -> None:
        """Raises the collected problems, if any."""
        if self.items:
            (element, message), *more = self.items
            raise UrdfError(self.path, element, message, tuple(more))


@dataclass(frozen=True)
class Inertial:
    """``<inertial>``: mass, and the inertia about the centre of mass in the frame ``origin``."""

    mass: float
    origin: Transform
    inertia: Mat3


@dataclass(frozen=True)
class Geometry:
    """One ``<collision>`` or ``<visual>`` shape; ``radius`` for spheres, ``size`` for boxes."""

    shape: str
    origin: Transform
    radius: float | None = None
    size: Vec3 | None = None


@dataclass(frozen=True)
class Link:
    name: str
    inertial: Inertial | None
    collisions: tuple[Geometry, ...]
    visuals: tuple[Geometry, ...]


@dataclass(frozen=True)
class Limit:
    """``<limit>``; an attribute the file leaves out is None."""

    lower: float | None
    upper: float | None
    effort: float | None
    velocity: float | None


@dataclass(frozen=True)
class Joint:
    name: str
    type: str
    parent: str
    child: str
    origin: Transform
    #: unit axis in the joint (= child link) frame
    axis: Vec3
    limit: Limit | None


@dataclass(frozen=True)
class Urdf:
    """A parsed URDF: links and joints in file order, and the tree they form."""

    path: str
    name: str
    links: dict[str, Link]
    joints: dict[str, Joint]
    root: str

    def parent_joint(self, link: str) -> Joint | None:
        return next((j for j in self.joints.values() if j.child == link), None)

    def child_joints(self, link: str) -> list[Joint]:
        return [j for j in self.joints.values() if j.parent == link]


JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")


class _Reader:
    """Element readers that report errors against one file."""

    def __init__(self, path):
        self.path = path

    def fail(self, element: str, message: str) -> UrdfError:
        return UrdfError(self.path, element, message)

    def floats(self, el, attr: str, n: int, where: str, default=None) -> tuple[float, ...]:
        text = el.get(attr) if el is not None else None
        if text is None:
            if default is None:
                raise self.fail(where, f"<{el.tag if el is not None else '?'}> has no {attr}")
            return tuple(float(x) for x in default)
        try:
            values = [float(t) for t in text.split()]
        except ValueError:
            raise self.fail(where, f"{attr}=\"{text}\" is not {n} numbers") from None
        if len(values) != n or not all(math.isfinite(x) for x in values):
            raise self.fail(where, f"{attr}=\"{text}\" is not {n} finite numbers")
        return tuple(values)

    def scalar(self, el, attr: str, where: str, required: bool = True) -> float | None:
        if el.get(attr) is None and not required:
            return None
        return float(self.floats(el, attr, 1, where)[0])

    def origin(self, parent, where: str) -> Transform:
        el = parent.find("origin")
        if el is None:
            return Transform.identity()
        xyz = self.floats(el, "xyz", 3, where, default=(0.0, 0.0, 0.0))
        rpy = self.floats(el, "rpy", 3, where, default=(0.0, 0.0, 0.0))
        return Transform.from_xyz_rpy(xyz, rpy)

    def inertial(self, link_el, where: str) -> Inertial | None:
        el = link_el.find("inertial")
        if el is None:
            return None
        mass_el = el.find("mass")
        mass = self.scalar(mass_el, "value", where) if mass_el is not None else 0.0
        if mass < 0.0:
            raise self.fail(where, f"negative mass {mass!r} kg")
        i = el.find("inertia")
        if i is None:
            inertia = v3.ZERO3
        else:
            xx, xy, xz, yy, yz, zz = (self.scalar(i, a, where) for a in
                                      ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
            inertia = ((xx, xy, xz), (xy, yy, yz), (xz, yz, zz))
        return Inertial(mass, self.origin(el, where), inertia)

    def geometry(self, el, where: str) -> Geometry | None:
        g = el.find("geometry")
        if g is None or len(g) == 0:
            return None
        shape = g[0]
        origin = self.origin(el, where)
        if shape.tag == "sphere":
            radius = self.scalar(shape, "radius", where)
            if radius < 0.0:
                raise self.fail(where, f"sphere of negative radius {radius!r}")
            return Geometry("sphere", origin, radius=radius)
        if shape.tag == "box":
            return Geometry("box", origin, size=self.floats(shape, "size", 3, where))
        return Geometry(shape.tag, origin)

    def link(self, el) -> Link:
        name = el.get("name")
        where = f'link "{name}"'
        shapes = {tag: tuple(g for g in (self.geometry(c, where) for c in el.findall(tag)) if g)
                  for tag in ("collision", "visual")}
        return Link(name, self.inertial(el, where), shapes["collision"], shapes["visual"])

    def joint(self, el, links) -> Joint:
        name = el.get("name")
        where = f'joint "{name}"'
        kind = el.get("type")
        if kind not in JOINT_TYPES:
            raise self.fail(where, f"unknown joint type \"{kind}\"")
        ends = {}
        for tag in ("parent", "child"):
            e = el.find(tag)
            link = e.get("link") if e is not None else None
            if link is None:
                raise self.fail(where, f"has no <{tag} link=...>")
            if link not in links:
                raise self.fail(where, f"{tag} link \"{link}\" is not a link of this file")
            ends[tag] = link
        axis = self.floats(el.find("axis"), "xyz", 3, where, default=(1.0, 0.0, 0.0))
        norm = v3.norm(axis)
        if kind != "fixed" and norm == 0.0:
            raise self.fail(where, "axis is the zero vector")
        limit_el = el.find("limit")
        limit = None if limit_el is None else Limit(
            *(self.scalar(limit_el, a, where, required=False)
              for a in ("lower", "upper", "effort", "velocity")))
        return Joint(name, kind, ends["parent"], ends["child"], self.origin(el, where),
                     (axis[0] / norm, axis[1] / norm, axis[2] / norm) if norm else axis, limit)


def parse_urdf(path) -> Urdf:
    """Reads and checks a URDF file; ``path`` is reported in errors as given."""
    reader = _Reader(path)
    try:
        root_el = ET.parse(path).getroot()
    except FileNotFoundError:
        raise UrdfError(path, "", "no such file") from None
    except OSError as e:
        raise UrdfError(path, "", f"cannot read: {e.strerror}") from None
    except ET.ParseError as e:
        raise UrdfError(path, "", f"not well-formed XML: {e}") from None
    if root_el.tag != "robot":
        raise UrdfError(path, "", f"the root element is <{root_el.tag}>, not <robot>")
    links: dict[str, Link] = {}
    for el in root_el.findall("link"):
        if el.get("name") in links or not el.get("name"):
            raise UrdfError(path, f'link "{el.get("name")}"', "duplicate or missing name")
        links[el.get("name")] = reader.link(el)
    joints: dict[str, Joint] = {}
    for el in root_el.findall("joint"):
        if el.get("name") in joints or not el.get("name"):
            raise UrdfError(path, f'joint "{el.get("name")}"', "duplicate or missing name")
        joints[el.get("name")] = reader.joint(el, links)
    return Urdf(str(path), root_el.get("name", ""), links, joints, _root(path, links, joints))


def _root(path, links, joints) -> str:
    """The one link that is no joint's child; every other link must have exactly one parent."""
    parents: dict[str, str] = {}
    for j in joints.values():
        if j.child in parents:
            raise UrdfError(path, f'link "{j.child}"',
                            f'is the child of two joints, "{parents[j.child]}" and "{j.name}"')
        parents[j.child] = j.name
    roots = [name for name in links if name not in parents]
    if len(roots) != 1:
        raise UrdfError(path, "", f"the links form {len(roots)} trees, not one "
                                  f"(roots: {', '.join(roots) or 'none: a cycle'})")
    reached, todo = {roots[0]}, [roots[0]]
    while todo:
        link = todo.pop()
        for j in joints.values():
            if j.parent == link:
                reached.add(j.child)
                todo.append(j.child)
    if len(reached) != len(links):
        cut = next(name for name in links if name not in reached)
        raise UrdfError(path, f'link "{cut}"', f'is on a cycle, not below the root "{roots[0]}"')
    return roots[0]
