circuit bad
clock 100 Hz
type Can = record { seen: bit, x: s8 }
type Turn = enum { left, right, hold }
sensor can : Can
sensor near : bit
actuator rotate : Turn idle hold
module veer -> rotate {
  when (if near then can else can).seen
  output left
}
