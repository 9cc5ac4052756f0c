duration_s: 5.0
seed: 7
plant:
  reaches: 8
  upstream: {type: reservoir, head_m: 6.0}
  downstream: {type: valve, flow_m3s: 0.004, closure: {law: orifice, t_s: 1.0, duration_s: 1.0}}
sensors:
  q_in: {noise_std: 0.0, bias: 1.0e-5}
leaks: [{t_s: 1.0, position_m: 30.0, emitter_coeff: 1.0e-5}]
valve_commands: [{t_s: 2.0, valve: V-2, open_percent: 50.0}]
