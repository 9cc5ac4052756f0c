# Both flow meters' spans off, in opposite directions: the inlet meter reads 6.3 % high and the
# outlet meter 6.3 % low, with offsets of -2.7e-4 and +2.7e-4 m3/s (plant.sensors.<ch>.gain_error
# and bias, docs/plant.md 5). Their difference is that of bench-like-meters.yaml (the real bench's
# -3.5e-5 m3/s + 0.126 Q, scaled to this pipe), shared by the two meters instead of carried by
# one: a leak's change of either flow is misread by 6.3 % of it.
# On config/prototype-sim.yaml's plant, otherwise experiment 1 (config/scenarios/experiment1.yaml):
# the pump sped up from 0.80 to 0.86 at 200 s, a 1.0e-4 m3/s leak (2 %) at z = 20 m opening over
# 30 s at 600 s, 1200 s in all. The template of a sweep: `leaksim sweep` moves and resizes the
# leak. The leak-free 6 h version is meter-spans-both-leak-free-6h.yaml.
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
sensors:
  q_in:  {gain_error: 0.063, bias: -2.7e-4}
  q_out: {gain_error: -0.063, bias: 2.7e-4}
