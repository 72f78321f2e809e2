"""docs/arm.md's figures from a store of grope trials: the fingertip paths of figure 3-14
(the first 10 trials on the nominal environment) and the first trial of each environment
with the module driving the arm marked along the path (figures 3-14..3-16), side views
through the arm's plane; and the kill table of a store of `--kill` runs.

    python -m herbertc.experiment.arm_figures STORE docs/figures [--tuned-store STORE] [--kill-store STORE]
"""
from __future__ import annotations

import argparse
import csv
import json
import sqlite3
import sys
from pathlib import Path

import numpy as np

from herbertc.world.arm import ArmGeometry
from herbertc.world.solids import INCH
from herbertc.world.workspace import BODY_RADIUS, slab_extent, world_to_arm

from . import arm

# a colour per arm module (figure 3-8's 14), for the marked paths
MODULE_COLOURS = {
    "egypt": "#999999", "over": "#d62728", "extend": "#ff7f0e", "back": "#8c564b", "stop": "#000000",
    "descend": "#1f77b4", "diagonal": "#17becf", "bounce": "#2ca02c", "surface": "#98df8a", "uncrash": "#9467bd",
    "engarde": "#e377c2", "home": "#bcbd22", "hoist": "#7f7f7f", "edge": "#c49c94",
}


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def side_view(ax, sc, can_uw: tuple[float, float] | None = None) -> None:
    """The scene cut by the arm's plane (inches): supports and boxes, the can where it
    starts, the logical workspace (dashed) and AT-HOME."""
    from matplotlib.patches import Rectangle
    pose = (sc.start.x, sc.start.y, sc.start.heading)
    for s in sc.static_solids():
        if s.footprint is None or s.z_bottom > 45 * INCH:
            continue
        ext = slab_extent(pose, s, 0.05 * INCH)
        if ext is None:
            continue
        ax.add_patch(Rectangle((ext[0] / INCH, s.z_bottom / INCH), (ext[1] - ext[0]) / INCH,
                               (s.z_top - s.z_bottom) / INCH, color="#c8b89a" if "leg" not in s.kind else "#ddd"))
    for c in sc.cans[:1]:
        u, _ = world_to_arm(pose, c.at)
        ax.add_patch(Rectangle((u / INCH - 1.3, c.z_bottom / INCH), 2.6, 4.83, fill=False, color="tab:red", lw=1.2))
    g = ArmGeometry()
    (u0, u1), (z0, z1) = g.ws_u, g.ws_z
    ax.add_patch(Rectangle((u0 / INCH, z0 / INCH), (u1 - u0) / INCH, (z1 - z0) / INCH, fill=False, ls="--",
                           color="#666", lw=0.8))
    hu, hz = g.home
    ax.add_patch(Rectangle((hu / INCH - 2, hz / INCH - 2), 4, 4, fill=False, color="#666", lw=0.8))
    ax.set_xlim(0, 34)
    ax.set_ylim(20, 42)
    ax.set_aspect("equal")
    ax.set_xlabel("beyond the body's front edge (in)")
    ax.set_ylabel("height (in)")


def stored_trials(store: str, name: str, kill: str | None = None) -> list[dict]:
    """The store's trials of experiment `name` (as committed, or with module `kill` killed):
    seed, index, success, measures, trajectory file; the latest code version's, by index."""
    db = sqlite3.connect(store)
    out = []
    for trial_i, seed, base, ok, measures, params, files, code in db.execute(
            "SELECT trial, seed, base_seed, success, measures, params, files, code_version FROM trials "
            "WHERE experiment = ?", (name,)):
        v = json.loads(params)
        if v["kill"] != ([kill] if kill else []) or v["disable_level"] or arm.default_world(v["P"]):
            continue
        out.append({"name": name, "i": trial_i, "seed": seed, "base": base, "success": bool(ok), "m": json.loads(measures),
                    "file": json.loads(files).get("trajectory"), "code": code, "seconds": v["seconds"]})
    return sorted(out, key=lambda r: r["i"])


