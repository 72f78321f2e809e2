# two imported files both declare `jammed`: a short name that means two things
circuit robot
import "lib/swivel.hb"
module watch -> rotate { when jammed output hold }
rotate <+ watch
