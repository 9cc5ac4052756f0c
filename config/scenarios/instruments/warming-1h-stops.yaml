# warming-1h.yaml with a drift that changes after the data: the water warms by 2 degC per hour
# from 20 degC for the hour before the leak, then stays at 22 degC. The slope learnt before the
# leak is then wrong after it, and the interval must say so (docs/algorithm.md, "The level's slope
# after the alarm", A6).
# On config/prototype-sim.yaml's plant: the pump sped up from 0.80 to 0.86 at 200 s, a
# 1.0e-4 m3/s leak (2 %) at z = 20 m opening over 30 s at 3600 s, 4200 s in all. The template of
# a sweep: `leaksim sweep` moves and resizes the leak.
duration_s: 4200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 3600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
temperature:   # +2 degC/h from 20 degC to 22 degC at 3600 s (held beyond its ends)
  - {t_s: 0,    celsius: 20.0}
  - {t_s: 3600, celsius: 22.0}
