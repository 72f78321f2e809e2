# the left of `@` must be an actuator (or one of its wires)
circuit bad
type Turn = enum { left, right, hold }
sensor a : bit
actuator rotate : Turn idle hold
actuator lamp : bit idle 0
module top -> rotate { when a output hold }
module low -> rotate { output left }
rotate <- top > low
module watch -> lamp { output rotat@top == left }
