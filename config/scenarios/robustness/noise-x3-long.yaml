# Robustness of issue 4 (noise x3, white and slow) on a pipe that has run leak-free for an hour
# and a leak left open for half an hour. With three times the noise the position's error is set
# by the meters' slow noise averaged over the data before and after the leak's onset
# (docs/accuracy.md §3): experiment 1's nine minutes each way are not enough data, an hour and
# half an hour are. The template of a sweep: the leak is moved and resized by `leaksim sweep`.
duration_s: 5400
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 3600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
sensors:   # three times config/prototype-sim.yaml's noise
  q_in:  {noise_std: 3.0e-5, slow_noise_std: 1.5e-6}
  q_out: {noise_std: 3.0e-5, slow_noise_std: 1.5e-6}
  h_in:  {noise_std: 9.0e-3, slow_noise_std: 6.0e-4}
  h_out: {noise_std: 9.0e-3, slow_noise_std: 6.0e-4}
