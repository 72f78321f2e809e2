# a module reading, without a delay, a node downstream of its own drive: top's node carries keep's packets
circuit bad
type Turn = enum { left, right, hold }
sensor a : bit
actuator rotate : Turn idle hold
module top -> rotate { when a output hold }
module keep -> rotate { when rotate@top == left output right }
module low -> rotate { output left }
rotate <- top > keep > low
