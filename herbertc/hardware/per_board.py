"""`compile --backend c --per-board -o DIR`: every board's C unit, the serial links'
hb_serial.[ch], boards.json and the C host harness, written together (firmware.py makes
each board's circuit, host.py the harness, sim.py its hardware config)."""
from __future__ import annotations

import json
from pathlib import Path

from .. import ir
from ..backend_c.emit import write_c
from ..lower import lower
from .firmware import MOTORS, BoardCircuit, board_circuit, serial_source
from .host import host_source
from .partition import partition
from .sim import HardwareConfig


def write_per_board(c: ir.Circuit, out_dir: str | Path, config=None) -> list[Path]:
    """`compile --backend c --per-board -o DIR`: one C unit per board, hb_serial.[ch],
    boards.json (which sensor of a board is which receiver; which wire each line carries),
    and the host harness hb_host.c with the motor controllers' unit (host.py) for the
    hardware `config` (sim.HardwareConfig; default: simulate --hardware's)."""
    p = partition(c)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths: list[Path] = []
    manifest: dict = {"circuit": c.name, "clock_hz": float(c.clock_hz), "boards": {}}
    units: dict[str, BoardCircuit] = {}
    for name in sorted(p.boards) + [MOTORS]:
        bc = units[name] = board_circuit(p, name)
        paths += [Path(x) for x in write_c(lower(bc.circuit), str(out), standalone=False,
                                           sources=[Path(f).name for f in c.files[-1:]])]
        if name == MOTORS:
            continue
        manifest["boards"][name] = {
            "unit": bc.circuit.name,
            "receivers": [{"line": r.source.name, "present": r.present, "value": r.value} for r in bc.rx],
            "sends": [ln.name for ln in p.boards[name].outputs]}
    h, src = serial_source()
    for fname, text in (("hb_serial.h", h), ("hb_serial.c", src)):
        (out / fname).write_text(text, encoding="utf-8")
        paths.append(out / fname)
    (out / "boards.json").write_text(json.dumps(manifest, indent=2) + "\n", encoding="utf-8")
    paths.append(out / "boards.json")
    motor = units.pop(MOTORS)
    (out / "hb_host.c").write_text(host_source(p, units, motor, config or HardwareConfig()), encoding="utf-8")
    paths.append(out / "hb_host.c")
    return paths
