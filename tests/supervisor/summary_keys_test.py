#!/usr/bin/python3
"""Every key that a script or test script reads from a summary.json (or writes into a synthetic
one) is a key path of the file's schema, idl/summary.proto: renaming a field fails here, not in a
script at run time.

Usage: summary_keys_test.py [--list] SUMMARY_KEY_PATHS_BINARY SOURCE_ROOT

The schema's key paths are what the binary prints (supervisor::summary_key_paths(): "joints[]" is a
list of objects, "joints[].rms_error" a key of its elements). The scripts: supervisor/*.py,
scripts/*.py, and the Python inside scripts/* and tests/**/*.sh: here-documents fed to python
("$py" - ARGS << 'PY'), and the `summary FILE EXPR` helper of tests/supervisor/lib.sh and
tests/hosts/hosts_test.sh (d is the parsed file); plus `grep '"key": ...' .../summary.json`.

The Python is read, not run: a small abstract interpretation of its syntax tree follows the values
that come from a summary.json (json.load of a path that ends in summary.json, or of the argv of a
here-document whose shell argument does, through functions of the same file and sibling modules)
down subscripts, .get(), `in`, loops and comprehensions. A key it cannot name (a variable it
cannot resolve) is an error too: keep summary keys literal. Standard library only.
"""

import ast
import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from typing import Tuple

ELEM = "[]"  # a step into a list's element (or a dict's keys)
ANY = "*"  # the values of an object (.values(), .items())


# --- abstract values --------------------------------------------------------------------------

@dataclass(frozen=True)
class Summ:
    """A value inside a summary.json: the steps from the file's root."""
    path: Tuple[str, ...]


@dataclass(frozen=True)
class Coll:
    """A Python list, tuple or generator whose elements are `inner`."""
    inner: object


@dataclass(frozen=True)
class Tup:
    """A tuple of known parts (unpacked by assignments and for loops)."""
    items: tuple


@dataclass(frozen=True)
class Strs:
    """One of these string constants."""
    values: frozenset


@dataclass(frozen=True)
class File:
    """A path (or open file) of a summary.json."""


@dataclass(frozen=True)
class Func:
    node: object
    scope: object
    module: object


@dataclass(frozen=True)
class Class:
    node: object
    scope: object
    module: object


@dataclass(frozen=True)
class Module:
    module: object


FILE = File()


def elem(v):
    if isinstance(v, Summ):
        return Summ(v.path + (ELEM,))
    if isinstance(v, Coll):
        return v.inner
    if isinstance(v, Tup):
        if v.items and all(isinstance(x, Strs) for x in v.items):
            return Strs(frozenset().union(*(x.values for x in v.items)))
        return next((x for x in v.items if x is not None), None)
    return None


def first(*values):
    return next((v for v in values if v is not None), None)


class Scope:
    def __init__(self, parent=None):
        self.vars, self.parent = {}, parent

    def get(self, name):
        s = self
        while s is not None:
            if name in s.vars:
                return s.vars[name]
            s = s.parent
        return None

    def set(self, name, value):
        self.vars[name] = value


class Return(Exception):
    pass


# --- the interpreter ------------------------------------------------------------------------------

class PyModule:
    """One Python source: its file name (for messages) and its module scope."""

    def __init__(self, analyzer, path, source, summary_argv=(), line_offset=0):
        self.analyzer, self.path = analyzer, path
        self.summary_argv = set(summary_argv)  # sys.argv indexes that are summary.json paths
        self.line_offset = line_offset
        self.tree = ast.parse(source, filename=path)
        self.scope = Scope()
        self.called = set()


