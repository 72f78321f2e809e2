"""The shape of the generated step that its speed depends on (issue 16 item 8,
bench/cinstr.py): no registers for a one-tick actuator expiry, and NAME_tick inlined
into NAME_run so that the multi-step loop neither stores nor spills the wires.
That the traces stay those of the reference evaluator is test_differential's and
test_backend_c's job; these tests fail when the shape regresses."""
from __future__ import annotations

import re
import subprocess

import pytest

from herbertc.backend_c.build import SIM_FLAGS, find_compiler
from herbertc.backend_c.emit import generate
from herbertc.backend_c.names import c_prefix
from herbertc.lower import lower
from helpers import compile_path, compile_text
from strategies import HAVE_CC, REPO

SRC = """circuit holds
clock 10 Hz
sensor a : bit
sensor b : bit
type D = enum { stop, go }
actuator m : D idle stop expire %(expire)s
module low -> m {
  when a
  output go
}
module high -> m {
  when b
  output stop
}
m <- high > low%(hold)s
"""


def _state(hold: str, expire: str, idle: str = "stop") -> set[str]:
    c = compile_text((SRC % {"hold": hold, "expire": expire}).replace("idle stop", f"idle {idle}"), "holds")
    return {s.name for s in lower(c).state}


def test_one_tick_expiry_makes_no_actuator_registers():
    one = _state("", "100 ms")  # one tick at 10 Hz
    assert not {n for n in one if n.endswith("_m")}, one
    # nodes keep theirs: without them a long suppressor chain (herbert.hb's approach[i][j])
    # becomes one transparent boolean chain that gcc -O2 took 40x longer to compile
    assert {"n0_since0", "n0_last0"} <= one, one
    two = _state(" hold 200 ms", "300 ms")
    assert {n for n in two if "since" in n} >= {"n0_since0", "since_m"}, two
    assert {n for n in two if "last" in n} >= {"n0_last0", "last_m", "lastw_m"}, two


def test_idle_last_keeps_its_command_register():
    state = _state("", "100 ms", idle="last")
    assert "last_m" in state and "since_m" not in state and "lastw_m" not in state, state


@pytest.mark.skipif(not HAVE_CC, reason="no C compiler on this machine (install gcc)")
@pytest.mark.parametrize("name", ["hand", "navigation"])
def test_run_inlines_the_tick(name, tmp_path):
    c = compile_path(REPO / "circuits" / f"{name}.hb")
    X = c_prefix(c.name)
    for fname, text in generate(lower(c), [f"{name}.hb"]).items():
        (tmp_path / fname).write_text(text)
    flags = [f for f in SIM_FLAGS if f not in ("-shared", "-fPIC")]
    subprocess.run([find_compiler(), *flags, "-S", "-o", "step.s", f"{X}.c"], cwd=tmp_path, check=True)
    asm = (tmp_path / "step.s").read_text()
    run = re.search(rf"^{X}_run:\n(.*?)^\s*\.size\s+{X}_run,", asm, re.S | re.M)
    assert run, f"no {X}_run in the assembly"
    calls = re.findall(r"^\s*(?:call|jmp)\s+(\S+)", run.group(1), re.M)
    assert not [f for f in calls if "tick" in f], calls  # the loop's body is the tick itself
