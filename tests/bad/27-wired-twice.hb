circuit bad
clock 100 Hz
type Fingers = twowire { open, close }
type Turn = enum { left, right, hold }
sensor beam : bit
actuator hand : Fingers idle none
module claw -> hand { output stay }
module grab -> hand { when beam output close }
hand <- grab > claw > grab
