# Flow meters like the real bench's (tests/data/whut-bench/README.md): their difference
# depends on the flow. On the bench it is -3.2 %, +1.6 % and +4.9 % of the flow at 0.80, 1.17 and
# 1.65 m3/h, about -3.5e-5 m3/s + 0.126 Q. Here the outlet meter's span is 12.6 % low with an
# offset of +5.4e-4 m3/s (the bench's offset scaled to this pipe's flow): the meters differ by
# 0.9 % of the flow at pump speed 0.80 and by 1.6 % at 0.86, so a change of the operating point
# moves their difference by 0.8 % of the flow, as a 1 % leak would.
# Leak-free for 6 h on config/prototype-sim.yaml's plant, with an operating-point change every
# 30 to 60 minutes (pump speed steps within 0.75-0.90: a fixed pseudo-random sequence, 0.01
# resolution, each change at least 0.03, the same in every *-leak-free-6h.yaml of this
# directory). The detector must raise no alarm. The leak template is bench-like-meters.yaml.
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
  q_out: {gain_error: -0.126, bias: 5.4e-4}
