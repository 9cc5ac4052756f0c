# The water warming by 2 degC per hour from 20 degC (warming.yaml) on a pipe that has run
# leak-free for an hour: the friction level's slope is then learnt from the data before the leak
# (docs/algorithm.md, "The level's slope after the alarm"), not only fitted from the data after.
# On config/prototype-sim.yaml's plant: the pump sped up from 0.80 to 0.86 at 200 s, a
# 1.0e-4 m3/s leak (2 %) at z = 20 m opening over 30 s at 3600 s, 4200 s in all; the water
# keeps warming through the leak. The template of a sweep: `leaksim sweep` moves and resizes the
# leak. Leak-free, the 6 h of warming-leak-free-6h.yaml.
duration_s: 4200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 3600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
temperature:   # +2 degC/h from 20 degC (piecewise linear, held beyond its ends)
  - {t_s: 0,    celsius: 20.0}
  - {t_s: 7200, celsius: 24.0}
