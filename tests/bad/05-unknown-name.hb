circuit bad
clock 100 Hz
type Fingers = twowire { open, close }
type Turn = enum { left, right, hold }
sensor beam : bit
actuator hand : Fingers idle none
module grab -> hand {
  when bean
  output close
}
