# Robustness study (docs/algorithm.md, "Spikes"): study/reservoir-demand-friction-constant.yaml
# (TSNet's set-up: a reservoir at 5.0 m, a fixed outlet demand of 4.6 L/s, f constant) with no
# sensor noise at all, as an independent simulator's recording would be: the reservoir's head is
# constant from the first sample, the flows between the leak's ramp and the end. A stuck check
# that took every repeated value for a frozen transmitter called all four channels stuck and never
# left FAULT; a signal whose steps do not reverse as noise's do is no stuck sensor.
duration_s: 1200
seed: 1
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
plant:
  friction: {model: constant, f: 0.021}
  upstream: {type: reservoir, head_m: 5.0}
  downstream: {type: demand, flow_m3s: 4.6e-3}
sensors:                    # no white and no slow noise (the DAQ's grid kept)
  q_in:  {noise_std: 0.0, slow_noise_std: 0.0}
  q_out: {noise_std: 0.0, slow_noise_std: 0.0}
  h_in:  {noise_std: 0.0, slow_noise_std: 0.0}
  h_out: {noise_std: 0.0, slow_noise_std: 0.0}
