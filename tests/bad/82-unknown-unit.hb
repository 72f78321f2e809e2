# kHz is not a unit herbertc knows: E0301 lists the ones it does
circuit bad
clock 1 kHz
