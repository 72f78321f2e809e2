circuit bad
clock 100 Hz
type Fingers = twowire { open, close }
type Turn = enum { left, right, hold }
sensor beam : bit
actuator hand : Fingers idle none
level Grip {
  module grab -> hand {
    output if beam then close else open
  }
