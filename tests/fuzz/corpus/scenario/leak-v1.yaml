# A leak through valve V-1: the operating point of experiment 1 (speed 0.80, raised to 0.86
# at 200 s), then at 600 s V-1 is commanded fully open; its actuator strokes in 30 s. Every
# valve has the same coefficient (plant.valve_emitter_coeff): V-1 sees a head that passes
# about 1.0e-4 m3/s, 2.0 % of the flow.
duration_s: 1200
seed: 11
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, valve: V-1, open_percent: 100}
