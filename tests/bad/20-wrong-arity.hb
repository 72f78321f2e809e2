circuit bad
clock 100 Hz
type Fingers = twowire { open, close }
type Turn = enum { left, right, hold }
sensor ir : bits[16]
actuator rotate : Turn idle hold
module block -> rotate {
  when count(ir, 2) > 3
  output left
}
