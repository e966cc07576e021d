"""Scenarios: loaded from a file, text or a dict, validated by armloop's own resolver, changed
field by field before a run."""

import copy
import json
import os
import re

from . import _armloop as _core
from .errors import ScenarioError

__all__ = ["Scenario"]

_STEP = re.compile(r"([A-Za-z_]\w*)((?:\[\d+\])*)")


def _split(path):
    """'events[0].payload.mass_kg' -> ['events', 0, 'payload', 'mass_kg']."""
    parts = []
    for piece in path.split("."):
        m = _STEP.fullmatch(piece)
        if not m:
            raise ScenarioError(f"{path}: not a field path (name, name[i], a.b[i].c)")
        parts.append(m.group(1))
        parts.extend(int(i) for i in re.findall(r"\[(\d+)\]", m.group(2)))
    return parts


def _plain(value):
    """numpy's scalars and arrays as Python numbers and lists (json.dumps' default)."""
    if hasattr(value, "tolist"):  # numpy.int64, numpy.float32, numpy.ndarray, ...
        return value.tolist()
    raise TypeError(f"{type(value).__name__} {value!r} is not a scenario value")


class Scenario:
    """One scenario (idl/scenario.proto), valid: every constructor resolves it as `armloop run`
    does (the gain check included) and raises ScenarioError "file:line: field: reason".

    ``text`` is its protobuf text format, ``path`` where it came from (it names the file in
    messages and anchors relative weight paths; "<text>" and "<dict>" take them from the working
    directory). Validation includes building its controllers, so that a weights file that cannot
    be read is refused here. Changed fields (``set``) make a new text: the
    path then reads "PATH (modified)", its lines those of ``text``.
    """

    def __init__(self, text, path="<text>"):
        self._text = text
        self._path = path
        self._info = _core.check_scenario(text, path)

    # --- constructors --------------------------------------------------------------------------
    @classmethod
    def load(cls, path):
        """Reads and validates a scenario file (as `armloop run FILE`)."""
        path = os.fspath(path)
        data = _core.read_scenario_text(path)
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as e:
            raise ScenarioError(f"{path}: not UTF-8 text (byte {e.start}: "
                                f"{data[e.start:e.start + 1]!r})") from None
        return cls(text, path)

    @classmethod
    def from_text(cls, text, path="<text>"):
        return cls(text, path)

    @classmethod
    def from_dict(cls, fields, path="<dict>"):
        """From the scenario's fields as a dict (to_dict()'s form: idl/scenario.proto's names)."""
        try:
            js = json.dumps(fields, default=_plain)
        except (TypeError, ValueError) as e:
            raise ScenarioError(f"{path}: not JSON-like: {e}") from None
        return cls(_core.scenario_from_json(js, path), path)

    # --- what it is ----------------------------------------------------------------------------
    @property
    def text(self):
        return self._text

    @property
    def path(self):
        return self._path

    name = property(lambda self: self._info["name"])
    description = property(lambda self: self._info["description"])
    joint_count = property(lambda self: self._info["joint_count"])
    dt = property(lambda self: self._info["dt"], doc="the step [s]")
    steps = property(lambda self: self._info["steps"])
    seed = property(lambda self: self._info["seed"])
    controllers = property(
        lambda self: list(self._info["controllers"]), doc="each joint's controller label"
    )

    def to_dict(self):
        """The scenario's fields as a new dict, in protobuf's JSON mapping with the .proto's field
        names: fields at their default (0, "", false) are left out, 64-bit integers (seed) are
        strings; the defaults it resolves to are not filled in."""
        return json.loads(_core.scenario_to_json(self._text, self._path))

    # --- changes -------------------------------------------------------------------------------
    def get(self, path, default=None):
        """The value at a field path ("duration_s", "events[0].payload.mass_kg"), or default."""
        node = self.to_dict()
        for key in _split(path):
            try:
                node = node[key]
            except (KeyError, IndexError, TypeError):
                return default
        return node

    def set(self, path, value):
        """Sets the field at `path` (its parents made as needed), validates, and returns self.
        On a ScenarioError the scenario is unchanged."""
        return self.update({path: value})

    def update(self, changes):
        """Sets several fields at once ({path: value}), as set(). Returns self."""
        fields = self.to_dict()
        for path, value in changes.items():
            keys = _split(path)
            node = fields
            for key, nxt in zip(keys, keys[1:] + [None]):
                last = nxt is None
                if isinstance(key, int):
                    if not isinstance(node, list) or key > len(node):
                        raise ScenarioError(f"{self._path}: {path}: index {key} out of range")
                    if key == len(node):
                        node.append({} if not last else None)
                    if last:
                        node[key] = copy.deepcopy(value)
                    else:
                        if node[key] is None:
                            node[key] = [] if isinstance(nxt, int) else {}
                        node = node[key]
                else:
                    if not isinstance(node, dict):
                        raise ScenarioError(f"{self._path}: {path}: {key} is not a message field")
                    if last:
                        node[key] = copy.deepcopy(value)
                    else:
                        node = node.setdefault(key, [] if isinstance(nxt, int) else {})
        path = self._path if self._path.endswith(" (modified)") else self._path + " (modified)"
        new = Scenario.from_dict(fields, path)
        self._text, self._path, self._info = new._text, new._path, new._info
        return self

    def copy(self):
        """An independent copy (a sweep's point)."""
        return Scenario.__new__(Scenario)._assign(self)

    def _assign(self, other):
        self._text, self._path, self._info = other._text, other._path, dict(other._info)
        return self

    def __repr__(self):
        return (
            f"Scenario({self.name!r}, {self.joint_count} joints, {self.steps} steps of "
            f"{self.dt:g} s, controllers {self.controllers}, from {self._path!r})"
        )
