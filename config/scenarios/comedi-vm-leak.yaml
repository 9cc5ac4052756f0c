# Experiment 1 (docs/algorithm.md "Experiment 1") for the real Comedi test (scripts/comedi-vm-test): the
# operating point is raised at 200 s, and at 600 s leakd opens V-1 (20 m, ~2 % of the flow)
# through its analog output; the plant reads the drive back through the comedi_test loopback
# and the valve opens over its 30 s stroke. Scored as in issue 3 (alarm within 60 s,
# |position error| <= 2.5 m). Not shortened: the guest runs the 900 s in about 10 s, and with
# the leak at 120 s the friction estimate has not settled (a 0.2 % friction error moves the
# position by about 4 m, docs/algorithm.md "Sensitivities").
duration_s: 900
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
valve_commands:
  - {t_s: 600, valve: V-1, open_percent: 100}
