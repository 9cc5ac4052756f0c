# The 10 km line of config/examples/long-line-sim.yaml at its one operating point: an hour
# leak-free, then a 2 % leak (2.0e-3 m3/s of 0.1) at 5 000 m opened over 30 s, open for 30
# minutes. The template of a sweep: `leaksim sweep` moves and resizes the leak.
duration_s: 5400
seed: 1
leaks:
  - {t_s: 3600, position_m: 5000.0, flow_m3s: 2.0e-3, opening_s: 30}
