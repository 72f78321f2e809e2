"""Scenario files: validation messages that point at the key, and the solids they build."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

from herbertc.world.errors import ScenarioError
from herbertc.world.scenario import load_scenario, parse_scenario
from herbertc.world.solids import FOOT as FT, INCH
from tests.helpers import scenario_error

SCENARIOS = Path(__file__).resolve().parents[2] / "world" / "scenarios"
HEAD = '[scenario]\nseed = 3\n[robot]\nstart = { x = "1 ft", y = "1 ft" }\n'


def error_of(text: str, tmp_path: Path) -> ScenarioError:
    return scenario_error(text, tmp_path)


def test_toml_syntax_errors_carry_line_and_column(tmp_path):
    e = error_of(HEAD + '[[walls]]\nfrom = ["0 ft", "0 ft"\n', tmp_path)
    assert e.line == 6 and e.col is not None
    assert e.format().startswith(f"{tmp_path / 'bad.toml'}:6:{e.col}: error: TOML syntax")
    assert "\n  help: " in e.format()


def test_a_bare_number_is_not_a_length(tmp_path):
    text = HEAD + '''[[walls]]
name = "w"
from = ["0 ft", "0 ft"]
to = ["10 ft", "0 ft"]
[[doors]]
wall = "w"
at = "3 ft"
width = "26 in"
[[doors]]
wall = "w"
at = "7 ft"
width = 26
'''
    e = error_of(text, tmp_path)
    assert e.message == 'doors[1].width: expected a length such as "26 in", got the bare number 26'
    assert (e.line, e.col) == (16, 1)
    assert "in" in e.hint and "ft" in e.hint


def test_unknown_keys_are_typos_with_the_allowed_keys_as_help(tmp_path):
    e = error_of(HEAD + '[[boxes]]\ncentre = ["1 ft", "1 ft"]\nsize = ["1 ft", "1 ft"]\n', tmp_path)
    assert e.message == "boxes[0].centre: unknown key"
    assert e.line == 6
    assert "center" in e.hint


def test_can_on_a_table_that_does_not_exist(tmp_path):
    e = error_of(HEAD + '[[tables]]\nname = "desk"\ncenter = ["3 ft", "3 ft"]\nsize = ["4 ft", "2 ft"]\n'
                 '[[cans]]\nat = ["3 ft", "3 ft"]\non = "dsek"\n', tmp_path)
    assert e.message.startswith("cans[0].on: no table or box named 'dsek'")
    assert "desk" in e.hint and e.line == 11


def test_a_can_stands_on_a_box_top(tmp_path):
    """A counter is a box: a can `on` it stands on its top (a box on a table: on top of
    both); a can beside it is refused with the box named."""
    from herbertc.world.scenario import parse_scenario
    counter = ('[[boxes]]\nname = "counter"\ncenter = ["3 ft", "3 ft"]\nsize = ["4 ft", "2 ft"]\n'
               'height = "30 in"\n')
    sc = parse_scenario(HEAD + counter + '[[cans]]\nat = ["3 ft", "3.5 ft"]\non = "counter"\n', "t.toml")
    assert sc.cans[0].z_bottom == pytest.approx(30 * INCH)
    e = error_of(HEAD + counter + '[[cans]]\nat = ["3 ft", "5 ft"]\non = "counter"\n', tmp_path)
    assert e.message == "cans[0].at: the can is not over box 'counter'"


def test_door_must_fit_in_its_wall(tmp_path):
    e = error_of(HEAD + '[[walls]]\nfrom = ["0 ft", "0 ft"]\nto = ["4 ft", "0 ft"]\n'
                 '[[doors]]\nwall = 0\nat = "3.5 ft"\nwidth = "26 in"\n', tmp_path)
    assert e.message.startswith("doors[0].at: the opening")
    assert e.line == 10


def test_missing_sections_and_bad_materials(tmp_path):
    assert "missing [robot]" in error_of('[scenario]\nseed = 1\n', tmp_path).message
    e = error_of(HEAD + '[[boxes]]\ncenter = ["1 ft", "1 ft"]\nsize = ["1 ft", "1 ft"]\nmaterial = "plaid"\n',
                 tmp_path)
    assert e.message.startswith("boxes[0].material: expected light, white, dark, black or an albedo")
    assert "robot.start.heading" in error_of(
        '[scenario]\nseed = 1\n[robot]\nstart = { x = "1 ft", y = "1 ft", heading = "north" }\n', tmp_path).message


def test_table_is_legs_from_the_floor_and_a_top_above_the_rings():
    sc = parse_scenario(HEAD + '[[tables]]\nname = "t"\ncenter = ["5 ft", "5 ft"]\nsize = ["4 ft", "2 ft"]\n'
                        'height = "29 in"\n[[cans]]\nat = ["5 ft", "5 ft"]\non = "t"\n')
    kinds = sorted(s.kind for s in sc.solids())
    assert kinds == ["can", "table-leg", "table-leg", "table-leg", "table-leg", "table-top"]
    top = next(s for s in sc.solids() if s.kind == "table-top")
    leg = next(s for s in sc.solids() if s.kind == "table-leg")
    can = next(s for s in sc.solids() if s.kind == "can")
    assert math.isclose(top.z_top, 29 * INCH) and math.isclose(leg.z_top, top.z_bottom) and leg.z_bottom == 0
    assert math.isclose(can.z_bottom, 29 * INCH)  # standing on the top


def test_a_door_cuts_its_wall_and_hangs_ajar():
    sc = parse_scenario(HEAD + '[[walls]]\nname = "w"\nfrom = ["0 ft", "0 ft"]\nto = ["10 ft", "0 ft"]\n'
                        '[[doors]]\nwall = "w"\nat = "5 ft"\nwidth = "26 in"\nswing = "30 deg"\nside = "left"\n')
    pieces = sorted((s for s in sc.solids() if s.kind == "wall"), key=lambda s: s.footprint[0][0])
    assert len(pieces) == 2
    gap = min(p[0] for p in pieces[1].footprint) - max(p[0] for p in pieces[0].footprint)
    assert math.isclose(gap, 26 * INCH, rel_tol=1e-6)
    leaf = next(s for s in sc.solids() if s.kind == "door")
    # hinged at the start-side jamb on the north face (the wall is 4" thick), swung 30 deg
    # to the left (north): the inner face runs from the jamb's corner, leaving 26" clear
    corner = (5 * FT - 13 * INCH, 2 * INCH)
    tip = (corner[0] + 26 * INCH * math.cos(math.radians(30)), corner[1] + 26 * INCH * math.sin(math.radians(30)))
    for want in (corner, tip):
        assert min(math.dist(want, p) for p in leaf.footprint) < 1e-9, (want, leaf.footprint)


def test_people_walk_their_paths():
    sc = parse_scenario(HEAD + '[[people]]\npath = [["0 m", "0 m"], ["10 m", "0 m"]]\nspeed = "1 m/s"\n')
    legs0 = [s.center for s in sc.solids(0.0) if s.kind == "leg"]
    legs5 = [s.center for s in sc.solids(5.0) if s.kind == "leg"]
    assert len(legs0) == 2
    assert 4.7 < sum(x for x, _ in legs5) / 2 < 5.3
    legs15 = [s.center for s in sc.solids(15.0) if s.kind == "leg"]
    assert 4.7 < sum(x for x, _ in legs15) / 2 < 5.3  # walked to the end and is coming back


@pytest.mark.parametrize("name", ["course", "door", "office", "corridor"])
def test_shipped_scenarios_load(name):
    sc = load_scenario(SCENARIOS / f"{name}.toml")
    assert sc.solids()
    if name == "door":
        door = next(d for d in sc.doors)
        assert math.isclose(door.width, 26 * INCH)
    if name == "office":
        assert sc.people and any(c.on for c in sc.cans) and sc.iron
        assert sc.home.heading == pytest.approx(math.radians(-90))
        # doors in both orientations (§5.3: the robot explores through north-south walls'
        # doors; an east-west one is the home door, another blocks exploration)
        walls = [sc.walls[d.wall] for d in sc.doors]
        assert {abs(w.start[0] - w.end[0]) < 1e-9 for w in walls} == {True, False}


def test_seed_override():
    assert load_scenario(SCENARIOS / "course.toml", seed=99).seed == 99


from hypothesis import given, settings, strategies as st  # noqa: E402


@settings(max_examples=40, deadline=None)
@given(length=st.floats(3.0, 30.0), doors=st.lists(st.floats(0.05, 0.95), min_size=0, max_size=3),
       width=st.floats(0.5, 1.0))
def test_door_openings_conserve_the_wall(length, doors, width):
    """Wall pieces plus openings always add up to the wall, wherever the doors fall."""
    ats = []
    for f in sorted(doors):  # keep the openings apart and inside the wall
        at = width / 2 + f * (length - width)
        if all(abs(at - a) > width for a in ats):
            ats.append(at)
    text = HEAD + f'[[walls]]\nname = "w"\nfrom = ["0 m", "1 m"]\nto = ["{length} m", "1 m"]\n'
    text += "".join(f'[[doors]]\nwall = "w"\nat = "{a} m"\nwidth = "{width} m"\n' for a in ats)
    sc = parse_scenario(text)
    pieces = [s for s in sc.solids() if s.kind == "wall"]
    total = sum(max(p[0] for p in s.footprint) - min(p[0] for p in s.footprint) for s in pieces)
    assert math.isclose(total + width * len(ats), length, rel_tol=1e-9, abs_tol=1e-9)
    assert len([s for s in sc.solids() if s.kind == "door"]) == len(ats)
