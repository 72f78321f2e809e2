# an element of an array of signals is named by a constant index
circuit bad
sensor ir : bits[4]
sensor k : u8
signal near[i in 0..3] = ir[i]
actuator lamp : bit idle 0
module m -> lamp { output near[k] }
