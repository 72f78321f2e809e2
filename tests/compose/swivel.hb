# Swivel's twist (§3.6) beside Stall's (stall.hb): two modules called twist, two
# signals called jammed, each qualified by its file where both are in one circuit.
circuit swivel
import "stall.hb"
sensor torque : bit
actuator swivel_motor : Turn idle hold
signal jammed = torque
module twist -> swivel_motor {
  param jog = 50 ms
  mode pulse for jog set when rise(jammed)
  when mode
  output left
}
