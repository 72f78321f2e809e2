"""Binding a circuit to the body's devices: every device named in herbert.toml, the
signed force, the hand's two-wire code, clear errors."""
from __future__ import annotations

import pytest

from herbertc.runtime.binding import BindingError, bind, load_binding
from herbertc.runtime.interface import CircuitInterface, Port, PortType
from herbertc.world.body import Body
from herbertc.world.office import OfficeWorld
from herbertc.world.scenario import parse_scenario

HEAD = '[scenario]\nname = "t"\nseed = 1\nduration = "1 s"\n[robot]\nstart = { x = "0 m", y = "0 m", heading = "0 deg" }\n'


@pytest.fixture(scope="module")
def devices():
    world = OfficeWorld(parse_scenario(HEAD))
    return {**world.devices(), **Body(world).devices()}


def iface(sensors=(), actuators=()) -> CircuitInterface:
    return CircuitInterface("t", 20.0, tuple(sensors), tuple(actuators))


def test_every_binding_entry_names_a_device(devices):
    b = load_binding()
    missing = [d for d in list(b.sensors.values()) + [a.device for a in b.actuators.values()] if d not in devices]
    assert missing == []
    body = {d for d in devices if d.startswith(("hand.", "arm.", "can."))}
    assert body <= set(b.sensors.values()) | {a.device for a in b.actuators.values()}


def test_the_hand_takes_the_two_wire_code(devices):
    hand = Port("hand", PortType("twowire", 2, ("open", "close")))
    bound = bind(load_binding(), iface(actuators=[hand]), devices)
    assert bound.actuators[0].commands == ("none", "close", "open", "stay")  # codes 00 01 10 11


def test_the_signed_force_needs_a_signed_port(devices):
    ok = bind(load_binding(), iface([Port("force", PortType("sint", 8))]), devices)
    assert ok.sensors[0].device.name == "hand.force"
    with pytest.raises(BindingError) as e:
        bind(load_binding(), iface([Port("force", PortType("uint", 8))]), devices)
    assert "signed" in str(e.value) and "s8" in str(e.value)


def test_an_arm_direction_the_device_lacks_is_named(devices):
    arm = Port("arm", PortType("enum", 2, ("stop", "sideways")))
    with pytest.raises(BindingError) as e:
        bind(load_binding(), iface(actuators=[arm]), devices)
    assert "sideways" in str(e.value) and "arm.move" in str(e.value)