def run_of_csv(path: str, env: str) -> arm.ArmRun:
    """An ArmRun from a trial's trajectory CSV (the cosim's columns)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))

    def col(k: str) -> np.ndarray:
        return np.array([float(r[k]) for r in rows])

    t, x, y, h = col("time_s"), col("x_m"), col("y_m"), np.radians(col("heading_deg"))
    u = (col("tip_x_m") - x) * np.cos(h) + (col("tip_y_m") - y) * np.sin(h) - BODY_RADIUS
    return arm.ArmRun(env, None, t, u, col("tip_z_m"), np.array([r["holding"] != "-" for r in rows]),
                      np.degrees(h), np.array([r.get("driver_rotate") == "twist" for r in rows]),
                      [r["driver_arm"] for r in rows], True, "")


def composite(out: Path, trials: list[dict]) -> None:
    """Figure 3-14: the nominal environment's trials, one fingertip path each."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 5))
    for tr in trials:
        r = run_of_csv(tr["file"], "arm-nominal.toml")
        ax.plot(r.u / INCH, r.z / INCH, lw=0.8, color="tab:green" if tr["success"] else "tab:red", alpha=0.8)
        u, _ = arm.can_place("arm-nominal.toml", tr["seed"], None)
        ax.plot([u, u], [28, 32.83], color="tab:red", lw=0.6, alpha=0.5)
    side_view(ax, arm.placed_scenario("arm-nominal.toml", trials[0]["seed"]))
    ok = sum(tr["success"] for tr in trials)
    ax.set_title(f"figure 3-14: {len(trials)} grope trials on the nominal environment ({ok} retrieved; green), "
                 "fingertip paths\ncan centres varied 17-24.5\" (red ticks; the box: the first trial's can)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def marked(out: Path, trials: list[dict]) -> None:
    """One trial of each environment, the path coloured by the module driving the arm."""
    plt = _plt()
    placed = trials[0]["name"] == "grope-placed"
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    for ax, env, tr in zip(axes, arm.ENVIRONMENTS, trials):
        r = run_of_csv(tr["file"], env)
        side_view(ax, arm.placed_scenario(env, tr["seed"], None, arm.PLACED_RANGE_IN if placed else arm.CAN_RANGE_IN))
        d = r.driver_arm
        for j in range(1, len(d)):
            ax.plot(r.u[j - 1:j + 1] / INCH, r.z[j - 1:j + 1] / INCH, color=MODULE_COLOURS.get(d[j], "#999"), lw=1.6)
        parked = tr["m"]["parked_s"]
        ax.set_title(f"{env} ({tr['name']} trial {tr['i']}): " + (f"retrieved, parked at {parked:.0f} s" if parked else
                                                    "not retrieved"), fontsize=9)
    from matplotlib.lines import Line2D
    names = list(MODULE_COLOURS)
    fig.legend([Line2D([], [], color=MODULE_COLOURS[n], lw=2) for n in names], names, loc="lower center", ncol=14,
               fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(out, dpi=100)
    plt.close(fig)


KILLABLE = ("egypt", "over", "extend", "back", "stop", "descend", "diagonal", "bounce", "surface", "uncrash",
            "engarde", "home", "hoist", "edge", "freeze", "limp", "twist", "quench")


def kill_table(store: str) -> str:
    """Markdown: per killed module, each experiment's successes / trials in the store and
    the failures' causes; the intact row over the same trial indices as the killed ones."""
    lines = ["| module killed | swivel | grope | failures (swivel; grope) |", "|---|---:|---:|---|"]
    killed = {name: {r["i"] for m in KILLABLE for r in stored_trials(store, name, m)} for name in ("swivel", "grope")}
    for m in (None, *KILLABLE):
        cells, causes = [], []
        for name in ("swivel", "grope"):
            rows = [r for r in stored_trials(store, name, m) if m or r["i"] in killed[name]]
            cells.append(f"{sum(r['success'] for r in rows)}/{len(rows)}" if rows else "not measured")
            causes.append(", ".join(_cause(r["m"]) for r in rows if not r["success"]) or "–")
        lines.append(f"| {m or '(none: intact)'} | {cells[0]} | {cells[1]} | {causes[0]}; {causes[1]} |")
    return "\n".join(lines) + "\n"


def _cause(m: dict) -> str:
    if m["knocked"]:
        return "knocked over"
    if not m["grasped"]:
        return "never grasped"
    if not m["held_end"]:
        return "dropped"
    return "not parked"


def _rate(rows: list[dict]) -> str:
    from .stats import wilson
    if not rows:
        return "–"
    k, n = sum(r["success"] for r in rows), len(rows)
    lo, hi = wilson(k, n)
    return f"{k}/{n} ({k / n:.0%}; 95% {lo:.0%}–{hi:.0%})"


def _measured(rows: list[dict]) -> str:
    """The rate and the base seeds it was measured with."""
    return f"{_rate(rows)} (seed {', '.join(str(b) for b in sorted({r['base'] for r in rows}))})" if rows else "–"


def tables(store: str, tuned: str | None = None) -> str:
    """Markdown: the paper beside the measured figures (the held-out `store`, and the
    `tuned` store's seeds if given), per offset and per environment with the failure
    causes (held out)."""
    sw, gr = stored_trials(store, "swivel"), stored_trials(store, "grope")
    out = []
    for name, rows, paper in (("swivel", sw, "36/40 (90%)"), ("grope", gr, "27/30 (90%)")):
        t = stored_trials(tuned, name) if tuned else []
        out.append(f"| {name} | {paper} | " + (f"{_measured(t)} | " if tuned else "") + f"{_measured(rows)} |")
    head = ["| experiment | TR 1151 | " + ("tuned on | " if tuned else "") + "held out |",
            "|---|---:|" + ("---:|" if tuned else "") + "---:|"]
    text = "\n".join(head + out) + "\n\n"
    if sw:
        text += "| swivel offset | successes | turns per trial (0/1/2+) | failures |\n|---:|---:|---|---|\n"
        for off in arm.SWIVEL_OFFSETS_IN:
            rs = [r for r in sw if r["m"]["offset_in"] == off]
            turns = [r["m"]["turns"] for r in rs]
            fails = ", ".join(_cause(r["m"]) for r in rs if not r["success"]) or "–"
            text += (f"| {off:+.1f}\" | {sum(r['success'] for r in rs)}/{len(rs)} | "
                     f"{turns.count(0)}/{turns.count(1)}/{sum(t >= 2 for t in turns)} | {fails} |\n")
        ok = [r for r in sw if r["success"]]
        text += (f"\nSecond turns: {sum(r['m']['turns'] >= 2 for r in ok)} of {len(ok)} successes "
                 f"(TR 1151: 25%); successes with no turn at all: {sum(r['m']['turns'] == 0 for r in ok)}.\n\n")
    if gr:
        text += "| grope environment | successes | parked at (s): min / median / max | failures |\n|---|---:|---|---|\n"
        for e, env in enumerate(arm.ENVIRONMENTS):
            rs = [r for r in gr if r["m"]["env"] == e]
            ts = sorted(r["m"]["parked_s"] for r in rs if r["m"]["parked_s"] is not None)
            when = f"{ts[0]:.0f} / {ts[len(ts) // 2]:.0f} / {ts[-1]:.0f}" if ts else "–"
            causes = [_cause(r["m"]) for r in rs if not r["success"]]
            fails = ", ".join(f"{c} {causes.count(c)}" for c in sorted(set(causes))) or "–"
            text += f"| {env} | {sum(r['success'] for r in rs)}/{len(rs)} | {when} | {fails} |\n"
    return text


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m herbertc.experiment.arm_figures", description=__doc__.splitlines()[0])
    ap.add_argument("store", help="the results store of `herbertc experiment run grope` (with trajectory files)")
    ap.add_argument("outdir")
    ap.add_argument("--kill-store", metavar="STORE", help="also print the kill table of this store (markdown)")
    ap.add_argument("--tuned-store", metavar="STORE", help="a store of the seeds tuned on, for the summary table")
    ap.add_argument("--marked", default="grope", metavar="NAME",
                    help="the experiment whose first trial per environment is drawn marked (default grope)")
    a = ap.parse_args(argv)
    out = Path(a.outdir)
    out.mkdir(parents=True, exist_ok=True)
    grope = [r for r in stored_trials(a.store, "grope") if r["file"] and Path(r["file"]).exists()]
    nominal = [r for r in grope if r["m"]["env"] == 0][:10]
    if not nominal:
        raise SystemExit(f"{a.store}: no grope trials with trajectory files (run without --no-files)")
    composite(out / "arm-composite.png", nominal)
    pool = grope if a.marked == "grope" else [r for r in stored_trials(a.store, a.marked)
                                              if r["file"] and Path(r["file"]).exists()]
    firsts = [next(r for r in pool if r["m"]["env"] == k) for k in range(3)]
    marked(out / "arm-environments.png", firsts)
    print(f"{out / 'arm-composite.png'}: {sum(r['success'] for r in nominal)}/{len(nominal)} retrieved; "
          f"{out / 'arm-environments.png'}: trials {[r['i'] for r in firsts]}")
    print(tables(a.store, a.tuned_store))
    if a.kill_store:
        print(kill_table(a.kill_store))
    return 0


if __name__ == "__main__":
    sys.exit(main())
