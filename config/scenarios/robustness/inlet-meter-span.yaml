# The meters' difference of config/scenarios/instruments/bench-like-meters.yaml (the real bench's
# -3.5e-5 m3/s + 0.126 Q, scaled to this pipe) carried by the inlet meter instead: it reads
# 12.6 % high with an offset of -5.4e-4 m3/s, and the outlet meter is exact. The data do not tell
# which meter is off: with meter-spans-both.yaml and bench-like-meters.yaml it brackets what the
# isolation's even split of the offset's slope does (docs/algorithm.md, "The meters' offset and
# the flow").
# Otherwise experiment 1 (config/scenarios/experiment1.yaml): the pump sped up from 0.80 to 0.86
# at 200 s, a 1.0e-4 m3/s leak (2 %) at z = 20 m opening over 30 s at 600 s, 1200 s in all. The
# template of a sweep: `leaksim sweep` moves and resizes the leak.
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
sensors:
  q_in: {gain_error: 0.126, bias: -5.4e-4}
