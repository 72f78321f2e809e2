"""Robot bindings: validated against the circuit interface before a run."""
from __future__ import annotations

import dataclasses

import pytest

from herbertc.runtime.binding import ActuatorBinding, Binding, BindingError, bind, load_binding
from herbertc.runtime.interface import CircuitInterface, Port, PortType
from herbertc.runtime.wander import INTERFACE
from herbertc.world.office import OfficeWorld

from world_probes import scenario


@pytest.fixture(scope="module")
def devices():
    return OfficeWorld(scenario("")).devices()


@pytest.fixture(scope="module")
def herbert():
    return load_binding()


def with_sensors(*ports: Port) -> CircuitInterface:
    return dataclasses.replace(INTERFACE, sensors=ports)


def test_the_shipped_binding_fits_the_wander_controller(devices, herbert):
    bound = bind(herbert, INTERFACE, devices)
    assert [s.name for s in bound.sensors] == ["ir_bottom", "ir_top", "stalled"]
    rotate = next(a for a in bound.actuators if a.name == "rotate")
    assert rotate.commands == ("left", "right", "hold")  # code = label index


def test_missing_sensor_names_the_circuit_side(devices, herbert):
    iface = with_sensors(Port("ir_bottom", PortType("bits", 16)), Port("bumper", PortType("bit")))
    with pytest.raises(BindingError) as e:
        bind(herbert, iface, devices)
    assert "circuit sensor 'bumper' (bit) has no device" in e.value.message
    assert "bumper = " in e.value.hint


def test_wrong_width_names_both_sides(devices, herbert):
    iface = with_sensors(Port("ir_bottom", PortType("bits", 8)))
    with pytest.raises(BindingError) as e:
        bind(herbert, iface, devices)
    assert e.value.message == "circuit sensor 'ir_bottom' is bits8 but device 'ir.bottom' gives 16 bits"


def test_top_ring_may_be_declared_as_its_14_real_sensors(devices, herbert):
    iface = with_sensors(Port("ir_top", PortType("bits", 14)))
    bound = bind(herbert, iface, devices)
    assert bound.sensors[0].width == 14


def test_unknown_device_suggests_the_near_one(devices):
    b = Binding.from_mapping({"ir_bottom": "ir.botom", "ir_top": "ir.top", "stalled": "base.stalled"},
                             {"translate": "base.translate", "rotate": "base.rotate"})
    with pytest.raises(BindingError) as e:
        bind(b, INTERFACE, devices)
    assert "circuit sensor 'ir_bottom' is bound to 'ir.botom', but the world has no such device" in e.value.message
    assert "'ir.bottom'" in e.value.hint


def test_enum_label_the_device_does_not_understand(devices, herbert):
    iface = dataclasses.replace(INTERFACE, actuators=(
        Port("translate", PortType("enum", 2, ("forward", "back", "hold"))),
        Port("rotate", PortType("enum", 2, ("port", "starboard", "hold")))))
    with pytest.raises(BindingError) as e:
        bind(herbert, iface, devices)
    assert e.value.message == ("circuit actuator 'rotate' has label 'port', which device 'base.rotate' "
                               "does not understand (it takes left, right, hold)")
    mapped = Binding(herbert.sensors, {**herbert.actuators, "rotate": ActuatorBinding(
        "base.rotate", {"port": "left", "starboard": "right"})})
    rotate = next(a for a in bind(mapped, iface, devices).actuators if a.name == "rotate")
    assert rotate.commands == ("left", "right", "hold")


def test_two_wire_rotation_codes(devices, herbert):
    iface = dataclasses.replace(INTERFACE, actuators=(
        Port("translate", PortType("enum", 2, ("stop", "forward", "reverse"))),
        Port("rotate", PortType("twowire", 2, ("left", "right")))))
    bound = bind(herbert, iface, devices)
    translate, rotate = bound.actuators
    assert translate.commands == ("hold", "forward", "back")  # synonyms understood
    assert rotate.commands == ("hold", "right", "left", "hold")  # none, lo=right, hi=left, stay


def test_record_sensors_flatten_with_dots(devices):
    iface = with_sensors(Port("ir", PortType("record", fields=(("bottom", PortType("bits", 16)),
                                                                ("top", PortType("bits", 16))))))
    b = Binding.from_mapping({"ir.bottom": "ir.bottom", "ir.top": "ir.top"},
                             {"translate": "base.translate", "rotate": "base.rotate"})
    assert [s.name for s in bind(b, iface, devices).sensors] == ["ir.bottom", "ir.top"]


def test_sensor_bound_to_an_actuator(devices, herbert):
    b = Binding(dict(herbert.sensors, stalled="base.rotate"), herbert.actuators)
    with pytest.raises(BindingError, match="which is an actuator"):
        bind(b, INTERFACE, devices)


def test_binding_file_errors_point_at_the_key(tmp_path):
    from herbertc.world.errors import ScenarioError
    f = tmp_path / "robot.toml"
    f.write_text('[sensors]\nir_bottom = "ir.bottom"\n[actuators]\nrotate = { dev = "base.rotate" }\n')
    with pytest.raises(ScenarioError) as e:
        load_binding(f)
    assert e.value.line == 4 and "actuators.rotate" in e.value.message


def test_binding_errors_point_at_the_binding_line(devices, tmp_path):
    f = tmp_path / "robot.toml"
    f.write_text('[sensors]\nir_bottom = "ir.bottom"\nir_top = "ir.topp"\nstalled = "base.stalled"\n'
                 '[actuators]\ntranslate = "base.translate"\nrotate = "base.rotate"\n')
    with pytest.raises(BindingError) as e:
        bind(load_binding(f), INTERFACE, devices)
    text = e.value.format()
    assert text.startswith(f"{f}:3:1: error: circuit sensor 'ir_top' is bound to 'ir.topp'")
    assert '   3 | ir_top = "ir.topp"' in text and "help: did you mean 'ir.top'" in text
