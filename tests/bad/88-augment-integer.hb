# augment ORs wires: on an integer, 1 | 2 = 3 is a number neither module sent (TR 1151 §6.4 adds graded values)
circuit bad
sensor a : bit
actuator speed : u8 idle 0
module slow -> speed { when a output 1 }
module fast -> speed { output 2 }
speed <- augment(slow, fast)
