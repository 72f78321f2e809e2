"""-P overrides of duration parameters: a negative one is reported as negative (E0302)."""
from __future__ import annotations

from helpers import CIRCUITS

from herbertc.driver import compile_file
from herbertc.passes.context import Options


def errors(**params: str) -> list[str]:
    res = compile_file(str(CIRCUITS / "hand.hb"), Options(params=params))
    return [f"{d.code} {d.message}" for d in res.diags.items if d.severity == "error"]


def test_negative_override_is_negative():
    assert errors(**{"deposit.hold": "-1s"}) == ["E0302 -P deposit.hold=-1s: a duration cannot be negative"]


def test_zero_override_is_shorter_than_a_tick():
    assert errors(**{"deposit.hold": "0s"}) == ["E0302 -P deposit.hold=0s: shorter than one tick (10 ms)"]


def test_a_valid_override_applies():
    res = compile_file(str(CIRCUITS / "hand.hb"), Options(params={"deposit.hold": "1.5s"}))
    assert res.ok and res.circuit.param_values["deposit.hold"] == 150
