# this file and the one it imports are both `circuit stall`
circuit stall
import "lib/stall.hb"
