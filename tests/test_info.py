"""`herbertc info FILE [--json]`: levels, modules, chains, devices and params of a circuit."""
from __future__ import annotations

import contextlib
import io
import json

from herbertc.cli import main

from helpers import ROOT


def info(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(["info", *args])
    return rc, out.getvalue(), err.getvalue()


def test_hand_json_lists_grip_and_cradle_with_their_six_modules(monkeypatch):
    monkeypatch.chdir(ROOT)
    rc, out, _ = info("circuits/hand.hb", "--json")
    assert rc == 0
    d = json.loads(out)
    assert d["circuit"] == "hand" and d["clock_hz"] == 100.0
    assert d["files"] == ["circuits/devices/herbert.hb", "circuits/hand.hb"]
    levels = {lv["name"]: lv for lv in d["levels"]}
    assert list(levels) == ["Grip", "Cradle"]
    assert [m["name"] for m in levels["Grip"]["modules"]] == ["claw", "grab", "deposit"]
    assert [m["name"] for m in levels["Cradle"]["modules"]] == ["excess", "crush", "spread"]
    crush = levels["Cradle"]["modules"][1]
    assert crush == {"name": "crush", "file": "circuits/hand.hb", "level": "Cradle", "drives": ["hand.open"],
                     "chains": {"hand": 2}, "packets": "every tick", "mode": None}
    assert levels["Grip"]["modules"][0]["chains"] == {"hand": 6}  # CLAW: the bottom of the chain
    assert [s["name"] for s in d["sensors"]] == ["beam", "force", "tips", "wrist"]
    assert d["sensors"][0]["file"] == "circuits/devices/herbert.hb" and d["sensors"][0]["rate_hz"] == 9.8
    assert d["actuators"][0]["chains"] == {"hand": ["excess", "crush", "spread", "deposit", "grab", "claw"]}
    assert {p["name"]: (p["written"], p["value"], p["unit"]) for p in d["params"]} == {
        "deposit.hold": ("1 s", 100, "ticks"), "excess.hold": ("100 ms", 10, "ticks")}


def test_robot_info_shows_where_each_module_sits(monkeypatch):
    monkeypatch.chdir(ROOT)
    rc, out, _ = info("circuits/herbert.hb", "--json")
    d = json.loads(out)
    strat = next(lv for lv in d["levels"] if lv["name"] == "Strategic")
    assert strat["file"] == "circuits/strategic.hb"
    lost = next(m for m in strat["modules"] if m["name"] == "lost")
    assert lost["chains"] == {"hand": 5}  # excess crush spread deposit LOST grab claw
    grip = next(lv for lv in d["levels"] if lv["name"] == "Grip")
    assert grip["file"] == "circuits/hand.hb"
    rc, text, _ = info("circuits/herbert.hb")
    assert rc == 0 and "level Strategic (circuits/strategic.hb)" in text
    assert "hand <- excess > crush > spread > deposit > lost > grab > claw" in text


def test_info_on_a_broken_file_is_a_diagnostic(tmp_path):
    bad = tmp_path / "b.hb"
    bad.write_text("sensor a : bit\nmodule m -> nowhere { output 1 }\n")
    rc, out, err = info(str(bad))
    assert rc == 1 and out == "" and "error[" in err and "Traceback" not in err


def test_info_shows_the_nodes_when_the_order_does_not_say_it(tmp_path):
    """`a > b > c` is the priority; an inhibitor over a suppressor is not a suppressor
    chain, so the text form prints the node tree too (and the JSON has it per chain)."""
    f = tmp_path / "t.hb"
    f.write_text("circuit t\nclock 10 Hz\nsensor x : bit\nactuator m : bit idle 0\n"
                 "module a -> m { when x output 1 }\nmodule b -> m { when x output 1 }\n"
                 "module c -> m { when x output 0 }\nm <- inhibit(a, suppress(b, c))\n")
    rc, text, _ = info(str(f))
    assert rc == 0 and "m <- a > b > c    nodes: I(a, S(b, c; hold 1); hold 1)" in text
    rc, out, _ = info(str(f), "--json")
    assert json.loads(out)["actuators"][0]["arbitration"] == {"m": "I(a, S(b, c; hold 1); hold 1)"}
    f.write_text(f.read_text().replace("inhibit(a, suppress(b, c))", "a > b > c"))
    rc, text, _ = info(str(f))
    assert "m <- a > b > c\n" in text  # a plain suppressor chain: the order says it all
