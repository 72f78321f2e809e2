# `<+` on an actuator that no imported file drives: write the chain with `<-`
circuit robot
import "lib/stall.hb"
actuator pan : Turn idle hold
module look -> pan { output left }
pan <+ look
