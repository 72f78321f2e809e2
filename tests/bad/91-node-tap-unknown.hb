# a node tap naming a module that is not in the chain, and a module at the bottom (no node of its own)
circuit bad
type Turn = enum { left, right, hold }
sensor a : bit
actuator rotate : Turn idle hold
actuator lamp : bit idle 0
actuator lamp2 : bit idle 0
module top -> rotate { when a output hold }
module low -> rotate { output left }
rotate <- top > low
module watch -> lamp { output rotate@wach == left }
module watch2 -> lamp2 { output rotate@low == left }
