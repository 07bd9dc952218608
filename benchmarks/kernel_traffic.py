"""Memory traffic of a Warp kernel per thread, counted from its source (for benchmarks/gpu_profile.py).

The kernel's body is read as a Python AST. Every subscript of an array argument is an access of the array's
element size; an access indexed by the thread's own particle ``i`` is the particle's own, one indexed by
anything else (a neighbour ``j``, a sorted index) a gather. Loops multiply what they hold: the neighbour loop
``range(nbr_count[i])`` by the listed neighbours, and what follows its ``if r2 >= support: continue`` by the
neighbours within the support; a loop over constants by its length; a loop over a cell's particles by the
particles per cell. Branches on ``wp.static(...)`` are resolved as Warp resolves them (from the kernel's
closure); branches on the particle kind and on the run's switches from a scenario (an ice particle among
ice particles, with the run's water, hourglass and friction); any other branch counts as taken (an upper
bound). Calls to ``@wp.func`` functions that receive an array are followed into the function.

Two counts per kernel and thread:

* ``ideal``: every array element a thread touches once per kernel, gathers included (perfect reuse of the
  neighbours' data through the caches, as particles ordered in space allow), the neighbour table streamed;
* ``gathers``: each gather at 32 bytes (one DRAM sector), every time, as if no cache held anything.
"""

from __future__ import annotations

import ast
import inspect
import textwrap
from dataclasses import dataclass, field

import warp as wp

SECTOR = 32


@dataclass
class Scenario:
    """Counts and switches that the branch and loop rules use."""

    listed: float  # listed neighbours per particle (inside the Verlet skin)
    support: float  # neighbours within the kernel support 2h
    per_cell: float = 0.0  # particles per cell of the neighbour grid
    cells: int = 27
    search: str = "list"  # how the pair kernels find their neighbours (icesph.neighbors.access)
    vec_bytes: int = 12  # a position (x_ref of the cell walk)
    facts: dict = field(default_factory=dict)  # source of a condition -> True/False
    fractions: dict = field(default_factory=dict)  # source of a condition -> the fraction of threads taking it


@dataclass
class Traffic:
    own_read: dict = field(default_factory=dict)  # array -> bytes (unique per thread)
    own_write: dict = field(default_factory=dict)
    gather_unique: dict = field(default_factory=dict)  # array -> element bytes (read once under reuse)
    gather_count: float = 0.0  # gathers per thread
    stream_read: float = 0.0  # streamed reads with a multiplicity (the neighbour table) [bytes]
    stream_write: float = 0.0

    @property
    def ideal(self) -> float:
        return (self.stream_read + self.stream_write + sum(self.own_read.values()) + sum(self.own_write.values())
                + sum(v for k, v in self.gather_unique.items() if k not in self.own_read))

    @property
    def no_reuse(self) -> float:
        return (self.stream_read + self.stream_write + sum(self.own_read.values()) + sum(self.own_write.values())
                + SECTOR * self.gather_count)

    @property
    def reads(self) -> float:
        return (self.stream_read + sum(self.own_read.values())
                + sum(v for k, v in self.gather_unique.items() if k not in self.own_read))

    @property
    def writes(self) -> float:
        return self.stream_write + sum(self.own_write.values())


def _elem_bytes(t) -> int:
    return wp.types.type_size_in_bytes(t.dtype)


def _env(func) -> dict:
    env = dict(func.__globals__)
    if func.__closure__:
        for name, cell in zip(func.__code__.co_freevars, func.__closure__):
            try:
                env[name] = cell.cell_contents
            except ValueError:
                pass
    return env


def _source(func) -> ast.FunctionDef:
    tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
    return next(n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef))


