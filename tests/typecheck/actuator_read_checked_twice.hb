circuit rnd
clock 10 Hz
sensor P : bits[1] @ 0.1 Hz
const tick : u8 = [158, 104, 130, 53]
const K1 : u1 = 0
param G2 : bits[1] = 0
actuator act4 : bit idle 1 expire 100 ms
type self = graded[15] { x_y, b5 }
actuator A : self idle last
actuator act6 : u12 idle 4095 expire 500 ms
monostable mono3 pulse for 2100 ms set when all((P | P)) clear when errno refractory 200 ms
monostable tap7 for 200 ms set when rise(act4 == 1)
monostable errno for 300 ms set when strength(A) > 0.5
module m17 -> A {
  param pd18 = 3000 ms
  param pi19 : s2 = 1
  mode retrig for 3000 ms set when tap7 clear when (pi19 == -1)
  when (tick[1] != 1)
  output x_y(0)
}
level out {
module main -> act6 {
  let let20 : bits[1] = G2
  when mono3
  output (-(if all(bits1(K1)) then K1 else ((prev(act6) & prev(act6)) * prev(act6))))
}
module hb_add -> act6 {
  param while = 500 ms
  param pi23 : s3 = 1
  let let24 : s8 = min(tick[3], (K1 - K1))
  let let25 : bits[24] = bits24(K1)
  when tap7
  output pi23
}
}
level L8 {
module I -> act4 {
  param pd9 = 1300 ms
  param pi10 : u31 = 0
  let let11 : s16 = K1
  mode retrig for 100 ms set when errno clear when mono3 refractory 3000 ms
  when mode
  output mode
}
module m12 -> A {
  param strlen = 800 ms
  param pi13 : u32 = 0
  mode retrig for strlen set when fall(mono3) clear when errno refractory strlen
  when bits24(pi13)[21]
  output b5(frac(pi13, pi13))
}
module m14 -> A {
  param pd15 = 300 ms
  let let16 : bits[32] = bits32(K1)
  mode retrig for pd15 set when tap7 clear when mono3 refractory pd15
  when (u24(mono3) >= 0)
  output x_y(0.0)
}
module m21 -> act6 {
  let let22 : bits[32] = (if (K1 > K1) then (if mono3 then bits32(K1) else bits32(K1)) else (bits32(K1) ^ 1189))
  let NULL : u4 = K1
  when mono3
  output first(G2)
}
}
A <- suppress((m12 > m17), m14, hold 200 ms) hold 300 ms
act6 <- inhibit(main, hb_add, hold 800 ms) > m21 hold 100 ms
level Add26 {
module m27[ix in 0..3, jx in 0..2] -> A {
  param pd28 = 100 ms
  let let29 : bits[31] = ((if mono3 then bits31(K1) else bits31(K1)) | bits31(K1))
  mode pulse for pd28 set when (not errno) clear when (u12(errno) == 1)
  when (tap7 or ((u8(errno) << ix) > u8(errno)))
  output (if tap7 then x_y(frac(K1, u24(mono3))) else x_y(0.5))
}
}
A <+ m27 below m12 as inhibitor hold 3000 ms
