"""What an experiment is, and the registry of them.

An experiment is a named entry: how a trial's world is generated from its seed (a
scenario file and the seed it is loaded with), the circuit and its run length, the
measures taken from a trial's run, the success predicate over those measures, and the
paper's figure with its trial count.  Entries live in topic modules listed in
ENTRY_MODULES, each calling `register` at import; the arm, vision and whole-creature
issues add their module to that list.  An entry whose trial is not a world run (an arm
on a bench, a striper image) gives its own `trial` function.
"""
from __future__ import annotations

import difflib
import importlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

from herbertc.errors import UserError

# Topic modules that register experiments (importing one registers its entries).
ENTRY_MODULES = ("herbertc.experiment.navigation", "herbertc.experiment.generated", "herbertc.experiment.arm",
                 "herbertc.experiment.vision", "herbertc.experiment.hardware", "herbertc.experiment.creature")

Measures = Mapping[str, float | int | None]


@dataclass(frozen=True)
class Paper:
    """The report's figure: `successes` of `trials` (None: the report states it without a count)."""

    trials: int | None   # None: the report gives no trial count
    successes: int | None
    claim: str      # what counts as a success, in the report's words
    source: str     # section and figure
    quote: str      # the sentence it comes from, verbatim

    @property
    def rate(self) -> float | None:
        return None if self.successes is None or not self.trials else self.successes / self.trials

    def as_json(self) -> dict[str, Any]:
        return {"trials": self.trials, "successes": self.successes, "rate": self.rate, "claim": self.claim,
                "source": self.source, "quote": self.quote}


@dataclass(frozen=True)
class Variant:
    """What a command changes about an experiment: -P overrides, killed modules, disabled
    levels, run length.  Part of a stored trial's key."""

    params: tuple[tuple[str, str], ...] = ()
    kill: tuple[str, ...] = ()
    disable_level: tuple[str, ...] = ()
    seconds: float | None = None

    @staticmethod
    def make(params: Mapping[str, str] | None = None, kill=(), disable_level=(), seconds=None) -> "Variant":
        return Variant(tuple(sorted((params or {}).items())), tuple(sorted(set(kill))),
                       tuple(sorted(set(disable_level))), None if seconds is None else float(seconds))

    def key(self) -> str:
        """Canonical JSON (the store's `params` column)."""
        import json
        return json.dumps({"P": dict(self.params), "kill": list(self.kill), "disable_level": list(self.disable_level),
                           "seconds": self.seconds}, sort_keys=True, separators=(",", ":"))

    @staticmethod
    def from_key(text: str) -> "Variant":
        import json
        d = json.loads(text)
        return Variant.make(d["P"], d["kill"], d["disable_level"], d["seconds"])

    def label(self) -> str:
        parts = [f"-P {k}={v}" for k, v in self.params] + [f"--kill {m}" for m in self.kill] \
            + [f"--disable-level {lv}" for lv in self.disable_level]
        if self.seconds is not None:
            parts.append(f"--seconds {self.seconds:g}")
        return " ".join(parts) or "as committed"


@dataclass(frozen=True)
class Experiment:
    name: str
    title: str
    circuit: str                     # path relative to the repository (circuits/...)
    scenario: str | None             # a world scenario under world/scenarios (None: a custom trial)
    measure: Callable[[Any], dict]   # a trial's run -> its measures
    success: Callable[[Measures], bool]
    main_measure: str                # the measure the report and ablation tables show
    worse: str                       # "higher" or "lower": which way main_measure gets worse
    paper: Paper
    seconds: float | None = None     # run length (None: the scenario's duration)
    description: str = ""
    trial: Callable[..., Any] | None = None  # custom trial(exp, seed, variant, backend) -> run (default: a world run)
    indexed: bool = False  # the custom trial also takes the trial's index i (-1 for an explicit --seeds seed)
    units: Mapping[str, str] = field(default_factory=dict)  # measure -> unit, for tables
    # -P names the custom trial takes for its world model rather than the circuit
    # (name -> its parser: text -> value, ValueError with a hint for a bad one); the trial
    # splits them off (`circuit_params`)
    world_params: Mapping[str, Callable[[str], Any]] = field(default_factory=dict)
    # the entry whose trial seeds (S, NAME, i) this one draws (None: its own name): a
    # variant of another entry's trial paired with it world for world (grope-hw-*: grope's)
    seeds_of: str | None = None

    def circuit_params(self, params: tuple[tuple[str, str], ...]) -> tuple[tuple[str, str], ...]:
        """`params` without the world's (what the circuit is compiled with)."""
        return tuple((k, v) for k, v in params if k not in self.world_params)


_REGISTRY: dict[str, Experiment] = {}
_loaded = False


def register(exp: Experiment) -> Experiment:
    if exp.name in _REGISTRY and _REGISTRY[exp.name] is not exp:
        raise ValueError(f"experiment {exp.name!r} registered twice")
    if exp.worse not in ("higher", "lower"):
        raise ValueError(f"{exp.name}: worse must be 'higher' or 'lower'")
    _REGISTRY[exp.name] = exp
    return exp


def _load() -> None:
    global _loaded
    if not _loaded:
        for mod in ENTRY_MODULES:
            importlib.import_module(mod)
        _loaded = True


def names() -> list[str]:
    _load()
    return list(_REGISTRY)


def get(name: str) -> Experiment:
    _load()
    exp = _REGISTRY.get(name)
    if exp is None:
        close = difflib.get_close_matches(name, list(_REGISTRY), n=1)
        raise UserError(None, f"no experiment named '{name}'",
                        hint=f"did you mean '{close[0]}'?" if close else
                        f"experiments: {', '.join(_REGISTRY)} (`herbertc experiment list`)")
    return exp


def repo_root() -> Path:
    """The checkout the package runs from (circuits/ sits next to herbertc/)."""
    return Path(__file__).resolve().parents[2]


def circuit_path(exp: Experiment) -> Path:
    p = repo_root() / exp.circuit
    if not p.exists():
        raise UserError(None, f"experiment {exp.name}: circuit {exp.circuit} not found under {repo_root()}",
                        hint="run herbertc from a checkout of the repository (pip install -e .)")
    return p


def scenarios_dir() -> Path:
    """The installed world/scenarios directory."""
    import herbertc.world as world
    return Path(world.__file__).resolve().parent / "scenarios"


def scenario_path(exp: Experiment) -> Path:
    return scenarios_dir() / str(exp.scenario)
