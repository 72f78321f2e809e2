"""docs/arm.md's figures: the fingertip paths of figure 3-14 (a composite of runs on the
nominal environment) and one run of each environment with the module driving the arm
marked along the path (figures 3-14..3-16), side views through the arm's plane.

    python -m herbertc.experiment.arm_figures docs/figures [--runs 10] [--seed 0] [--backend py]

runs the trials itself (the grope experiment's placement: trial i's seed from (S, grope, i)).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from herbertc.world.arm import ArmGeometry
from herbertc.world.solids import INCH
from herbertc.world.workspace import _clip_slab, world_to_arm

from . import arm, registry, trial
from .seeding import trial_seed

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
        ext = _clip_slab(np.array([world_to_arm(pose, p) for p in s.footprint]), 0.05 * INCH)
        if ext is None or ext[1] < 0 or ext[0] > 40 * INCH:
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


def run_one(env: str, seed: int, backend: str):
    exp = registry.get("grope")
    path = str(registry.circuit_path(exp))
    ctl = trial._controller(path, (), frozenset(), backend)
    from herbertc.runtime.cosim import run
    sc = arm.placed_scenario(env, seed)
    r = run(sc, ctl, duration=exp.seconds, progress=False)
    return sc, arm.arm_run_of(r, env, None)


def composite(out: Path, runs: int, base: int, backend: str) -> list[dict]:
    """Figure 3-14: `runs` grope placements on the nominal environment, one path each."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 5))
    sc0 = None
    results = []
    for i in range(runs):
        seed = trial_seed(base, "grope", 3 * i)  # grope's nominal trials are i = 0, 3, 6, ...
        sc, r = run_one("arm-nominal.toml", seed, backend)
        sc0 = sc0 or sc
        m = arm.arm_measures(r)
        results.append(m)
        ax.plot(r.u / INCH, r.z / INCH, lw=0.8, color="tab:green" if arm.retrieved(m) else "tab:red", alpha=0.8)
        ax.plot([arm.can_place("arm-nominal.toml", seed, None)[0]] * 2, [28, 32.83], color="tab:red", lw=0.6,
                alpha=0.5)
    assert sc0 is not None
    side_view(ax, sc0)
    ok = sum(arm.retrieved(m) for m in results)
    ax.set_title(f"figure 3-14: {runs} runs on the nominal environment ({ok} retrieved), fingertip paths\n"
                 "can centres varied 17-24.5\" (red ticks; the box is trial 0's can)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return results


def marked(out: Path, base: int, backend: str) -> None:
    """One run of each environment, the path coloured by the module driving the arm."""
    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    for k, (ax, env) in enumerate(zip(axes, arm.ENVIRONMENTS)):
        seed = trial_seed(base, "grope", k)
        sc, r = run_one(env, seed, backend)
        side_view(ax, sc)
        d = r.driver_arm
        for j in range(1, len(d)):
            ax.plot(r.u[j - 1:j + 1] / INCH, r.z[j - 1:j + 1] / INCH, color=MODULE_COLOURS.get(d[j], "#999"), lw=1.6)
        m = arm.arm_measures(r)
        ax.set_title(f"{env}: {'retrieved at %.0f s' % m['parked_s'] if m['parked_s'] else 'not retrieved'}",
                     fontsize=9)
    used = sorted({d for ax in axes for d in MODULE_COLOURS})
    from matplotlib.lines import Line2D
    fig.legend([Line2D([], [], color=MODULE_COLOURS[n], lw=2) for n in used], used, loc="lower center", ncol=14,
               fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(out, dpi=100)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m herbertc.experiment.arm_figures", description=__doc__.splitlines()[0])
    ap.add_argument("outdir")
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--backend", default="py", choices=["ref", "py", "c"])
    a = ap.parse_args(argv)
    out = Path(a.outdir)
    out.mkdir(parents=True, exist_ok=True)
    res = composite(out / "arm-composite.png", a.runs, a.seed, a.backend)
    print(f"arm-composite.png: {sum(arm.retrieved(m) for m in res)}/{len(res)} retrieved")
    marked(out / "arm-environments.png", a.seed, a.backend)
    print("arm-environments.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
