"""The generated Python module's own API: plain values, label tables, decode() (backend_py)."""
from __future__ import annotations

from helpers import CIRCUITS, ROOT, compile_path

from herbertc.backend_py.emit import emit_python
from herbertc.lower import lower
from herbertc.runtime.backends import load_python_module, make_controller


def module(name: str):
    c = compile_path(CIRCUITS / f"{name}.hb")
    return c, load_python_module(emit_python(lower(c), c.files[-1:]), name)


def test_step_speaks_labels_and_step_codes_speaks_codes():
    _, m = module("hand")
    a, b = m.Circuit(), m.Circuit()
    for beam in [1] * 20:  # the beam is sampled at 9.8 Hz
        out = a.step({"beam": beam, "force": 0})
        codes = b.step_codes({"beam": beam, "force": 0})
        assert out == {"hand": m.decode("hand", codes["hand"])}
    assert out == {"hand": "close"} and codes == {"hand": 0b01}
    assert a.winners() == {"hand": "grab"}
    assert m.WINNERS["hand"][0] == "" and m.decode("hand.winner", m.WINNERS["hand"].index("crush+grab")) == "crush+grab"
    assert m.decode("force", -3) == -3  # integers are their own values


def test_integer_commands_stay_integers():
    c = compile_path(ROOT / "tests" / "golden" / "samples" / "kinds.hb")
    m = load_python_module(emit_python(lower(c), ["kinds.hb"]), "kinds")
    x = m.Circuit()
    out = x.step({"a": 0, "b": 1, "n": 0})
    assert out["lamp"] == 1 and out["turn"] == "none" and out["grip"] == "stay" and out["flag"] == 0
    assert x.winners() == {"flag": "", "grip": "hold+pinch", "lamp": "glow+dim", "turn": ""}


def test_the_runtime_controller_still_speaks_codes():
    c, _ = module("snail")
    ctl = make_controller(c, "py")
    out = ctl.step({})
    assert all(isinstance(v, int) for v in out.values())
