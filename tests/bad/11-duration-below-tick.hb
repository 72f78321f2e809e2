circuit bad
clock 100 Hz
type Fingers = twowire { open, close }
type Turn = enum { left, right, hold }
sensor wrist : bit
actuator hand : Fingers idle none
module deposit -> hand {
  mode retrig for 4 ms set when wrist
  when mode
  output open
}
