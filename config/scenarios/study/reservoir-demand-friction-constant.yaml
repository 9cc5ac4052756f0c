# Accuracy study (docs/algorithm.md, "The exponent's uncertainty"): TSNet's set-up
# (shared reference traces, tests/data/tsnet): a reservoir at 5.0 m, a fixed outlet demand of
# 4.6 L/s, the friction constant (f = 0.021), one operating point all run. Nothing tells how the
# friction follows the flow, the leak raises the inlet's flow alone, and an error of the law's
# exponent δn moves the position by about δn·z/2: the law's shape (Swamee–Jain, n ≈ 0.115 here)
# places a leak at 75 m about 4.5 m short. The interval counts the exponent's uncertainty
# (detector.friction_law.exponent_std) and covers it. The template of a sweep.
duration_s: 1200
seed: 1
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
plant:
  friction: {model: constant, f: 0.021}
  upstream: {type: reservoir, head_m: 5.0}
  downstream: {type: demand, flow_m3s: 4.6e-3}
