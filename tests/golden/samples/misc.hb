# odd corners: a record sensor, module-local lets, a module driving two actuators,
# comments inside statements
circuit misc
clock 50 Hz
type Pose = record { x : s8, y : s8 }
sensor pose : Pose @ 10 Hz
sensor bump : bit
const NEAR = 3
actuator wheel : s8 idle 0
actuator horn : bit idle 0
signal close_by = pose.x < NEAR and pose.x > -NEAR  # near the origin
module avoid -> wheel, horn {
  let side : bit = pose.y > 0
  mode pulse for 400 ms set when bump
  when mode or close_by
  output wheel = if side then -(pose.x + 1) else pose.x + 1
  output horn = 1
}
module cruise -> wheel {
  output 2
}
wheel <- avoid >  # the escape wins
    cruise hold 60 ms
