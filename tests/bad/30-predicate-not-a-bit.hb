circuit bad
clock 100 Hz
type Fingers = twowire { open, close }
type Turn = enum { left, right, hold }
sensor force : u8
actuator hand : Fingers idle none
module excess -> hand {
  when force
  output open
}
