# Accuracy study (docs/algorithm.md, "The law's exponent"): study/friction-constant.yaml (a
# constant f, the paper's and TSNet's model, on experiment 1) with the instruments of
# instruments/combined.yaml: head noise 0.02 m rounded to 0.01 m, every reading held for three
# periods, both meters damped 2 s, the water warming by 2 degC/h. The template of a sweep.
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
sensors:
  q_in:  {time_constant_s: 2.0, hold_s: 0.354}
  q_out: {time_constant_s: 2.0, hold_s: 0.354}
  h_in:  {noise_std: 0.02, quantum: 0.01, hold_s: 0.354}
  h_out: {noise_std: 0.02, quantum: 0.01, hold_s: 0.354}
temperature:   # +2 degC/h from 20 degC
  - {t_s: 0,    celsius: 20.0}
  - {t_s: 3600, celsius: 22.0}
plant:
  friction: {model: constant, f: 0.02125}
