# A broken loop on the outlet pressure transmitter: from 400 s to 520 s h_out carries no current
# (0 mA, below NAMUR's 3.6 mA), then it is good again. No leak: the detector must report FAULT,
# raise no leak alarm, and resume monitoring after the fault clears.
duration_s: 1200
seed: 3
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
faults:
  - {t_s: 400, channel: h_out, kind: open_loop, duration_s: 120}
