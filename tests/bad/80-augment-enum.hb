# augment ORs wires: on an enumeration 1 | 2 = 3 is no command
circuit bad
type Turn = enum { left, right, hold }
sensor a : bit
actuator rotate : Turn idle hold
module m1 -> rotate { when a output left }
module m2 -> rotate { output right }
rotate <- augment(m1, m2)
