# Accuracy study (docs/algorithm.md, "The law's exponent"): the plant's friction constant (the
# paper's model, and TSNet's), run at one operating point: the pump at 0.86 from the start, no
# operating-point change, so that the data say nothing of how the friction follows the flow and
# the law's shape keeps its own exponent. Otherwise study/friction-constant.yaml (experiment 1).
# The template of a sweep.
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
plant:
  friction: {model: constant, f: 0.02125}