class Analyzer:
    def __init__(self, schema, sibling_dirs=()):
        self.schema = schema
        self.reads = {}  # (file, line, path) -> None: every summary key path used
        self.unresolved = []  # (file, line, what)
        self.sibling_dirs = list(sibling_dirs)
        self.modules = {}  # name -> PyModule (sibling modules, definitions only)
        self.memo = {}
        self.depth = 0

    # Records a key path read (or written) at `node` of `module`.
    def record(self, module, node, path):
        self.reads[(module.path, module.line_offset + getattr(node, "lineno", 0), path)] = None

    def unknown(self, module, node, what):
        self.unresolved.append((module.path, module.line_offset + getattr(node, "lineno", 0), what))

    # -- modules
    def run_module(self, module, main=True):
        self.exec_block(module.tree.body, module.scope, module, main)
        # Functions never called from the module's code still may read summaries themselves.
        for node in ast.walk(module.tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and \
                    id(node) not in module.called:
                args = [None] * len(node.args.args)
                self.call_function(Func(node, module.scope, module), args, {})

    def sibling(self, name):
        if name in self.modules:
            return self.modules[name]
        for d in self.sibling_dirs:
            path = os.path.join(d, name + ".py")
            if os.path.isfile(path):
                with open(path) as f:
                    m = PyModule(self, path, f.read())
                self.modules[name] = m
                self.exec_block(m.tree.body, m.scope, m, main=False)
                return m
        self.modules[name] = None
        return None

    # -- statements
    def exec_block(self, stmts, scope, module, main=True):
        for s in stmts:
            self.exec_stmt(s, scope, module, main)

    def exec_stmt(self, s, scope, module, main=True):
        ev = lambda n: self.ev(n, scope, module)  # noqa: E731
        if isinstance(s, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for d in s.decorator_list:
                ev(d)
            scope.set(s.name, Func(s, scope, module))
        elif isinstance(s, ast.ClassDef):
            cls_scope = Scope(scope)
            self.exec_block(s.body, cls_scope, module, main)
            scope.set(s.name, Class(s, cls_scope, module))
        elif isinstance(s, ast.Assign):
            v = ev(s.value)
            for t in s.targets:
                self.bind(t, v, scope, module)
        elif isinstance(s, (ast.AugAssign, ast.AnnAssign)):
            if s.value is not None:
                v = ev(s.value)
                if isinstance(s, ast.AnnAssign):
                    self.bind(s.target, v, scope, module)
        elif isinstance(s, ast.Expr):
            ev(s.value)
        elif isinstance(s, ast.Return):
            raise Return(ev(s.value) if s.value is not None else None)
        elif isinstance(s, ast.If):
            if not main and is_main_guard(s.test):
                return
            ev(s.test)
            self.exec_branch(s.body, scope, module, main)
            self.exec_branch(s.orelse, scope, module, main)
        elif isinstance(s, (ast.For, ast.AsyncFor)):
            self.bind(s.target, elem(ev(s.iter)), scope, module)
            self.exec_branch(s.body, scope, module, main)
            self.exec_branch(s.orelse, scope, module, main)
        elif isinstance(s, ast.While):
            ev(s.test)
            self.exec_branch(s.body, scope, module, main)
        elif isinstance(s, (ast.With, ast.AsyncWith)):
            for item in s.items:
                v = ev(item.context_expr)
                if item.optional_vars is not None:
                    self.bind(item.optional_vars, v, scope, module)
            self.exec_branch(s.body, scope, module, main)
        elif isinstance(s, ast.Try):
            self.exec_branch(s.body, scope, module, main)
            for h in s.handlers:
                if h.name:
                    scope.set(h.name, None)
                self.exec_branch(h.body, scope, module, main)
            self.exec_branch(s.orelse, scope, module, main)
            self.exec_branch(s.finalbody, scope, module, main)
        elif isinstance(s, ast.Import):
            for a in s.names:
                m = self.sibling(a.name)
                scope.set(a.asname or a.name.split(".")[0], Module(m) if m else None)
        elif isinstance(s, ast.ImportFrom):
            m = self.sibling(s.module) if s.module and not s.level else None
            for a in s.names:
                scope.set(a.asname or a.name, m.scope.get(a.name) if m else None)
        elif isinstance(s, (ast.Assert, ast.Raise, ast.Delete)):
            for child in ast.iter_child_nodes(s):
                if isinstance(child, ast.expr):
                    ev(child)

    def exec_branch(self, stmts, scope, module, main):
        # A return in one branch ends only that branch: the other paths are read as well.
        try:
            self.exec_block(stmts, scope, module, main)
        except Return as r:
            scope.set("<return>", first(scope.vars.get("<return>"), r.args[0]))

    def bind(self, target, v, scope, module):
        if isinstance(target, ast.Name):
            scope.set(target.id, v)
        elif isinstance(target, (ast.Tuple, ast.List)):
            for i, t in enumerate(target.elts):
                part = v.items[i] if isinstance(v, Tup) and i < len(v.items) else None
                self.bind(t, part, scope, module)
        elif isinstance(target, ast.Starred):
            self.bind(target.value, None, scope, module)
        else:  # attribute or subscript: evaluated for what it reads
            self.ev(target, scope, module)

    # -- calls
    def call_function(self, fn, args, kwargs):
        node = fn.node
        fn.module.called.add(id(node))
        key = (id(node), tuple(args), tuple(sorted(kwargs.items())))
        if key in self.memo or self.depth > 12:
            return self.memo.get(key)
        self.memo[key] = None
        scope = Scope(fn.scope)
        params = node.args.posonlyargs + node.args.args
        for i, p in enumerate(params):
            scope.set(p.arg, args[i] if i < len(args) else kwargs.get(p.arg))
        for p in node.args.kwonlyargs:
            scope.set(p.arg, kwargs.get(p.arg))
        if node.args.vararg:
            scope.set(node.args.vararg.arg, None)
        if node.args.kwarg:
            scope.set(node.args.kwarg.arg, None)
        self.depth += 1
        try:
            try:
                self.exec_block(node.body, scope, fn.module)
                result = scope.vars.get("<return>")
            except Return as r:
                result = first(r.args[0], scope.vars.get("<return>"))
        finally:
            self.depth -= 1
        self.memo[key] = result
        return result

    def call(self, node, scope, module):
        ev = lambda n: self.ev(n, scope, module)  # noqa: E731
        f = node.func
        if isinstance(f, ast.Attribute):
            base = ev(f.value)
            name, owner = f.attr, base
            qualified = dotted(f)
        else:
            name, owner, qualified = getattr(f, "id", None), None, getattr(f, "id", None)
            base = ev(f) if isinstance(f, ast.Name) else None
        args = [ev(a.value if isinstance(a, ast.Starred) else a) for a in node.args]
        kwargs = {k.arg: self.ev(k.value, scope, module) for k in node.keywords
                  if k.arg is not None and not isinstance(k.value, ast.Lambda)}
        for k in node.keywords:  # key=lambda x: ...: x is an element of the first argument
            if isinstance(k.value, ast.Lambda):
                lam = Scope(scope)
                for i, p in enumerate(k.value.args.args):
                    lam.set(p.arg, elem(args[0]) if args and i == 0 else None)
                self.ev(k.value.body, lam, module)

        # Methods of a summary's objects.
        if isinstance(owner, Summ):
            if name in ("get", "pop", "setdefault"):
                if not node.args:
                    return None
                keys = self.keys_of(args[0], node.args[0], module)
                for k in keys:
                    self.record(module, node, owner.path + (k,))
                return Summ(owner.path + (keys[0],)) if len(keys) == 1 else None
            if name == "values":
                return Coll(Summ(owner.path + (ANY,)))
            if name == "items":
                return Coll(Tup((None, Summ(owner.path + (ANY,)))))
            return None
        if isinstance(owner, Module) and owner.module is not None:
            base = owner.module.scope.get(name)
        if isinstance(base, Func):
            return self.call_function(base, args, kwargs)
        if isinstance(base, Class):
            init = base.scope.get("__init__")
            if isinstance(init, Func):
                self.call_function(init, [None] + args, kwargs)
            return None
        if qualified in ("json.load", "json.loads"):
            return Summ(()) if args and args[0] is FILE else None
        if qualified == "json.dump" and len(node.args) >= 2 and args[1] is FILE:
            self.written(node.args[0], (), scope, module)
            return None
        if name in ("sorted", "list", "reversed", "tuple", "set", "iter", "filter") and args:
            return args[-1] if name == "filter" else args[0]
        if name in ("max", "min", "next") and args:
            return elem(args[0]) if len(args) == 1 else None
        if name == "enumerate" and args:
            return Coll(Tup((None, elem(args[0]))))
        if name == "zip":
            return Coll(Tup(tuple(elem(a) for a in args)))
        if any(a is FILE for a in args):  # open(), os.path.join(), str() of a summary's path
            return FILE
        return None

    # The keys a subscript or .get() names; an unknown one is reported.
    def keys_of(self, v, node, module):
        if isinstance(v, Strs):
            return sorted(v.values)
        if v is FILE:
            return []
        self.unknown(module, node, "a summary key that is not a string constant: "
                     + ast.unparse(node))
        return []

    # Keys of a literal written into a summary.json with json.dump.
    def written(self, node, path, scope, module):
        if isinstance(node, ast.Dict):
            for k, v in zip(node.keys, node.values):
                if isinstance(k, ast.Constant) and isinstance(k.value, str):
                    self.record(module, k, path + (k.value,))
                    self.written(v, path + (k.value,), scope, module)
        elif isinstance(node, (ast.List, ast.Tuple)):
            for e in node.elts:
                self.written(e, path + (ELEM,), scope, module)
        elif isinstance(node, (ast.ListComp, ast.GeneratorExp)):
            self.written(node.elt, path + (ELEM,), scope, module)
        elif isinstance(node, ast.Name):
            pass  # built elsewhere: not followed

    # -- expressions
    def ev(self, node, scope, module):
        ev = lambda n: self.ev(n, scope, module)  # noqa: E731
        if node is None:
            return None
        if isinstance(node, ast.Constant):
            if isinstance(node.value, str):
                return FILE if "summary.json" in node.value else Strs(frozenset([node.value]))
            return None
        if isinstance(node, ast.Name):
            return scope.get(node.id)
        if isinstance(node, ast.JoinedStr):
            parts = [ev(v.value if isinstance(v, ast.FormattedValue) else v) for v in node.values]
            return FILE if any(p is FILE for p in parts) else None
        if isinstance(node, ast.FormattedValue):
            return ev(node.value)
        if isinstance(node, ast.BinOp):
            left, right = ev(node.left), ev(node.right)
            if left is FILE or right is FILE:
                return FILE
            if isinstance(node.op, ast.Add) and (isinstance(left, Coll) or isinstance(right, Coll)):
                return left if isinstance(left, Coll) else right
            return None
        if isinstance(node, ast.BoolOp):
            return first(*[ev(v) for v in node.values])
        if isinstance(node, ast.IfExp):
            ev(node.test)
            return first(ev(node.body), ev(node.orelse))
        if isinstance(node, ast.Compare):
            left = ev(node.left)
            rights = [ev(c) for c in node.comparators]
            for op, right in zip(node.ops, rights):
                if isinstance(op, (ast.In, ast.NotIn)) and isinstance(right, Summ):
                    for k in self.keys_of(left, node.left, module):
                        self.record(module, node, right.path + (k,))
            return None
        if isinstance(node, ast.Subscript):
            return self.subscript(node, scope, module)
        if isinstance(node, ast.Attribute):
            if dotted(node) == "sys.argv":
                return Tup(tuple(FILE if i in module.summary_argv else None for i in range(10)))
            ev(node.value)
            return None
        if isinstance(node, ast.Call):
            return self.call(node, scope, module)
        if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
            return Tup(tuple(ev(e) for e in node.elts))
        if isinstance(node, ast.Dict):
            for k, v in zip(node.keys, node.values):
                ev(k)
                ev(v)
            return None
        if isinstance(node, (ast.ListComp, ast.GeneratorExp, ast.SetComp, ast.DictComp)):
            inner = Scope(scope)
            for g in node.generators:
                self.bind(g.target, elem(self.ev(g.iter, inner, module)), inner, module)
                for cond in g.ifs:
                    self.ev(cond, inner, module)
            if isinstance(node, ast.DictComp):
                self.ev(node.key, inner, module)
                self.ev(node.value, inner, module)
                return None
            return Coll(self.ev(node.elt, inner, module))
        if isinstance(node, ast.Lambda):
            lam = Scope(scope)
            for p in node.args.args:
                lam.set(p.arg, None)
            self.ev(node.body, lam, module)
            return None
        if isinstance(node, ast.Starred):
            return ev(node.value)
        if isinstance(node, ast.NamedExpr):
            v = ev(node.value)
            self.bind(node.target, v, scope, module)
            return v
        for child in ast.iter_child_nodes(node):  # UnaryOp, Await, Slice, ...
            if isinstance(child, ast.expr):
                ev(child)
        return None

    def subscript(self, node, scope, module):
        base = self.ev(node.value, scope, module)
        index = self.ev(node.slice, scope, module)
        if isinstance(base, Summ):
            if isinstance(node.slice, ast.Slice):
                return base
            if isinstance(index, Strs):
                keys = sorted(index.values)
                for k in keys:
                    self.record(module, node, base.path + (k,))
                return Summ(base.path + (keys[0],)) if len(keys) == 1 else None
            if is_number(node.slice) or self.schema.is_list(base.path):
                self.record(module, node, base.path + (ELEM,))
                return Summ(base.path + (ELEM,))
            self.keys_of(index, node.slice, module)
            return None
        if isinstance(base, Coll):
            return base if isinstance(node.slice, ast.Slice) else base.inner
        if isinstance(base, Tup) and isinstance(node.slice, ast.Constant) and \
                isinstance(node.slice.value, int) and node.slice.value < len(base.items):
            return base.items[node.slice.value]
        return None


def dotted(node):
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        parts.append(node.id)
        return ".".join(reversed(parts))
    return None


def is_number(node):
    if isinstance(node, ast.UnaryOp):
        node = node.operand
    return isinstance(node, ast.Constant) and isinstance(node.value, int)


def is_main_guard(test):
    return isinstance(test, ast.Compare) and isinstance(test.left, ast.Name) and \
        test.left.id == "__name__"


# --- shell scripts ------------------------------------------------------------------------------

PY_HEREDOC = re.compile(
    r"""(?:"\$\{?py_?\}?"|\$\{?py_?\}?|(?:/usr/bin/)?\bpython3?)\s+(?:-\s+)?(?P<args>[^<]*?)"""
    r"""\s*<<-?\s*(?P<q>['"]?)(?P<tag>\w+)(?P=q)""")
SUMMARY_CALL = re.compile(r"""\bsummary\s+("(?:[^"\\]|\\.)*"|\S+)\s+"((?:[^"\\]|\\.)*)\"""")
GREP_KEY = re.compile(r"""\bgrep\b.*?'"([a-z0-9_]+)":""")
SHELL_VAR = re.compile(r"\$\{?(\w+)\}?")


def joined_lines(text):
    """(first line number, line) with backslash-continued lines joined."""
    out, buf, start = [], "", None
    for n, line in enumerate(text.splitlines(), start=1):
        if start is None:
            start = n
        if line.endswith("\\"):
            buf += line[:-1] + " "
            continue
        out.append((start, buf + line))
        buf, start = "", None
    if start is not None:
        out.append((start, buf))
    return out


def summary_variables(text):
    """Shell variables assigned a path that ends in summary.json."""
    return {m.group(1) for m in re.finditer(r"""\b(\w+)=["']?([^"'\s]*summary\.json)""", text)}


def for_words(text, var, before):
    """The words of the last `for VAR in WORDS; do` before offset `before`."""
    words = None
    for m in re.finditer(r"\bfor\s+%s\s+in\s+([^;\n]+);\s*do" % re.escape(var), text[:before]):
        words = m.group(1).split()
    return words


def is_summary_arg(arg, variables):
    arg = arg.strip("\"'")
    if arg.endswith("summary.json"):
        return True
    m = re.fullmatch(r"\$\{?(\w+)\}?", arg)
    return bool(m and m.group(1) in variables)


def shell_sources(path, text):
    """(kind, line, python source, summary argv indexes) of a shell script."""
    variables = summary_variables(text)
    lines = text.splitlines()
    out = []
    # Here-documents fed to python.
    n = 0
    while n < len(lines):
        m = PY_HEREDOC.search(lines[n])
        if not m:
            n += 1
            continue
        tag = m.group("tag")
        body = []
        k = n + 1
        while k < len(lines) and lines[k].strip() != tag:
            body.append(lines[k])
            k += 1
        args = []
        try:
            for a in shlex.split(m.group("args"), posix=False):
                if a[0] in "<>|&);" or a.startswith("2>"):
                    break
                args.append(a)
        except ValueError:
            pass
        argv = {i for i, a in enumerate(args, start=1) if is_summary_arg(a, variables)}
        out.append(("here-document", n + 1, "\n".join(body), argv))
        n = k + 1
    # summary FILE EXPR, and grep '"key": ...' FILE.
    offsets, pos = [], 0
    for line in lines:
        offsets.append(pos)
        pos += len(line) + 1
    for start, line in joined_lines(text):
        if re.match(r"\s*(#|summary\(\))", line):
            continue  # a comment, or the helper's definition
        for m in SUMMARY_CALL.finditer(line):
            expr = m.group(2).replace('\\"', '"')
            names = set(SHELL_VAR.findall(expr))
            exprs = [expr]
            for var in names:
                words = for_words(text, var, offsets[start - 1] + m.start())
                if words is None:
                    out.append(("unresolved", start, "shell variable $%s in %r" % (var, expr), ()))
                    exprs = []
                    break
                exprs = [re.sub(r"\$\{?%s\}?" % var, w, e) for e in exprs for w in words]
            for e in exprs:
                out.append(("summary", start, e, ()))
        if "summary.json" in line:
            for m in GREP_KEY.finditer(line):
                out.append(("grep", start, m.group(1), ()))
    return out


# --- the schema ---------------------------------------------------------------------------------

class Schema:
    def __init__(self, paths):
        self.children = {}  # path tuple (keys only, lists as "k[]") -> set of keys
        self.lists, self.keys, self.objects = set(), set(), {()}
        for p in paths:
            parts = p.split(".")
            parent = tuple(parts[:-1])
            key = parts[-1]
            if key.endswith("[]"):
                key = key[:-2]
                self.lists.add(parent + (key + "[]",))
            self.children.setdefault(parent, set()).add(key)
            self.keys.add(key)
        for p in self.children:
            self.objects.add(p)

    def is_list(self, path):
        """Whether `path` names a list of the schema."""
        return self.walk(path) == "list"

    def check(self, path):
        """None if `path` (steps) is in the schema, else what is wrong."""
        result = self.walk(path)
        return None if result in ("list", "ok") else result

    def walk(self, path):
        at = ()
        in_list = False
        for i, step in enumerate(path):
            shown = render(path[: i + 1])
            if step == ANY or (step == ELEM and not in_list):
                return "ok"  # an object's values or keys: whatever it has
            if step == ELEM:
                in_list = False
                continue
            if in_list:
                return "%s: a key of a list (of %s[])" % (shown, render(path[:i]))
            if at not in self.objects:
                return "%s: %s is not an object" % (shown, render(path[:i]))
            if step not in self.children.get(at, ()):
                return "%s is not a key path of the schema" % shown
            if at + (step + "[]",) in self.lists:
                at, in_list = at + (step + "[]",), True
            else:
                at = at + (step,)
        return "list" if in_list else "ok"


def render(path):
    s = ""
    for step in path:
        s += ELEM if step == ELEM else (".%s" % step if s else step)
    return s or "(the file)"


# --- main ---------------------------------------------------------------------------------------

def analyze_python(analyzer, path, source, argv=(), line_offset=0, env=None):
    module = PyModule(analyzer, path, source, argv, line_offset)
    if env:
        for name, value in env.items():
            module.scope.set(name, value)
    analyzer.run_module(module)


def analyze_file(analyzer, path, display, errors):
    with open(path) as f:
        text = f.read()
    if path.endswith(".py"):
        analyze_python(analyzer, display, text)
        return
    for kind, line, source, argv in shell_sources(display, text):
        if kind == "unresolved":
            errors.append("%s:%d: %s" % (display, line, source))
        elif kind == "grep":
            analyzer.reads[(display, line, ("<any>", source))] = None
        elif kind == "summary":
            try:
                tree = ast.parse(source, mode="eval")
            except SyntaxError as e:
                errors.append("%s:%d: summary expression is not Python: %s" % (display, line, e))
                continue
            module = PyModule(analyzer, display, "pass", (), line - 1)
            module.scope.set("d", Summ(()))
            analyzer.ev(tree.body, module.scope, module)
        else:
            try:
                analyze_python(analyzer, display, source, argv, line)
            except SyntaxError as e:
                if argv or "summary.json" in source:
                    errors.append("%s:%d: here-document is not Python: %s" % (display, line, e))


def check(analyzer, schema, errors):
    for (path, line, steps) in analyzer.reads:
        if steps and steps[0] == "<any>":
            if steps[1] not in schema.keys:
                errors.append("%s:%d: grep for key '%s', which the schema does not have"
                              % (path, line, steps[1]))
            continue
        problem = schema.check(steps)
        if problem:
            errors.append("%s:%d: %s" % (path, line, problem))
    for path, line, what in analyzer.unresolved:
        errors.append("%s:%d: %s" % (path, line, what))


SELF_TEST_PY = '''
import json, sys
d = json.load(open(sys.argv[1] + "/summary.json"))
print(d["timing"]["latency_us"]["p51"], [j["rms_eror"] for j in d["joints"]], d.get("complete"))
for key in ("mode", "modus"):
    d[key]
'''
SELF_TEST_SH = '''
x=$(summary "$j" "d['timing']['procesess']")
for k in p50 p98; do summary "$j" "d['timing']['latency_us']['$k']"; done
"$py" - "$tmp/run/summary.json" << 'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print([f["lost_stp"] for f in s["faults"]])
PY
'''


SELF_TEST_SCHEMA = ["mode", "complete", "joints[]", "joints[].rms_error", "faults[]",
                    "faults[].lost_step", "timing", "timing.processes[]",
                    "timing.processes[].host", "timing.latency_us", "timing.latency_us.p50"]


def self_test():
    """The checker finds the wrong keys of a known snippet, and only those."""
    import tempfile
    schema = Schema(SELF_TEST_SCHEMA)
    analyzer, errors = Analyzer(schema), []
    analyze_python(analyzer, "self-test.py", SELF_TEST_PY)
    with tempfile.NamedTemporaryFile("w", suffix=".sh") as f:
        f.write(SELF_TEST_SH)
        f.flush()
        analyze_file(analyzer, f.name, "self-test.sh", errors)
    check(analyzer, schema, errors)
    found = sorted(e.split(": ", 1)[1] for e in errors)
    expected = sorted([
        "faults[].lost_stp is not a key path of the schema",
        "joints[].rms_eror is not a key path of the schema",
        "modus is not a key path of the schema",
        "timing.latency_us.p51 is not a key path of the schema",
        "timing.latency_us.p98 is not a key path of the schema",
        "timing.procesess is not a key path of the schema",
    ])
    if found != expected:
        sys.exit("summary_keys: FAIL: the checker's self-test found\n  %s\nexpected\n  %s"
                 % ("\n  ".join(found), "\n  ".join(expected)))


# The files that must yield summary keys: a checker that lost track of one (say, its summary.json
# is now read another way) fails instead of passing on nothing.
MUST_READ = [
    "supervisor/compare_runs.py", "supervisor/plot_run.py", "supervisor/ablation_table.py",
    "supervisor/reproduction_table.py", "scripts/bench_report.py", "scripts/bench-hosts",
    "tests/supervisor/distributed_test.sh", "tests/supervisor/faults_test.sh",
    "tests/supervisor/table_scripts_test.sh", "tests/supervisor/tools_test.sh",
    "tests/supervisor/plot_scripts_test.sh", "tests/hosts/hosts_test.sh",
    "tests/containers/containers_test.sh",
]


def sources(root):
    for d in ("supervisor", "scripts"):
        for name in sorted(os.listdir(os.path.join(root, d))):
            path = os.path.join(root, d, name)
            if not os.path.isfile(path):
                continue
            if name.endswith(".py"):
                yield path
            elif d == "scripts":
                with open(path, errors="replace") as f:
                    if re.match(r"#!.*\b(ba)?sh\b", f.readline()):
                        yield path
    for dirpath, dirnames, filenames in os.walk(os.path.join(root, "tests")):
        dirnames.sort()
        for name in sorted(filenames):
            if name.endswith(".sh") or (name.endswith(".py") and name != "summary_keys_test.py"):
                yield os.path.join(dirpath, name)


def main(argv):
    listing = "--list" in argv  # print every key read, where
    argv = [a for a in argv if a != "--list"]
    if len(argv) != 3:
        sys.exit(__doc__.strip().splitlines()[4])
    binary, root = argv[1], argv[2]
    paths = subprocess.run([binary], check=True, capture_output=True, text=True).stdout.split()
    self_test()
    schema = Schema(paths)
    errors = []
    analyzer = Analyzer(schema)
    files = list(sources(root))
    for path in files:
        display = os.path.relpath(path, root)
        analyzer.sibling_dirs = [os.path.dirname(path)]
        analyzer.modules = {}
        try:
            analyze_file(analyzer, path, display, errors)
        except SyntaxError as e:
            errors.append("%s: not Python: %s" % (display, e))
    check(analyzer, schema, errors)
    read_in = {p for (p, _, _) in analyzer.reads}
    for must in MUST_READ:
        if must not in read_in:
            errors.append("%s: no summary.json key found: does it still read summary.json? "
                          "Teach tests/supervisor/summary_keys_test.py how it does now" % must)
    if errors:
        print("summary_keys: FAIL: keys not in idl/summary.proto (RunSummary's JSON):",
              file=sys.stderr)
        for e in sorted(set(errors)):
            print("  " + e, file=sys.stderr)
        return 1
    if listing:
        for (path, line, steps) in sorted(analyzer.reads):
            print("%s:%d: %s" % (path, line, render(steps)))
    keys = {s for (_, _, s) in analyzer.reads}
    print("summary_keys: %d distinct key paths read at %d places in %d files, all in the schema "
          "(%d key paths)" % (len(keys), len(analyzer.reads), len(read_in), len(paths)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
