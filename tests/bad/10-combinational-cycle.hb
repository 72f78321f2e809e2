circuit bad
clock 100 Hz
type Fingers = twowire { open, close }
type Turn = enum { left, right, hold }
sensor x : bit
signal a = x and b
signal b = a or x
actuator hand : Fingers idle none
module grab -> hand { when b output close }
