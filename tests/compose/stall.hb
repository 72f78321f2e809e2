# Stall's twist (§5.2), for the namespace tests (tests/test_compose.py)
circuit stall
sensor stalled : bit
type Turn = enum { left, right, hold }
actuator rotate : Turn idle hold
signal jammed = stalled
module twist -> rotate {
  when jammed
  output right
}
type Drive = enum { forward, back, hold }
actuator translate : Drive idle hold
module trek -> translate {
  output forward
}
module backup -> translate {
  when stalled
  output back
}
translate <- backup > trek
