# A graded strength sent to a switched (enumerated) actuator: valves mix, switches do not.
circuit graded_switched
sensor near : u8
type Turn = enum { straight, left, right }
actuator rotate : Turn idle straight
module veer -> rotate {
  output frac(near, 255)
}
