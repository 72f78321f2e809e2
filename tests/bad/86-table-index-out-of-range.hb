# veer[4] reads NEAR[4]: the table has 4 entries
circuit bad
sensor ring : bits[8]
sensor range : u8
const NEAR = [3, 5, 8, 13]
type Turn = enum { left, right, hold }
actuator rotate : Turn idle hold
module veer[i in 0..4] -> rotate {
  when ring[i] and range < NEAR[i]
  output left
}
rotate <- veer[0..4]
