# leakd's demo and hardware-in-the-loop tests: the operating point of experiment 1 raised
# (pump speed 0.86, about 4.9 L/s) and held, no scripted leak: the leak is the operator's, a test
# valve opened through `leakctl valve open V-1` (plant.valve_emitter_coeff: about 1e-4 m3/s).
duration_s: 7200
seed: 21
pump:
  - {t_s: 0, speed: 0.86}
