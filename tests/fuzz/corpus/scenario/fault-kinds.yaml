duration_s: 20.0
pump: [{t_s: 0.0, speed: 1.0}]
faults:
  - {t_s: 1.0, channel: q_in, kind: spike, amplitude: 2.0, width_s: 0.2, interval_s: 1.0}
  - {t_s: 2.0, channel: h_out, kind: drift, rate: 0.1, duration_s: 5.0}
  - {t_s: 3.0, channel: q_out, kind: short, current_ma: 25.0}
  - {t_s: 4.0, channel: h_in, kind: stuck}
