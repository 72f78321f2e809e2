# uses both files' names: the short ones where they are unambiguous
circuit both
import "swivel.hb"
module watch -> rotate {
  when stall::jammed and not swivel::jammed
  output hold
}
rotate <+ watch
