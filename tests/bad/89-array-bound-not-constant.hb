# an array's bounds are numbers or constants; W is a sensor
circuit bad
sensor W : u8
sensor ir : bits[8]
actuator lamp : bit idle 0
signal near[i in 0..W-1] = ir[i]
module m -> lamp { output near[0] }
