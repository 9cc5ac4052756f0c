duration_s: 10.0
pump: [{t_s: 0.0, speed: 1.0}]
leaks: [{t_s: 1.0, valve: V-9}]
