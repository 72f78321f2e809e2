circuit bad
clock 100 Hz
type Fingers = twowire { open, close }
type Turn = enum { left, right, hold }
sensor hand_x : s8
actuator rotate : Turn idle hold
module edge -> rotate {
  when hand_x > 3 in
  output left
}
