# A vector command (theta-space, §6.4) sent to a switched actuator: the turn is an enumeration.
circuit bad
clock 10 Hz
sensor near : u8
type Turn = enum { hold, left, right }
actuator rotate : Turn idle hold
module seek -> rotate {
  output vec(frac(near, 255), 4)
}
