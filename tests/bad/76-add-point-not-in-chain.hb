# `<+ ... above X` where X is not in the imported chain
circuit robot
import "lib/stall.hb"
module orient -> rotate { output left }
rotate <+ orient above trek
