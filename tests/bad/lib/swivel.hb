# helper for 74-ambiguous-name.hb: Swivel's twist (§3.6), and its own `jammed`
circuit swivel
import "stall.hb"
sensor torque : bit
actuator swivel_motor : Turn idle hold
signal jammed = torque
module twist -> swivel_motor {
  when jammed
  output left
}
