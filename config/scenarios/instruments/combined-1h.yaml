# The instruments of combined.yaml (head noise 0.02 m, heads rounded to 0.01 m, readings held
# for three periods, flow meters damped 2 s, the water warming by 2 degC per hour) on a pipe that
# has run leak-free for an hour: the level's slope is then learnt before the leak
# (docs/algorithm.md, "The level's slope after the alarm").
# On config/prototype-sim.yaml's plant: the pump sped up from 0.80 to 0.86 at 200 s, a
# 1.0e-4 m3/s leak (2 %) at z = 20 m opening over 30 s at 3600 s, 4200 s in all; the water
# keeps warming through the leak. The template of a sweep: `leaksim sweep` moves and resizes the
# leak. Leak-free, the 6 h of combined-leak-free-6h.yaml.
duration_s: 4200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 3600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
sensors:
  q_in:  {time_constant_s: 2.0, hold_s: 0.354}
  q_out: {time_constant_s: 2.0, hold_s: 0.354}
  h_in:  {noise_std: 0.02, quantum: 0.01, hold_s: 0.354}
  h_out: {noise_std: 0.02, quantum: 0.01, hold_s: 0.354}
temperature:   # +2 degC/h from 20 degC
  - {t_s: 0,    celsius: 20.0}
  - {t_s: 7200, celsius: 24.0}
