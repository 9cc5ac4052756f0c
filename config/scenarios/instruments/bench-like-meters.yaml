# Flow meters like the real bench's (tests/data/whut-bench/README.md): their difference
# depends on the flow. On the bench it is -3.2 %, +1.6 % and +4.9 % of the flow at 0.80, 1.17 and
# 1.65 m3/h, about -3.5e-5 m3/s + 0.126 Q. Here the outlet meter's span is 12.6 % low with an
# offset of +5.4e-4 m3/s (the bench's offset scaled to this pipe's flow): the meters differ by
# 0.9 % of the flow at pump speed 0.80 and by 1.6 % at 0.86, so a change of the operating point
# moves their difference by 0.8 % of the flow, as a 1 % leak would.
# On config/prototype-sim.yaml's plant, otherwise experiment 1 (config/scenarios/experiment1.yaml):
# the pump sped up from 0.80 to 0.86 at 200 s, a 1.0e-4 m3/s leak (2 %) at z = 20 m opening over
# 30 s at 600 s, 1200 s in all. The template of a sweep: `leaksim sweep` moves and resizes the
# leak. The leak-free 6 h version is bench-like-meters-leak-free-6h.yaml.
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
sensors:
  q_out: {gain_error: -0.126, bias: 5.4e-4}
