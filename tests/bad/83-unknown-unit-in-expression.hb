# `degrees` is spelt `deg`
circuit bad
sensor compass : u8 unit 1.40625 deg
actuator lamp : bit idle 0
module m -> lamp { output compass < 15 degrees }
