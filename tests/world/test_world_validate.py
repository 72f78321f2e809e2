"""Scenario validation of impossible worlds, posts and mitred corners (issue 15), and
the layout generator: every generated layout is valid and the same seed writes the same
file."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

from herbertc.world.errors import ScenarioError
from herbertc.world.generate import LEAF_GAP, generate_layout
from herbertc.world.scenario import Pose, parse_scenario, start_problem
from herbertc.world.solids import FOOT as FT, INCH, signed_distance
from tests.helpers import scenario_error

ROOM = '''[scenario]
seed = 3
[robot]
start = { x = "START_X", y = "5 ft" }
[[walls]]
name = "south"
from = ["0 ft", "0 ft"]
to = ["10 ft", "0 ft"]
[[walls]]
name = "east"
from = ["10 ft", "0 ft"]
to = ["10 ft", "10 ft"]
[[walls]]
name = "north"
from = ["10 ft", "10 ft"]
to = ["0 ft", "10 ft"]
[[walls]]
name = "west"
from = ["0 ft", "10 ft"]
to = ["0 ft", "0 ft"]
'''


def room(extra: str = "", x: str = "5 ft") -> str:
    return ROOM.replace("START_X", x) + extra


def error_of(text: str, tmp_path: Path) -> ScenarioError:
    return scenario_error(text, tmp_path)


def test_start_inside_a_solid_is_an_error_at_the_start_key(tmp_path):
    e = error_of(room('[[boxes]]\ncenter = ["5 ft", "5.5 ft"]\nsize = ["1 ft", "1 ft"]\n'), tmp_path)
    assert e.message.startswith("robot.start: the start pose") and "box0" in e.message
    assert (e.line, e.col) == (4, 1)
    assert f"{tmp_path / 'bad.toml'}:4:1: error: robot.start" in e.format() and "^" in e.format()


def test_start_outside_the_walls(tmp_path):
    e = error_of(room(x="14 ft"), tmp_path)
    assert "outside the walls" in e.message and e.line == 4


def test_start_too_close_to_a_wall(tmp_path):
    e = error_of(room(x="0.5 ft"), tmp_path)
    assert "overlaps 'west.0'" in e.message


def test_duplicate_wall(tmp_path):
    e = error_of(room('[[walls]]\nname = "again"\nfrom = ["2 ft", "0 ft"]\nto = ["8 ft", "0 ft"]\n'), tmp_path)
    assert e.message.startswith("walls[4]: wall 'again' lies along wall 'south'") and e.line == 21


def test_overlapping_doors(tmp_path):
    doors = ('[[doors]]\nwall = "north"\nat = "4 ft"\nwidth = "30 in"\n'
             '[[doors]]\nwall = "north"\nat = "5 ft"\nwidth = "26 in"\n')
    e = error_of(room(doors), tmp_path)
    assert e.message.startswith("doors[1].at: door 'door1' overlaps door 'door0'")


def test_door_wider_than_its_wall(tmp_path):
    e = error_of(room('[[doors]]\nwall = "north"\nat = "5 ft"\nwidth = "11 ft"\n'), tmp_path)
    assert e.message.startswith("doors[0].width: the door (132 in) is wider than wall 'north' (120 in long)")


def test_overlapping_solids(tmp_path):
    two = ('[[boxes]]\ncenter = ["2 ft", "2 ft"]\nsize = ["1 ft", "1 ft"]\n'
           '[[posts]]\ncenter = ["2.5 ft", "2.5 ft"]\ndiameter = "1 ft"\n')
    e = error_of(room(two), tmp_path)
    assert "'box0' overlaps 'post0' (posts[0])" in e.message and e.line == 21
    e = error_of(room('[[bookcases]]\ncenter = ["4 in", "8 ft"]\nsize = ["1 ft", "3 ft"]\n'), tmp_path)
    assert "overlaps 'west.0'" in e.message  # standing in the wall (its face is at 2 in)


def test_touching_is_not_overlapping():
    sc = parse_scenario(room('[[bookcases]]\ncenter = ["8.1 in", "8 ft"]\nsize = ["12 in", "3 ft"]\n'
                             '[[boxes]]\ncenter = ["3 ft", "3 ft"]\nsize = ["1 ft", "1 ft"]\non = "desk"\n'
                             '[[tables]]\nname = "desk"\ncenter = ["3 ft", "3 ft"]\nsize = ["4 ft", "2 ft"]\n'))
    assert len(sc.bookcases) == 1


def test_round_and_square_posts():
    sc = parse_scenario(room('[[posts]]\ncenter = ["2 ft", "2 ft"]\ndiameter = "1 ft"\nmaterial = "dark"\n'
                             '[[posts]]\nshape = "square"\ncenter = ["8 ft", "2 ft"]\nsize = ["1 ft", "1 ft"]\n'
                             'rotation = "45 deg"\n'))
    round_, square = [s for s in sc.solids() if s.kind == "post"]
    assert round_.is_circle and math.isclose(round_.radius, 0.5 * FT) and round_.material.albedo == 0.3
    assert len(square.footprint) == 4 and math.isclose(signed_distance((8 * FT, 2 * FT), square), -0.5 * FT)
    with pytest.raises(ScenarioError, match="a round post has a `diameter`"):
        parse_scenario(room('[[posts]]\ncenter = ["2 ft", "2 ft"]\nsize = ["1 ft", "1 ft"]\n'))


def test_mitred_corners_leave_no_notch():
    sc = parse_scenario(room())
    south = next(s for s in sc.solids() if s.name == "south.0")
    west = next(s for s in sc.solids() if s.name == "west.0")
    outer = (-1.9 * INCH, -1.0 * INCH)  # the square ends' notch at the outer corner
    assert signed_distance(outer, south) < 0 or signed_distance(outer, west) < 0
    xs = sorted(p[0] for p in south.footprint)
    assert math.isclose(xs[0], -2 * INCH) and math.isclose(xs[-1], 122 * INCH)


def test_an_obtuse_corner_is_mitred_too():
    text = ('[scenario]\nseed = 1\n[robot]\nstart = { x = "3 ft", y = "2 ft" }\n'
            '[[walls]]\nfrom = ["0 ft", "0 ft"]\nto = ["10 ft", "0 ft"]\n'
            '[[walls]]\nfrom = ["10 ft", "0 ft"]\nto = ["14 ft", "4 ft"]\n')
    sc = parse_scenario(text)
    a, b = [s for s in sc.solids() if s.kind == "wall"]
    # the outer face of the corner: just outside the joint, below-right, is filled
    p = (10 * FT + 0.5 * INCH, -1.9 * INCH)
    assert signed_distance(p, a) < 0 or signed_distance(p, b) < 0


def test_start_problem_for_a_pose():
    sc = parse_scenario(room())
    assert start_problem(sc, Pose(5 * FT, 5 * FT, 0.0)) is None
    assert "outside" in start_problem(sc, Pose(20 * FT, 5 * FT, 0.0))


def test_generated_layouts_are_valid_and_varied():
    kinds, doors, posts, dark, sides, gaps = set(), set(), set(), False, set(), []
    for seed in range(120):
        lay = generate_layout(seed)
        sc = lay.scenario()  # parse_scenario validates (start included)
        kinds.add(lay.corridor)
        for d in sc.doors:
            w = sc.walls[d.wall]
            doors.add(round(d.width / INCH))
            gaps.append(d.width * math.sin(d.swing))  # leaf tip to the far jamb
            sides.add((d.hinge, d.side, "ns" if abs(w.start[0] - w.end[0]) < 1e-9 else "ew"))
        posts |= {p.shape for p in sc.posts}
        dark |= any(b.material.albedo < 0.5 for b in sc.boxes + sc.bookcases + sc.posts)
    assert {"", "row", "column", "L", "T"} <= kinds
    assert 26 in doors and 36 in doors and min(doors) >= 26 and max(doors) <= 36
    assert len(sides) == 8  # both hinges, both swing sides, both wall orientations
    assert min(gaps) >= LEAF_GAP - 1e-6  # every leaf leaves the robot room to pass its tip
    assert max(gaps) - min(gaps) > 6 * INCH  # ... at a range of swings
    assert posts == {"round", "square"} and dark


def test_generation_is_deterministic_and_light_when_asked():
    assert generate_layout(17).text == generate_layout(17).text
    assert generate_layout(17).text != generate_layout(18).text
    sc = generate_layout(17, dark=0.0).scenario()
    assert all(s.material.albedo >= 0.5 for s in sc.solids())


def test_generator_options_are_checked():
    with pytest.raises(ValueError):
        generate_layout(1, rooms=0)
    with pytest.raises(ValueError):
        generate_layout(1, dark=2)
    assert generate_layout(3, rooms=6).rooms == 6


# ------------------------------------------------------------------------------ the CLI
import subprocess  # noqa: E402
import sys  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def cli(*args: str) -> tuple[int, str, str]:
    out = subprocess.run([sys.executable, "-m", "herbertc.cli", *args], capture_output=True, text=True, cwd=ROOT)
    return out.returncode, out.stdout, out.stderr


def test_world_generate_writes_the_same_file_for_a_seed(tmp_path):
    a, b = tmp_path / "a.toml", tmp_path / "b.toml"
    assert cli("world", "generate", "--seed", "5", "-o", str(a))[0] == 0
    assert cli("world", "generate", "--seed", "5", "-o", str(b))[0] == 0
    assert a.read_text() == b.read_text() == generate_layout(5).text
    rc, _, err = cli("world", "generate", "--seed", "5", "--rooms", "40", "-o", str(a))
    assert rc == 2 and "expected 1..12 rooms" in err and "Traceback" not in err


def test_simulate_start_is_checked_and_used(tmp_path):
    door = "world/scenarios/door.toml"
    rc, _, err = cli("simulate", "circuits/navigation.hb", "--world", door, "--seconds", "1", "--start", "0,0,90")
    assert rc == 2 and "--start: the start pose (0.00 m, 0.00 m) is not free" in err and "Traceback" not in err
    rc, _, err = cli("simulate", "circuits/navigation.hb", "--world", door, "--seconds", "1", "--start", "5ft,3ft")
    assert rc == 2 and "expected X,Y,HEADING" in err
    traj = tmp_path / "t.csv"
    rc, _, err = cli("simulate", "circuits/navigation.hb", "--world", door, "--seconds", "0.5",
                     "--start", "5ft,3ft,45deg", "--trajectory", str(traj))
    assert rc == 0, err
    first = traj.read_text().splitlines()[1].split(",")
    assert math.isclose(float(first[1]), 5 * FT, abs_tol=1e-6) and math.isclose(float(first[3]), 45, abs_tol=1e-6)
    # the same run drawn on a 4 ft room: it leaves the bounds, and the plot says so
    small = tmp_path / "small.toml"
    small.write_text(room().replace('"10 ft"', '"4 ft"').replace('"5 ft"', '"2 ft"'))
    rc, _, err = cli("plot", str(traj), "--world", str(small), "-o", str(tmp_path / "p.png"))
    assert rc == 0 and "warning: the trajectory leaves the bounds of" in err
    rc, _, err = cli("plot", str(traj), "--world", door, "-o", str(tmp_path / "q.png"))
    assert rc == 0 and "warning" not in err
