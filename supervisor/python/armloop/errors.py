"""The exceptions of the armloop package."""

import re

__all__ = ["ScenarioError", "RunDirError", "RunFailed"]

# "path:line[:column]: field: reason", what every scenario error of armloop's C++ core says.
_LOCATED = re.compile(r"^(?P<file>[^:\n]+):(?P<line>\d+)(?::(?P<column>\d+))?: (?P<rest>.*)$", re.S)


class ScenarioError(ValueError):
    """A scenario that does not parse or does not validate.

    The message is armloop's: "file:line: field: reason". ``file``, ``line`` and ``field`` hold its
    parts when it has them (a syntax error names a column instead of a field; a dict's scenario
    names its fields, the line then being that of ``Scenario.text``).
    """

    def __init__(self, message):
        super().__init__(message)
        self.file = None
        self.line = None
        self.column = None
        self.field = None
        self.reason = message
        m = _LOCATED.match(message)
        if m:
            self.file = m.group("file")
            self.line = int(m.group("line"))
            self.column = int(m.group("column")) if m.group("column") else None
            rest = m.group("rest")
            head, sep, tail = rest.partition(": ")
            if sep and self.column is None and re.fullmatch(r"[A-Za-z_][\w\[\]\.]*", head):
                self.field, self.reason = head, tail
            else:
                self.reason = rest
        elif re.match(r"^[^:\n]+: \([^)]*\) \w+: ", message):
            # protobuf's JSON parser: "(events[0].payload) mass: Cannot find field."
            m = re.match(r"^(?P<file>[^:\n]+): \((?P<parent>[^)]*)\) (?P<name>\w+): (?P<why>.*)$",
                         message, re.S)
            self.file = m.group("file")
            self.field = f"{m.group('parent')}.{m.group('name')}" if m.group("parent") \
                else m.group("name")
            self.reason = m.group("why")
        elif re.match(r"^[^:\n]+: \([^)]*\): ", message):
            # protobuf's JSON parser on a value: "(seed): invalid value -3 for type TYPE_UINT64"
            m = re.match(r"^(?P<file>[^:\n]+): \((?P<field>[^)]*)\): (?P<why>.*)$", message,
                         re.S)
            self.file, self.field, self.reason = m.group("file"), m.group("field"), m.group("why")
        else:
            head, sep, tail = message.partition(": ")
            if sep:
                self.file = head
                field, sep2, reason = tail.partition(": ")
                if sep2 and re.fullmatch(r"[A-Za-z_][\w\[\]\.]*", field):
                    self.field, self.reason = field, reason
                else:
                    self.reason = tail


class RunDirError(OSError):
    """A run directory (or a file of one) that cannot be read or written; the message names it."""


class RunFailed(RuntimeError):
    """A distributed run whose launcher refused it or could not start it (exit 2: bad flags or a
    bad scenario), with the launcher's message. A run that ran but went wrong is not an exception:
    its ``Run.verdict`` says so."""

    def __init__(self, message, exit_code):
        super().__init__(message)
        self.exit_code = exit_code
