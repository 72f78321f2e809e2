"""The serial protocol of TR 1151 §2.3, as timing.

"The processor starts transmission by momentarily pulling the associated strobe line
low ... After the synchronization pulse, the actual packet is sent on the data line
using a form of pulse length modulation.  Ones are converted into long pulses while
zeroes are represented by shorter blips.  Thus a message with many ones takes longer to
transmit than a packet containing all zeroes."

Not in the seed: the pulse lengths.  We take a zero as 2 units, a one as 4 and the
strobe as 2, with the unit chosen so that a packet of random bits (3 units a bit on
average) runs at the link's nominal baud rate; the line then rests 2 units before the
next strobe.  At 300 baud a 24-bit packet lasts 56 ms (all zeros) to 109 ms (all ones),
about 10 packets a second, as §2.3 says.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

PACKET_BITS = 24


@dataclass(frozen=True)
class LinkTiming:
    baud: float = 300.0  # math.inf: a packet takes no time (the synchronous limit)
    strobe_units: int = 2
    zero_units: int = 2
    one_units: int = 4
    gap_units: int = 2
    bits: int = PACKET_BITS

    @property
    def unit_s(self) -> float:
        if math.isinf(self.baud):
            return 0.0
        return 1.0 / (self.baud * (self.zero_units + self.one_units) / 2)

    def units(self, value: int) -> int:
        """A packet's length in units: its strobe and its bits (the value, low bits first,
        in a `bits`-bit frame)."""
        ones = bin(value & ((1 << self.bits) - 1)).count("1")
        return self.strobe_units + ones * self.one_units + (self.bits - ones) * self.zero_units

    def duration(self, value: int) -> float:
        return self.units(value) * self.unit_s

    @property
    def gap_s(self) -> float:
        return self.gap_units * self.unit_s

    @property
    def longest_s(self) -> float:
        return self.duration((1 << self.bits) - 1)
