circuit bad
clock 100 Hz
type Fingers = twowire { open, close }
type Turn = enum { left, right, hold }
type Can = record { seen: bit, x: s8, y: u8, disparity: u8 }
sensor can : Can
actuator rotate : Turn idle hold
module veer -> rotate {
  when can.seen and can.z > 3
  output left
}
