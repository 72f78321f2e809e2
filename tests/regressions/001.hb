# hand-written seed: integer edge cases (overflow wraps, division by zero, shifts past the
# width, negative rotations, abs of the most negative value, 32-bit vectors); `value` was
# augment(val, val2) until augment of integers became E0201: now a suppression
# ticks: 400
circuit edges
clock 100 Hz

sensor x : s32
sensor y : s32
sensor u : u32
sensor v : bits[32] @ 33.3 Hz
sensor n : s8

signal prod : s32 = x * y
signal quot = x / y
signal rem = x % y
signal wide : s32 = abs(x)
signal neg : s32 = -x
signal inv = ~u
signal shl : u32 = u << n
signal shr : s32 = x >> n
signal sum : s32 = (x + y) - (u32(x) * 3)
signal mx = max(x, y) + min(u, 7)
signal rl : bits[32] = rotl(v, n)
signal rr : bits[32] = rotr(v, n)
signal vl : bits[32] = shl(v, n) | shr(v, n)
signal g : bits[32] = grow(v) ^ erode(v)
signal cnt = count(v) + first(v)
signal bitx = x[n] or u[31] or v[0]
signal narrow : s8 = s8(x) + s8(y)
signal cast16 : u16 = u16(x) * u16(y)

type Level = enum { low, mid, high }
actuator lvl : Level idle low
actuator value : s32 idle 0
actuator flag : bit idle last

module lo -> lvl {
  when prod > 0
  output low
}
module hi -> lvl {
  packets every 30 ms phase 10 ms
  when quot < rem or bitx
  output if cnt > 16 then high else mid
}
module val -> value {
  output sum + wide + neg + shr + narrow + cast16 + mx
}
module val2 -> value {
  packets once
  when u > 4000000000
  output s32(shl) ^ s32(inv)
}
module f -> flag {
  output rl == rr or vl == g
}
lvl <- hi > lo
value <- val2 > val
