circuit bad
clock 100 Hz
type Fingers = twowire { open, close }
type Turn = enum { left, right, hold }
sensor beam : bit
actuator hand : Fingers idle none
module claw -> hand { output stay }
module grab -> hand {
  when beam
  output close
  packets every 100 ms
}
hand <- suppress(grab, claw, hold 50 ms)
