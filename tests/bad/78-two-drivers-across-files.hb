# a second `<-` for an imported actuator: the help says how to add to the chain instead
circuit robot
import "lib/stall.hb"
module orient -> translate { output hold }
translate <- orient > backup > trek
