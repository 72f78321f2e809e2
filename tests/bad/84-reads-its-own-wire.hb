# a module reading, without a delay, the command on the wire it drives: a combinational cycle
circuit bad
type Turn = enum { left, right, hold }
sensor a : bit
actuator rotate : Turn idle hold
module flip -> rotate { when rotate != left output left }
module keep -> rotate { when a output right }
rotate <- flip > keep
