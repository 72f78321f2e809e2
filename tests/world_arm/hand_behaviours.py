"""A hand-written Python version of the hand controller of §3.3 (figure 3-6).

Grip level:   CLAW (stay put) < GRAB (close on beam, else open) < DEPOSIT (open on wrist
              or tips, stretched by a monostable).
Cradle level: EXCESS (ABS-FORCE-HI: drive the way that relieves the force, for a short
              monostable) replaces the Grip output; CRUSH / SPREAD (FORCE-HI / FORCE-LO
              held for a while) *partially* suppress one wire of the two-wire bundle:
              CRUSH forces `open` on, SPREAD forces `close` on, so 01|10 -> 11 = stay.

The controller is ticked at the hand-sensor rate (9.8 Hz).  The lead will swap this
for the compiled circuits/hand.hb through `herbertc.world.workspace.run_hand_loop`.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

OPEN, CLOSE, STAY = 0b10, 0b01, 0b11


@dataclass
class Monostable:
    ticks: int
    left: int = 0

    def trigger(self) -> None:
        self.left = self.ticks

    def tick(self) -> bool:
        on = self.left > 0
        self.left = max(0, self.left - 1)
        return on


@dataclass
class HandBehaviours:
    deposit_ticks: int = 20       # ~2 s of continued opening after the touch is gone
    excess_ticks: int = 1         # ~0.1 s relief pulse
    regulate_after: int = 2       # "for a while": ticks of FORCE-HI / FORCE-LO before CRUSH/SPREAD

    def __post_init__(self) -> None:
        self.deposit = Monostable(self.deposit_ticks)
        self.excess = Monostable(self.excess_ticks)
        self.excess_dir = STAY
        self.hi_for = 0
        self.lo_for = 0

    def __call__(self, s: Mapping[str, int]) -> int:
        cmd = STAY                                   # CLAW
        cmd = CLOSE if s["hand.beam"] else OPEN      # GRAB
        if s["hand.wrist"] or s["hand.tip"]:         # DEPOSIT
            self.deposit.trigger()
        if self.deposit.tick():
            cmd = OPEN
        if s["hand.abs_force_hi"]:                   # EXCESS
            self.excess.trigger()
            self.excess_dir = OPEN if s["hand.force_hi"] else CLOSE
        if self.excess.tick():
            cmd = self.excess_dir
        self.hi_for = self.hi_for + 1 if s["hand.force_hi"] else 0
        self.lo_for = self.lo_for + 1 if s["hand.force_lo"] else 0
        if self.hi_for >= self.regulate_after:       # CRUSH: open wire on
            cmd |= OPEN
        if self.lo_for >= self.regulate_after:       # SPREAD: close wire on
            cmd |= CLOSE
        return cmd
