circuit bad
clock 10 Hz
sensor bump : bit
actuator drive : bit idle 0
level Avoid { module back -> drive { when bump output 1 } }
level Wander { module go -> drive { output 0 } }
drive <- back > go
board front { levels Avoid }
board spare { }
