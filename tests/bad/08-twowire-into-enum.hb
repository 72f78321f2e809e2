circuit bad
clock 100 Hz
type Fingers = twowire { open, close }
type Turn = enum { left, right, hold }
sensor beam : bit
actuator rotate : Turn idle hold
module grab -> rotate {
  when beam
  output close
}
