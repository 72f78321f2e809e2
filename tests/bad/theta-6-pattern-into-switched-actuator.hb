# A theta-space pattern (figure 6-6) sent to a switched actuator: the turn is an enumeration.
circuit bad
clock 10 Hz
type Turn = enum { hold, left, right }
actuator rotate : Turn idle hold
module fence -> rotate {
  output pattern(0, 20, 0, 0, 0, 0, 20, 0)
}
