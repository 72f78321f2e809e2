# A valve on a switched command: an enumeration has no strength to mix by (§6.4).
circuit valve_switched
sensor near : u8
type Turn = enum { straight, left, right }
actuator rotate : Turn idle straight
module veer -> rotate {
  when near > 10
  output left
}
module hug -> rotate {
  output right
}
rotate <- valve(veer, hug)
