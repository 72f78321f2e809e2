# The coastal snail Littorina (figure 1-3, §1.2): five behaviours and a fixed hierarchy
# that carry the snail from the sea floor to the first crack above the waterline.
circuit snail
clock 10 Hz

sensor slope : u8 unit 1 deg  # how steep the surface is, from horizontal
sensor light_diff : u8        # brightness difference between the brightest and darkest directions
sensor brightness : u8        # overall illumination
sensor inverted : bit         # upside down (on a ceiling)
sensor underwater : bit
sensor damp : bit  # moisture underneath

type Crawl = enum { ahead, up, away, toward, halt }
actuator crawl : Crawl idle ahead

const GRADIENT = 10
const GLARE = 200

# UP: positive geotaxis, quiescent on a flat surface
module up -> crawl {
  when slope > 15 deg
  output up
}

# DARK: negative phototaxis, quiescent without an intensity difference
module dark -> crawl {
  when light_diff > GRADIENT
  output away
}

# BRIGHT: positive phototaxis, potentiated only when the snail is upside down
module bright -> crawl {
  when inverted and light_diff > GRADIENT
  output toward
}

# DARKER: out of water it takes precedence over all light behaviours; at high
# illumination it halts the snail where DARK would have let it climb toward the light
module darker -> crawl {
  when not underwater and (light_diff > GRADIENT or brightness > GLARE)
  output if brightness > GLARE then halt else away
}

# STOP: a fixed action pattern, potentiated by a dry surface
module stop -> crawl {
  when not damp
  output halt
}

crawl <- stop > darker > bright > dark > up
