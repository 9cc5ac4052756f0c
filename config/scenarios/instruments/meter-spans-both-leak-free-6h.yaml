# Both flow meters' spans off, in opposite directions: the inlet meter reads 6.3 % high and the
# outlet meter 6.3 % low, with offsets of -2.7e-4 and +2.7e-4 m3/s: the meters' difference of
# bench-like-meters.yaml shared by the two meters.
# Leak-free for 6 h on config/prototype-sim.yaml's plant, with an operating-point change every
# 30 to 60 minutes (pump speed steps within 0.75-0.90: a fixed pseudo-random sequence, 0.01
# resolution, each change at least 0.03, the same in every *-leak-free-6h.yaml of this
# directory). The detector must raise no alarm. The leak template is meter-spans-both.yaml.
duration_s: 21600
seed: 2
pump:
  - {t_s:     0, speed: 0.80}
  - {t_s:  2700, speed: 0.83}
  - {t_s:  5760, speed: 0.86}
  - {t_s:  7800, speed: 0.75}
  - {t_s: 10260, speed: 0.90}
  - {t_s: 12540, speed: 0.82}
  - {t_s: 15360, speed: 0.75}
  - {t_s: 18420, speed: 0.79}
sensors:
  q_in:  {gain_error: 0.063, bias: -2.7e-4}
  q_out: {gain_error: -0.063, bias: 2.7e-4}
