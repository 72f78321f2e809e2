# a declaration's name is never qualified: the file is its namespace
circuit robot
sensor a : bit
signal robot::b = a
actuator m : bit idle 0
module x -> m { output robot::b }
