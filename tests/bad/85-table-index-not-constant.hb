# a table is indexed by a constant (an array index); a sensor is not one
circuit bad
sensor k : u8
sensor range : u8
const NEAR = [3, 5, 8, 13]
actuator lamp : bit idle 0
module m -> lamp { output range < NEAR[k] }
