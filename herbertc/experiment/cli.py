"""`herbertc experiment list|run|report|ablate` (docs/experiments.md)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from herbertc.cli_args import output_path, positive_int, positive_seconds, seed
from herbertc.errors import UsageError, UserError

from .pages import WHICH
from .store import DEFAULT


def register(sub) -> None:
    p = sub.add_parser("experiment", help="the report's experiments: seeded trials, stored, reported")
    p.set_defaults(func=lambda a: _usage(p))
    esub = p.add_subparsers(dest="experiment_cmd", parser_class=type(p))

    q = esub.add_parser("list", help="the registered experiments with the paper's figures")
    q.set_defaults(func=cmd_list)

    q = esub.add_parser("run", help="run trials (only those missing from the store)")
    q.set_defaults(func=cmd_run)
    q.add_argument("names", nargs="+", metavar="NAME")
    _add_trial_flags(q)
    q.add_argument("-P", dest="params", action="append", default=[], metavar="NAME=VALUE|LO:HI:STEP",
                   help="override a parameter; a range LO:HI:STEP sweeps it (several -P multiply out)")
    q.add_argument("--grid", metavar="GRID.toml", help="sweep a TOML grid ([grid] NAME = [values] or \"LO:HI:STEP\")")
    q.add_argument("--kill", action="append", default=[], metavar="MODULE",
                   help="switch a module off (a space table's name: all its agents)")
    q.add_argument("--disable-level", action="append", default=[], metavar="LEVEL",
                   help="switch a level of competence off")

    q = esub.add_parser("ablate", help="the success rate with each module killed / each level disabled")
    q.set_defaults(func=cmd_ablate)
    q.add_argument("names", nargs=1, metavar="NAME")
    _add_trial_flags(q)
    q.add_argument("--kill-each", action="store_true", help="one variant per module (a space table counts once)")
    q.add_argument("--disable-each-level", action="store_true", help="one variant per level")
    q.add_argument("-o", dest="output", metavar="CHART.png", type=output_path(".png", ".svg", ".pdf"),
                   help="a bar chart of the success rates")
    q.add_argument("--markdown", metavar="FILE.md", type=output_path(".md"), help="the table as markdown")

    q = esub.add_parser("report", help="paper vs simulation, from the store (HTML and/or markdown)")
    q.set_defaults(func=cmd_report)
    q.add_argument("names", nargs="*", metavar="NAME", help="only these experiments (default: all stored)")
    q.add_argument("--store", default=DEFAULT, metavar="FILE", help=f"the results store (default: {DEFAULT})")
    q.add_argument("-o", dest="output", metavar="REPORT.html", type=output_path(".html"),
                   help="the HTML report (figures beside it)")
    q.add_argument("--markdown", metavar="FILE.md", type=output_path(".md"),
                   help="the paper-vs-simulation tables as markdown; a file with the generated-section "
                        "markers keeps everything outside them")
    q.add_argument("--pages", choices=WHICH, default="key",
                   help="HTML replay pages beside the report (herbertc view), made by running the trial again "
                        "and checked against its stored trajectory hash: none, key (the worst and a typical "
                        "trial, default) or all")


def _add_trial_flags(q: argparse.ArgumentParser) -> None:
    q.add_argument("--trials", type=positive_int, default=20, metavar="N", help="trials per experiment (default 20)")
    q.add_argument("--seed", type=seed, default=0, metavar="S", help="base seed S: trial i's seed derives from (S, NAME, i)")
    q.add_argument("--seconds", type=positive_seconds, metavar="T",
                   help="simulated seconds per trial (default: the experiment's)")
    q.add_argument("--store", default=DEFAULT, metavar="FILE", help=f"the results store (default: {DEFAULT})")
    q.add_argument("--fresh", action="store_true", help="drop the stored rows of these trials and run them all")
    q.add_argument("--workers", type=positive_int, metavar="K", help="local worker processes (default: one per core)")
    q.add_argument("--scheduler", metavar="ADDRESS", help="run on a Dask scheduler, e.g. tcp://host:8786")
    q.add_argument("--dask-local", type=positive_int, metavar="K",
                   help="run on a Dask LocalCluster of K worker processes")
    q.add_argument("--backend", choices=["ref", "py", "c"], help="(default: c when a C compiler is there, else py)")
    q.add_argument("--no-files", action="store_true", help="do not write each trial's trajectory CSV")
    q.add_argument("--quiet", action="store_true", help="no progress bar, no table")
    q.add_argument("--json", metavar="FILE.json", type=output_path(".json"),
                   help="write the summary as JSON (docs/experiments.md)")


def _usage(p) -> int:
    raise UsageError("give a subcommand: list, run, report or ablate\n  help: run `herbertc experiment --help`")


# ------------------------------------------------------------------------------ list
def cmd_list(args) -> int:
    from . import registry
    rows = []
    for n in registry.names():
        e = registry.get(n)
        p = e.paper
        fig = (f"{p.successes}/{p.trials}" if p.successes is not None else
               f"stated, {p.trials} runs" if p.trials else "stated, no count")
        rows.append((n, e.title, fig, p.claim, p.source))
    w = [max(len(r[k]) for r in rows + [("name", "experiment", "paper", "claim", "source")]) for k in range(4)]
    print(f"{'name':<{w[0]}}  {'experiment':<{w[1]}}  {'paper':<{w[2]}}  {'claim':<{w[3]}}  source")
    for r in rows:
        print(f"{r[0]:<{w[0]}}  {r[1]:<{w[1]}}  {r[2]:<{w[2]}}  {r[3]:<{w[3]}}  {r[4]}")
    return 0


# ------------------------------------------------------------------------------ run
def _variants(args):
    from . import sweep
    from .registry import Variant
    if args.grid and args.params and any(":" in p.split("=", 1)[-1] for p in args.params):
        raise UserError(None, "give a range either with -P or in --grid, not both")
    try:
        points = sweep.grid_from_params(args.params) if args.params else [{}]
    except UserError as e:  # a -P range is a flag: a usage error
        raise UsageError(e.message + (f"\n  help: {e.hint}" if e.hint else "")) from None
    if args.grid:
        base = points[0] if len(points) == 1 else {}
        points = [{**base, **g} for g in sweep.grid_from_file(args.grid)]
    return [Variant.make(p, args.kill, args.disable_level, args.seconds) for p in points]


def _execute(args, names, variants, table: bool = True) -> tuple[int, list]:
    """Plan, run, store; the summary's figures.  Returns (exit status, figures)."""
    from . import runner
    from .store import Store
    from .summary import Figures, summary, write_json
    backend = args.backend or runner.default_backend()
    with Store(args.store) as store:
        files = None if args.no_files else str(Path(args.store).resolve().with_suffix(".files"))
        plans = runner.plan(store, names, variants, args.trials, args.seed, backend, args.fresh, files)
        missing = sum(len(p.missing) for p in plans)
        outcome = runner.Outcome(plans)
        if missing:
            ex = runner.make_executor(args.workers, args.scheduler, args.dask_local)
            try:
                if not args.quiet:
                    print(f"{missing} trial(s) to run on {ex.describe()} "
                          f"({sum(len(p.wanted) for p in plans) - missing} already stored)", file=sys.stderr)
                outcome = runner.execute(plans, store, ex, args.quiet)
            finally:
                ex.close()
        figs = []
        for p in plans:
            have = {r.seed: r for r in store.rows(p.key)}
            figs.append(Figures(p.exp, p.variant, [have[s.seed] for s in p.wanted if s.seed in have], p.ran))
    if args.json:
        write_json(args.json, summary(figs, outcome.interrupted))
    if table and not args.quiet:
        _print_table(figs)
    if outcome.interrupted:
        done = sum(f.trials for f in figs)
        print(f"interrupted: {done} of {sum(len(p.wanted) for p in plans)} trials stored in {args.store}; "
              "rerun the same command to run the rest", file=sys.stderr)
        return 130, figs
    return 0, figs