class _Walker:
    def __init__(self, scenario: Scenario, traffic: Traffic):
        self.s = scenario
        self.t = traffic

    # -- conditions --------------------------------------------------------------------------------------
    def truth(self, node, env, names):
        """True/False where known, else None."""
        if isinstance(node, ast.Call) and getattr(node.func, "attr", None) == "static":
            return bool(eval(compile(ast.Expression(node.args[0]), "<static>", "eval"), env))
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not):
            v = self.truth(node.operand, env, names)
            return None if v is None else not v
        if isinstance(node, ast.BoolOp):
            vals = [self.truth(v, env, names) for v in node.values]
            if isinstance(node.op, ast.And):
                return False if False in vals else (True if all(v is True for v in vals) else None)
            return True if True in vals else (False if all(v is False for v in vals) else None)
        if isinstance(node, ast.Name) and node.id in names:
            return self.truth(names[node.id], env, names)
        src = ast.unparse(node)
        return self.s.facts.get(src)

    # -- accesses ----------------------------------------------------------------------------------------
    def access(self, node: ast.Subscript, arrays, mult, store, after_continue):
        size, name = arrays[node.value.id]  # the kernel's name for the array, also inside a called function
        idx = node.slice
        own = isinstance(idx, ast.Name) and idx.id == "i"
        first = idx.elts[0] if isinstance(idx, ast.Tuple) else None
        if isinstance(first, ast.Name) and first.id == "i":  # a row of a 2D table: streamed
            if store:
                self.t.stream_write += size * mult
            else:
                self.t.stream_read += size * mult
            return
        if isinstance(idx, ast.Constant):  # one element for every thread (a flag, the step counter): cached
            return
        if own:
            d = self.t.own_write if store else self.t.own_read
            d[name] = size
            return
        if isinstance(idx, ast.Subscript):  # a per-body table through the particle's body index: cached
            return
        if store:
            self.t.own_write[name] = size
            return
        self.t.gather_unique[name] = size
        self.t.gather_count += mult

    def expr(self, node, env, arrays, names, mult):
        for sub in ast.walk(node):
            if isinstance(sub, ast.Subscript) and isinstance(sub.value, ast.Name) and sub.value.id in arrays:
                self.access(sub, arrays, mult, isinstance(sub.ctx, ast.Store), False)
            if isinstance(sub, ast.Call):
                self.call(sub, env, arrays, mult)

    def call(self, node: ast.Call, env, arrays, mult):
        passed = [a.id if isinstance(a, ast.Name) and a.id in arrays else None for a in node.args]
        if not any(passed):
            return
        try:
            fn = eval(compile(ast.Expression(node.func), "<call>", "eval"), env)
        except Exception:
            return
        py = getattr(fn, "func", None)
        if py is None:
            return
        fdef = _source(py)
        params = [a.arg for a in fdef.args.args]
        sub_arrays = {p: arrays[a] for p, a in zip(params, passed) if a}
        # keep the caller's meaning of the index names (the callee's j is the caller's neighbour)
        self.block(fdef.body, _env(py), sub_arrays, {}, mult)

    # -- statements --------------------------------------------------------------------------------------
    def loop_mult(self, node: ast.For, env, mult):
        it = node.iter
        if isinstance(it, ast.Call) and getattr(it.func, "id", None) == "range":
            src = ast.unparse(it)
            if "nbr_count" in src:
                return mult * self.s.listed, True
            if "nbr.groups" in src:  # the access loop (icesph.neighbors.access): one group, or the cells
                return mult * (self.s.cells if self.s.search == "cells" else 1), False
            if "nb_span" in src:
                return mult * (self.s.per_cell if self.s.search == "cells" else self.s.listed), True
            if "cell_end" in src:
                return mult * self.s.per_cell, False
            try:
                vals = [eval(compile(ast.Expression(a), "<range>", "eval"), env) for a in it.args]
                r = range(*[int(v) for v in vals])
                return mult * len(r), False
            except Exception:
                return mult, False
        return mult, False

    def block(self, body, env, arrays, names, mult, nbr_loop=False):
        i = 0
        while i < len(body):
            st = body[i]
            if isinstance(st, ast.If):
                v = self.truth(st.test, env, names)
                if nbr_loop and isinstance(st.body[0], ast.Continue) and ast.unparse(st.test) == "j < 0":
                    # nb_pick's rejections: the cell walk keeps the candidates within the list's reach
                    keep = 1.0
                    if self.s.search == "cells":
                        keep = self.s.listed / (self.s.cells * self.s.per_cell)
                    self.block(body[i + 1:], env, arrays, names, mult * keep, nbr_loop=True)
                    return
                if nbr_loop and isinstance(st.body[0], ast.Continue) and "support" in ast.unparse(st.test):
                    # the rest of the neighbour loop runs for the neighbours within the support only
                    self.expr(st.test, env, arrays, names, mult)
                    self.block(body[i + 1:], env, arrays, names, mult * self.s.support / self.s.listed)
                    return
                src = ast.unparse(st.test)
                if src in self.s.fractions:
                    self.expr(st.test, env, arrays, names, mult)
                    self.block(st.body, env, arrays, names, mult * self.s.fractions[src])
                    self.block(st.orelse, env, arrays, names, mult * (1.0 - self.s.fractions[src]))
                    i += 1
                    continue
                if v is not False:
                    self.expr(st.test, env, arrays, names, mult)
                if v is True:
                    if self.returns(st.body):
                        self.block(st.body, env, arrays, names, mult)
                        return
                    self.block(st.body, env, arrays, names, mult)
                elif v is False:
                    self.block(st.orelse, env, arrays, names, mult)
                else:
                    if not self.returns(st.body):  # an early return counts as not taken (the particle computes)
                        self.block(st.body, env, arrays, names, mult)
                    self.block(st.orelse, env, arrays, names, mult)
            elif isinstance(st, ast.For):
                m, is_nbr = self.loop_mult(st, env, mult)
                self.expr(st.iter, env, arrays, names, mult)
                self.block(st.body, env, arrays, names, m, nbr_loop=is_nbr)
            elif isinstance(st, ast.While):
                self.block(st.body, env, arrays, names, mult)
            elif self.neighbour_access(st, mult):
                pass
            else:
                if isinstance(st, ast.Assign) and len(st.targets) == 1 and isinstance(st.targets[0], ast.Name):
                    if isinstance(st.value, (ast.Compare, ast.BoolOp)):
                        names[st.targets[0].id] = st.value
                    else:  # a local integer constant (loop bounds such as zlo = int(0))
                        try:
                            env[st.targets[0].id] = int(eval(compile(ast.Expression(st.value), "<c>", "eval"), env))
                        except Exception:
                            env.pop(st.targets[0].id, None)
                self.expr(st, env, arrays, names, mult)
            i += 1

    def neighbour_access(self, st, mult) -> bool:
        """The reads of a call of :func:`icesph.neighbors.access.neighbor_access`'s functions (which take the
        neighbour struct, not arrays, so :meth:`call` does not follow them); True if ``st`` is one."""
        if not (isinstance(st, ast.Assign) and isinstance(st.value, ast.Call)):
            return False
        fn = getattr(st.value.func, "id", "")
        if fn not in ("nb_home", "nb_ref", "nb_span", "nb_pick"):
            return False
        t, cells = self.t, self.s.search == "cells"
        if fn in ("nb_home", "nb_ref"):
            if cells:
                t.own_read["nbr.x_ref"] = self.s.vec_bytes
        elif fn == "nb_span":
            if cells:  # the cell's start and end in the hash table, shared by the cell's particles
                for name in ("nbr.cell_start", "nbr.cell_end"):
                    t.gather_unique[name] = 4
                    t.gather_count += mult
            else:
                t.own_read["nbr.count"] = 4
        elif cells:  # a candidate: its index in the sorted order and its position at the build
            for name, size in (("nbr.sorted_index", 4), ("nbr.x_ref", self.s.vec_bytes)):
                t.gather_unique[name] = size
                t.gather_count += mult
        else:  # the particle's row of the table, streamed
            t.stream_read += 4 * mult
        return True

    @staticmethod
    def returns(body) -> bool:
        return any(isinstance(s, ast.Return) for s in body)


def kernel_traffic(kernel, scenario: Scenario) -> Traffic:
    """Bytes per thread of ``kernel`` (a Warp kernel) under ``scenario``."""
    fdef = _source(kernel.func)
    arrays = {}
    for a in kernel.adj.args:
        if wp.types.is_array(a.type):
            arrays[a.label] = (_elem_bytes(a.type), a.label)
    t = Traffic()
    _Walker(scenario, t).block(fdef.body, _env(kernel.func), arrays, {}, 1.0)
    return t
