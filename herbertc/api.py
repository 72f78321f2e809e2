"""The Python API: `herbertc.load(...) -> Circuit`, and what a circuit does in Python.

The command line is built on these functions (herbertc/cli.py), so a script and
`herbertc simulate` take one code path and give the same traces byte for byte.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable, Mapping, Sequence

from .errors import CircuitError, Exit, Note, Problem

if TYPE_CHECKING:
    from . import ir
    from .diagnostics import Diagnostics
    from .diagram.figure import Diagram
    from .source import SourceFile, Span
    from .info import CircuitInfo
    from .run import Run, WorldRun
    from .runtime.stimulus import Stimulus

BACKENDS = ("ref", "py", "c")
TEXT_NAME = "<string>"  # the file name diagnostics give a circuit passed as text

__all__ = ["load", "Circuit", "parse_params", "BACKENDS"]


def _where(span: "Span | None", rename: tuple[str, str] | None) -> dict[str, Any]:
    if span is None:
        return {}
    file = rename[1] if rename and span.file == rename[0] else span.file
    return dict(file=file, line=span.line, column=span.col, end_line=span.end_line, end_column=span.end_col)


def _problems(diags: "Diagnostics", rename: tuple[str, str] | None = None) -> list[Problem]:
    """Every diagnostic, in file order, with all the text form shows (`rename`: (the
    scratch file of a circuit given as text, the name shown for it))."""
    return [Problem(d.severity, d.code, d.message, help=d.help, **_where(d.span, rename),
                    notes=tuple(Note(msg, **_where(span, rename)) for msg, span in d.notes))
            for d in diags.sorted()]


def board_warnings(c: "Circuit") -> tuple[list[Problem], str]:
    """W0901 for each board of `c` over its type's limits (``check --hardware``): the
    problems and their text (with the source line and caret, as every diagnostic)."""
    from .diagnostics import Diagnostics
    from .hardware.report import budget_warnings
    d = Diagnostics()
    for src in c._sources.values():
        d.add_source(src)
    budget_warnings(c.ir, d)
    text = d.render()
    return _problems(d, c._shown), text.replace(*c._shown) if c._shown else text


def _is_text(source: str | os.PathLike) -> bool:
    """A str holding a circuit rather than naming a file: it has a newline or a brace."""
    return isinstance(source, str) and ("\n" in source or "{" in source)


def parse_params(items: Iterable[str]) -> dict[str, str]:
    """`-P NAME=VALUE` strings -> {NAME: VALUE}; CircuitError (status 2) for one without `=`."""
    from .diagnostics import Diagnostics
    from .params import parse_overrides
    diags = Diagnostics()
    out = parse_overrides(list(items), diags)
    if diags.has_errors:
        raise CircuitError(_problems(diags), diags.render(), Exit.USAGE)
    return out


def load(source: str | os.PathLike, *, params: Mapping[str, Any] | None = None, kill: Iterable[str] = (),
         disable_levels: Iterable[str] = (), max_errors: int | None = None) -> "Circuit":
    """Check and compile a circuit.

    Args:
        source: a path to a ``.hb`` file, or the text of a circuit (a str with a newline);
            a circuit given as text is named ``<string>`` in diagnostics (it cannot
            ``import`` files: imports are relative to the importing file, so give a path).
        params: parameter overrides, as ``-P`` takes them: ``{"deposit.hold": "1.5s"}``
            (a duration with its unit; an integer as an int or a str).
        kill: modules to switch off (``--kill``).
        disable_levels: levels of competence to switch off (``--disable-level``).
        max_errors: how many errors the rendered text shows (``--max-errors``; 0: all;
            default ``diagnostics.DEFAULT_MAX_ERRORS``); checking stops at the pass that
            reaches it, so ``problems`` then holds that pass's errors, not every error.

    Returns:
        The compiled :class:`Circuit`; its warnings are in ``Circuit.warnings``.

    Raises:
        CircuitError: the circuit has errors, or an argument does not fit it; its
            ``problems`` list every diagnostic (file, line, column, code, message).
    """
    from .driver import compile_file
    from .diagnostics import DEFAULT_MAX_ERRORS
    from .passes.context import Options
    overrides = {str(k): str(v) for k, v in (params or {}).items()}
    opts = Options(params=overrides, max_errors=DEFAULT_MAX_ERRORS if max_errors is None else max_errors)
    if _is_text(source):
        text = str(source)
        with tempfile.TemporaryDirectory(prefix="herbertc-load-") as tmp:
            path = Path(tmp) / "circuit.hb"
            path.write_text(text, encoding="utf-8")
            res = compile_file(str(path), opts)
            shown: tuple[str, str] | None = (str(path), TEXT_NAME)
    else:
        res = compile_file(os.fspath(source), opts)
        shown = None
    problems = _problems(res.diags, shown)
    rendered = res.diags.render()
    if shown is not None:
        rendered = rendered.replace(*shown)
    if not res.ok:
        from .diagnostics import failure_status
        raise CircuitError(problems, rendered, failure_status(res.diags))
    assert res.circuit is not None
    c = Circuit(res.circuit, problems, rendered)
    c._sources, c._shown = dict(res.diags.sources), shown
    try:
        c.disabled = frozenset(_resolve(res.circuit, list(disable_levels), "level")) \
            | frozenset(_resolve(res.circuit, list(kill), "module"))
    except CircuitError as e:  # the warnings still shown, before the error (as the CLI always did)
        raise CircuitError(problems + e.problems, rendered + e.text, e.status) from None
    return c


def _resolve(c: "ir.Circuit", names: Sequence[str], kind: str) -> list[str]:
    """Levels or modules as written (short or qualified) -> entity names (namespaces.py)."""
    from .namespaces import Ambiguous, resolve_in
    from .suggest import did_you_mean
    pool = list(c.levels) if kind == "level" else list(c.modules)
    flag = "disable-level" if kind == "level" else "kill"
    out = []
    for n in names:
        found = resolve_in(c.names, n, pool)
        if isinstance(found, str):
            out.append(found)
            continue
        msg = f"--{flag} {n}: " + (found.message() if isinstance(found, Ambiguous) else
                                   f"the circuit has no {kind} '{n}'; {did_you_mean(n, pool, kind)}")
        raise CircuitError([Problem("error", "", msg)], f"herbertc: error: {msg}\n", Exit.USAGE)
    return out


class Circuit:
    """A compiled circuit, ready to draw, inspect, simulate and run in the world.

    Made by :func:`herbertc.load`.  ``ir`` is the checked IR (docs/ir.md) for tools that
    need more than this class gives.
    """

    def __init__(self, circuit: "ir.Circuit", warnings: Sequence[Problem] = (), warnings_text: str = ""):
        self.ir = circuit
        self.warnings: list[Problem] = list(warnings)  #: the warnings the compiler gave
        self.warnings_text = warnings_text  #: the warnings as ``herbertc check`` prints them
        self.disabled: frozenset[str] = frozenset()  #: killed modules and disabled levels
        self._sources: dict[str, "SourceFile"] = {}  # the checked files' text, for later diagnostics
        self._shown: tuple[str, str] | None = None  # (scratch file, shown name) of a circuit given as text

    # ------------------------------------------------------------ what it is
    @property
    def name(self) -> str:
        return self.ir.name

    @property
    def clock_hz(self) -> float:
        return float(self.ir.clock_hz)

    @property
    def params(self) -> dict[str, int]:
        """Every parameter's value (durations in ticks), overrides applied."""
        return dict(self.ir.param_values)

    @property
    def sensors(self) -> list[str]:
        """The sensor fields a stimulus sets (a record's fields as ``sensor.field``)."""
        from .interface_of import interface
        from .runtime.stimulus import fields_of
        return list(fields_of(interface(self.ir)))

    @property
    def actuators(self) -> list[str]:
        return sorted(self.ir.actuators)

    @property
    def info(self) -> "CircuitInfo":
        """Levels, modules, chains, sensors, actuators, parameters (``herbertc info``)."""
        from .info import describe
        return describe(self.ir)

    def diagram(self, level: str | None = None, actuator: str | None = None, agents: bool = False) -> "Diagram":
        """The subsumption diagram (``herbertc diagram``): shown inline in Jupyter,
        ``.save("hand.svg")``.  ``level``/``actuator`` draw one part; ``agents`` every
        agent of a space table."""
        from .diagram import circuit_dot
        from .diagram.figure import Diagram
        from .suggest import did_you_mean
        for value, pool, what in ((level, list(self.ir.levels), "level"), (actuator, list(self.ir.actuators), "actuator")):
            if value is not None and value not in pool:
                raise KeyError(f"the circuit has no {what} '{value}'; {did_you_mean(value, pool, what)}")
        return Diagram(circuit_dot(self.ir, level, actuator, agents), self.name)

    def python_source(self) -> str:
        """The standalone Python module ``herbertc compile --backend py`` writes."""
        self._require_modules()
        from .backend_py.emit import emit_python
        from .lower import lower
        return emit_python(lower(self.ir), [Path(f).name for f in self.ir.files[-1:]])

    def write_c(self, directory: str | os.PathLike, standalone: bool = False) -> list[str]:
        """Write NAME.h and NAME.c (and main.c if ``standalone``) into ``directory``."""
        self._require_modules()
        from .backend_c.emit import write_c
        from .lower import lower
        return [str(p) for p in write_c(lower(self.ir), os.fspath(directory), standalone=standalone,
                                        sources=[Path(f).name for f in self.ir.files[-1:]])]

    # ------------------------------------------------------------ running it
    def _require_modules(self) -> None:
        """A device file (sensors, actuators and types only, for circuits to import:
        docs/language.md, "Composing a robot") checks alone but has nothing to run."""
        if self.ir.modules:
            return
        import re
        from .diagnostics import Diagnostics
        from .source import SourceFile, Span
        root = self.ir.names.root or (self.ir.files[-1] if self.ir.files else "<circuit>")
        try:
            text = Path(root).read_text(encoding="utf-8")
        except OSError:
            text = ""
        m = re.search(r"^[ \t]*circuit[ \t]+(\w+)", text, re.M)
        line = text.count("\n", 0, m.start(1)) + 1 if m else 1
        col = m.start(1) - (text.rfind("\n", 0, m.start(1)) + 1) + 1 if m else 1
        diags = Diagnostics()
        diags.add_source(SourceFile(root, text))
        diags.error("E0410", f"circuit '{self.name}' has no modules: nothing drives its actuators, so there is "
                    "nothing to compile or simulate",
                    Span(root, line, col, line, col + len(m.group(1)) if m else col + 1),
                    help="a device file is imported by the circuits that use it (`import \"devices/herbert.hb\"`); "
                         "`herbertc check` and `herbertc info` take it alone")
        raise CircuitError(_problems(diags), diags.render(), 1)

    # ------------------------------------------------------------ running it
    def controller(self, backend: str = "py", hardware: Any = None):
        """A fresh controller (runtime/backends.py): ``reset()``, ``step(inputs) ->
        {actuator: code}``, ``probe()`` -> every traced wire.  ``hardware``: a
        ``herbertc.hardware.sim.HardwareConfig`` runs the levels on their boards (§2.3;
        on the boards' C firmware with backend ``"c"``, else on the reference semantics)."""
        if backend not in BACKENDS:
            raise ValueError(f"backend {backend!r}: choose one of {', '.join(BACKENDS)}")
        self._require_modules()
        if hardware is not None:
            from .hardware.sim import HardwareController, engine_for
            return HardwareController(self.ir, hardware, self.ir.param_values, set(self.disabled),
                                      engine=engine_for(backend))
        from .runtime.backends import make_controller
        return make_controller(self.ir, backend, self.ir.param_values, self.disabled)

    def stimulus(self, stimulus: Any) -> "Stimulus":
        """A stimulus (runtime/stimulus.py) from what :meth:`simulate` accepts."""
        from .interface_of import interface
        from .runtime import stimulus as S
        iface = interface(self.ir)
        if isinstance(stimulus, S.Stimulus):
            return stimulus
        if isinstance(stimulus, (str, os.PathLike)):
            return S.load_stimulus(os.fspath(stimulus), iface)
        if isinstance(stimulus, Mapping) and "phase" in stimulus and len(stimulus) == 1:
            return S.from_phases(list(stimulus["phase"]), iface)
        if isinstance(stimulus, Sequence) and all(isinstance(p, Mapping) for p in stimulus):
            return S.from_phases(list(stimulus), iface)
        if hasattr(stimulus, "columns") and hasattr(stimulus, "__getitem__"):  # a DataFrame
            return S.from_columns({str(k): _ints(stimulus[k]) for k in stimulus.columns}, iface, "<DataFrame>")
        if isinstance(stimulus, Mapping):
            if all(isinstance(v, Mapping) for v in stimulus.values()):  # {phase name: table}
                return S.from_phases([{"name": k, **v} for k, v in stimulus.items()], iface)
            return S.from_columns({str(k): _ints(v) for k, v in stimulus.items()}, iface)
        raise TypeError("a stimulus is a .toml/.csv path, a list or dict of phases, or a dict/DataFrame of "
                        f"per-tick sensor values, not {type(stimulus).__name__}")

    def simulate(self, stimulus: Any, *, ticks: int | None = None, backend: str = "py", trace: bool = True,
                 hardware: Any = None) -> "Run":
        """Run the circuit tick by tick against scripted sensor values (``herbertc simulate``).

        Args:
            stimulus: a ``.toml`` (phases) or ``.csv`` (``tick,SENSOR,...``) path; a list of
                phase dicts (``{"name": ..., "duration": "2 s", "slope": 20}``) or a dict
                ``{phase name: {...}}``; or a dict or pandas DataFrame of per-tick sensor
                values (``{"beam": [0, 0, 1, ...]}``, numpy arrays welcome).
            ticks: how many ticks (default: the stimulus' length).
            backend: ``"py"`` (generated Python), ``"c"`` (generated C, needs a C
                compiler) or ``"ref"`` (the reference evaluator); all give the same trace.
            trace: keep every wire of every tick (False: only the final commands).
            hardware: a ``herbertc.hardware.sim.HardwareConfig``: the levels on boards
                with their own clocks and serial links (docs/multiprocessor.md); the
                trace gains a ``link:LINE`` column per serial line.

        Returns:
            The :class:`~herbertc.run.Run`.
        """
        from .run import Run
        stim = self.stimulus(stimulus)
        n = ticks if ticks is not None else _length(stim, stimulus)
        if n < 0:
            raise ValueError(f"ticks={n}: give 0 or more")
        from .runtime.stimulus_run import run_stimulus
        ctl = self.controller(backend, hardware)
        final, rows = run_stimulus(ctl, stim, n, trace)  # C: in blocks of ticks, one call each
        return Run(self, backend, ctl.columns, rows if trace else None, n, final, stim)

    def run_world(self, scenario: Any, *, seconds: float | None = None, seed: int | None = None,
                  robot: str | os.PathLike | None = None, backend: str = "py",
                  max_ticks: int | None = None, keep_scans: bool = False, trace: bool = True,
                  start: tuple[float, float, float] | None = None, hardware: Any = None,
                  trajectory: bool = True) -> "WorldRun":
        """Let the circuit drive the simulated robot (``herbertc simulate --world``).

        Args:
            scenario: a scenario ``.toml`` path (world/scenarios/) or a loaded
                ``herbertc.world.scenario.Scenario``.
            seconds: simulated time (default: the scenario's duration).
            seed: overrides the scenario's seed (same seed, same bytes).
            robot: a binding ``.toml`` (which device drives each sensor and actuator;
                default: Herbert's).
            backend: as in :meth:`simulate`.
            max_ticks: refuse (``UsageError``) a run longer than this many ticks.
            keep_scans: keep every laser-striper sweep (memory), for the striper panel
                of :meth:`~herbertc.WorldRun.to_html`'s page.
            trace: keep every wire of every tick (False: the trajectory only, in
                constant memory for the controller).
            hardware: as in :meth:`simulate` (the boards drive the robot).
            trajectory: keep the trajectory, one row per tick (False: no ``x``/``y``/
                ``trajectory(...)``, no map, animation or page; with ``trace=False`` too,
                the run needs constant memory however long it is).
            start: (x m, y m, heading rad CCW from east) replacing the scenario's start
                pose, checked as the scenario's own is (inside the walls, clear of every
                solid; ``UsageError`` otherwise).

        Returns:
            The :class:`~herbertc.run.WorldRun`: every wire as in :meth:`simulate`, the
            trajectory, contacts.
        """
        from .run import WorldRun
        from .runtime.cosim import run
        from .runtime.world_run import WorldController
        from .world.scenario import Scenario, load_scenario
        if backend not in BACKENDS:
            raise ValueError(f"backend {backend!r}: choose one of {', '.join(BACKENDS)}")
        if isinstance(scenario, Scenario):
            if seed is not None:
                raise ValueError("pass the seed to load_scenario when giving a Scenario")
            sc, where = scenario, scenario.path
        else:
            sc, where = load_scenario(os.fspath(scenario), seed), os.fspath(scenario)
        if start is not None:
            _place_start(sc, start, where)
        duration = seconds if seconds is not None else sc.duration
        n = round(duration * self.clock_hz)
        if max_ticks is not None and n > max_ticks:
            from .errors import run_too_long
            what = f"--seconds {seconds:g}" if seconds is not None else f"{where} (its duration)"
            raise run_too_long(what, n, self.clock_hz, max_ticks)
        impl = self.controller(backend, hardware) if hardware is not None else None
        ctl = WorldController(self.ir, backend, set(self.disabled), keep_rows=trace, impl=impl)
        rob = os.fspath(robot) if robot is not None else None
        res = run(sc, ctl, binding=rob, robot=rob, duration=seconds, keep_scans=keep_scans, keep_rows=trajectory)
        return WorldRun(self, backend, ctl.columns, ctl.rows if trace else None, res.ticks, None, sc, res, where)

    def __repr__(self) -> str:
        return f"<Circuit {self.name}: {len(self.ir.modules)} modules, {self.clock_hz:g} Hz>"


def _place_start(sc, start: tuple[float, float, float], where: str) -> None:
    """Move the scenario's start pose (and a home that follows it) to `start`, refused
    where the robot could not stand (`simulate --world --start`)."""
    from .errors import UsageError
    from .world.scenario import Pose, start_problem
    pose = Pose(*start)
    problem = start_problem(sc, pose)
    if problem:
        raise UsageError(f"--start: {problem} in {where}\n  help: pick free floor inside the walls "
                         "(herbertc plot draws the map)")
    if sc.home == sc.start:  # no home of its own: it follows the start
        sc.home = pose
    sc.start = pose


def _ints(values) -> list[int]:
    tolist = getattr(values, "tolist", None)  # numpy arrays, pandas Series: plain ints
    vals = tolist() if tolist is not None else list(values)
    return [int(v) if isinstance(v, bool) else v for v in vals]


def _length(stim: "Stimulus", source: Any) -> int:
    if stim.phases or stim.path.endswith(".csv"):
        return stim.length
    if hasattr(source, "columns"):
        return len(source)
    if isinstance(source, Mapping) and source:
        return len(next(iter(source.values())))
    return stim.length