def _print_table(figs) -> None:
    from .report import fmt_rate, paper_cell
    for f in figs:
        lo, hi = f.ci95
        comp = f.compatibility()
        verdict = "" if comp is None else ("  compatible with the paper" if comp[0] else "  NOT compatible with the paper")
        print(f"{f.exp.name} [{f.variant.label()}]: {f.successes}/{f.trials} {fmt_rate(f.rate)} "
              f"(95% {lo:.0%}–{hi:.0%}); paper {paper_cell(f.exp.paper)}{verdict}; "
              f"median {f.exp.main_measure} {_num(f.medians().get(f.exp.main_measure))}; ran {f.ran}")


def _num(v) -> str:
    return "–" if v is None else f"{v:.3g}"


def cmd_run(args) -> int:
    return _execute(args, args.names, _variants(args))[0]


# ------------------------------------------------------------------------------ ablate
def cmd_ablate(args) -> int:
    from . import ablate
    if not (args.kill_each or args.disable_each_level):
        args.kill_each = args.disable_each_level = True
    name = args.names[0]
    from .runner import check_names
    check_names([name])
    variants = ablate.variants(name, args.kill_each, args.disable_each_level, args.seconds)
    status, figs = _execute(args, [name], variants, table=False)
    table = ablate.table(figs)
    if not args.quiet:
        print(table.text())
    if args.markdown:
        from herbertc.outputs import atomic_write
        atomic_write(args.markdown, table.markdown())
    if args.output:
        table.chart(args.output)
    return status


# ------------------------------------------------------------------------------ report
def cmd_report(args) -> int:
    from . import report
    from .store import Store
    if not Path(args.store).exists():
        raise UserError(args.store, "no such store", hint="run `herbertc experiment run NAME...` first, "
                        "or give --store FILE")
    from .runner import check_names
    check_names(args.names)
    if not args.output and not args.markdown:
        args.output = "report.html"
    with Store(args.store) as store:
        rep = report.build(store, args.names)
    if args.output:
        rep.write_html(args.output, args.pages)
        print(f"wrote {args.output}")
    if args.markdown:
        rep.write_markdown(args.markdown)
        print(f"wrote {args.markdown}")
    return 0
