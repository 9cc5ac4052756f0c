# Accuracy study (docs/algorithm.md, "The law's exponent"): study/friction-constant.yaml (a
# constant f, the paper's and TSNet's model, on experiment 1) with the heads' white noise at
# 0.02 m, as instruments/head-noise-0.02.yaml. The template of a sweep.
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
plant:
  friction: {model: constant, f: 0.02125}
sensors:
  h_in:  {noise_std: 0.02}
  h_out: {noise_std: 0.02}
