circuit bad
clock 100 Hz
type Fingers = twowire { open, close }
type Turn = enum { left, right, hold }
sensor beam : bit
actuator hand : Fingers
module grab -> hand { when beam output close }
