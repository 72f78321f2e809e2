# W0005 names the sensor's unit as declared (1.40625 deg, the compass's count), not in rad
circuit bad
sensor compass : u8 unit 1.40625 deg
actuator lamp : bit idle 0
module m -> lamp { output compass < 15 deg }
