# leakd on the simulated prototype: the pipe, valves and detector of config/prototype.yaml
# (copied verbatim; tests/unit/common/test_plant_config.cpp checks they stay identical) on
# SimDaq, the board with the simulated plant (src/plant, docs/plant.md) behind it. The default
# configuration of the demo and of the hardware-in-the-loop tests.

pipe:
  length_m: 85.0              # Z: equivalent straight length between the sensor pairs (paper)
  diameter_m: 0.0635          # inner diameter (paper)
  wall_thickness_m: 0.00635   # e (derived: (0.0762 - 0.0635)/2)
  wall_modulus_pa: 1.38e9     # E (derived: gives b = 360 m/s, i.e. dt = 0.118 s at N = 2)
  gravity_ms2: 9.81
  # wave_speed_ms: 360.0      # a measured b overrides eq. (3)
  fluid:
    density_kgm3: 1000.0
    bulk_modulus_pa: 2.2e9
    kinematic_viscosity_m2s: 1.0e-6
  positions:                  # (real, equivalent) pairs (paper, Table 2): real = along the pipe
    - {real_m: 0.0,   equivalent_m: 0.0}    # inlet sensors
    - {real_m: 16.15, equivalent_m: 20.0}   # V-1
    - {real_m: 32.45, equivalent_m: 42.0}   # V-2
    - {real_m: 48.75, equivalent_m: 64.5}   # V-3
    - {real_m: 64.5,  equivalent_m: 85.0}   # outlet sensors

valves:                       # leak-test servo valves, 1/2", 30 s stroke, 4-20 mA (paper)
  - {name: V-1, position_m: 20.0, real_m: 16.15, diameter_m: 0.0127, opening_time_s: 30.0}
  - {name: V-2, position_m: 42.0, real_m: 32.45, diameter_m: 0.0127, opening_time_s: 30.0}
  - {name: V-3, position_m: 64.5, real_m: 48.75, diameter_m: 0.0127, opening_time_s: 30.0}

detector:
  reaches: 2                  # N (paper): dt = Z/(N b) = 0.118 s
  sample_period_s: 0.118      # paper
  filter_alpha: 0.95          # alpha of (31)
  startup_s: 60.0             # observer and friction warm-up, no alarm
  fault_recovery_s: 30.0      # warm-up after a failed signal is good again
  max_gap_samples: 12         # this many failed samples in a row are bridged, not a fault: a real meter's spike and its tail last up to 1.2 s (tests/data/whut-bench)
  learning:                   # beyond the paper: learnt while MONITORING, frozen at the alarm
    enabled: true             # false (and friction_law scalar, isolation exact): the paper's scheme
    time_constant_s: 3600.0   # exponential window of the leak-free statistics (a plain mean for the first hour)
    delay_s: 60.0             # they lag the data by this: a leak's onset is never learnt
    min_s: 60.0               # and are used after this much leak-free data
    correlation_s: 60.0       # correlation time of the learnt friction, for the uncertainty of its mean
    flow_offset: true         # learn and remove the meters' differential offset
    flow_offset_slope_max: 0.2 # prior std of d(offset)/dQ: two meters' span errors move their difference with the flow (the real bench: 0.126)
    flow_offset_split: true   # after the alarm each meter carries half of that slope as the leak moves its flow
    balance_guard_sigmas: 3.5 # a step of the balance beyond 3.5 std of its 10 s mean is held from the learning (a leak not yet found)
    balance_guard_window_s: 10.0
    balance_guard_hold_s: 600.0 # ... for at most this long: then it is the meters'
    balance_confirms_alarm: true # no alarm while the balance is below its leak-free mean (a leak loses water)
    level_trend: auto         # the friction level's slope after the alarm fitted with the position, the learnt slope its prior; with the temperatures read, the level held and the interval widened by it
    level_slope_resolved_sigmas: 5 # a learnt slope 5 standard errors from none is real: the prior doubts it by no more
    exponent_resolved_sigmas: 7 # the friction law's exponent learnt across operating points replaces the shape's once 7 standard errors from it
    adaptive_threshold: true  # a = min(floor, mean(Phi) - k std(Phi)): guideline 1 on line
    threshold_floor_leak_fraction: 0.0039  # floor: Phi of a 0.39 % leak at the middle, -(m+1)(rho Q/2)^2
    threshold_default_leak_fraction: 0.10  # until learnt: Phi of a 10 % leak (real meters differ by up to 5 %)
    threshold_min_s: 60.0     # the learnt threshold once Phi has this much leak-free data
    threshold_sigmas: 20.0    # k
  friction_law:               # after the alarm, in the observer and the isolation
    model: swamee_jain        # the law's shape: scalar (the paper's frozen f), swamee_jain or power
    exponent: 0.2             # n of the power law f = c Re^-n
    exponent_std: 0.12        # the exponent's uncertainty where one operating point says nothing of it: constant f (n = 0) to a smooth pipe's (0.25); in the interval
  correlation:                # (15)-(16)
    lambda: 0.99
    shifts: 10                # m
    threshold: -6.0e-9        # a, (m3/s)^2
  isolation:                  # (17)-(19)
    method: steady_state      # steady_state (beyond the paper) | exact (17) | linearised | sign_free
    mu: 0.995
    shifts: 0                 # autocorrelation shifts averaged in (18)
    settle_s: 60.0            # after the alarm: the valve opens in 30 s, the filters follow
    window_samples: 300       # mean and spread of the position over this window
    steady:                   # steady_state isolation
      batch_s: 60.0           # batch means for the confidence interval: longer than the noise correlation
  steadiness:                 # steady or transient, from the learnt noise (docs/algorithm.md)
    block_s: 5.0              # block means of the filtered signals
    sigmas: 5.0               # a block mean moving by more than this many noise spreads: transient
    noise_time_constant_s: 600.0  # the spread of a block mean's change is learnt over this
    holdoff_s: 10.0           # and blocks this soon after a transient are left out
  magnitude:
    window_samples: 200       # n_w of (20)
  friction:
    initial: datasheet        # datasheet | swamee_jain
    datasheet: 0.019          # f0 (chosen)
    roughness_m: 4.5e-5       # for initial: swamee_jain
    zeta: 0.05                # (28)
    min_flow_m3s: 5.0e-4      # guard on beta of (21)-(22): no estimate below this flow
    f_min: 0.005              # estimates outside [f_min, f_max] are discarded
    f_max: 0.1
    freeze_window_samples: 170   # W of (29)
    freeze_offset_samples: 127   # omega0 of (29)
  checks:                     # plausibility beyond NAMUR NE 43 (the HAL's)
    q_in:  {min: -0.0005, max: 0.0065, max_step: 0.001, spike_sigmas: 10, spike_samples: 5, stuck_samples: 85}
    q_out: {min: -0.0005, max: 0.0065, max_step: 0.001, spike_sigmas: 10, spike_samples: 5, stuck_samples: 85}
    h_in:  {min: -0.5, max: 7.5, max_step: 1.0, spike_samples: 5, stuck_samples: 85}
    h_out: {min: -0.5, max: 7.5, max_step: 1.0, spike_samples: 5, stuck_samples: 85}

daq:                          # SimDaq: the 4-20 mA scaling of config/prototype.yaml's inputs
  driver: sim
  sim:
    scenario: scenarios/experiment1.yaml

plant:                        # the simulated plant (docs/configuration.md, docs/plant.md)
  reaches: 68                 # fine grid: dz = 1.25 m, time step dz/b = 3.47 ms
  friction:                   # quasi-steady, per reach from its own Reynolds number
    model: swamee_jain        # swamee_jain | constant (then f: ...)
    roughness_m: 4.4e-5       # f = 0.0214 at 4.6 L/s (docs/algorithm.md "Experiment 1": 0.02144)
  upstream:                   # pump on a VFD: H = suction + s^2*H0 + s*a1*Q - a2*Q|Q|
    type: pump                # pump | reservoir (then head_m: ...)
    suction_head_m: 1.383     # supply tank level
    shutoff_head_m: 9.0       # H0 at full speed
    linear_coeff: 0.0         # a1, s/m^2
    quadratic_coeff: 1.3525e5 # a2, s^2/m^5, with the loss up to the inlet sensors
    acceleration_time_s: 50.0 # VFD ramp 0 -> full speed: a 0.06 step takes 3 s
  downstream:                 # outlet into the return tank: H = tank + K*Q|Q|
    type: outlet              # outlet | demand (flow_m3s) | valve (flow_m3s, downstream_head_m, closure)
    tank_head_m: 0.3
    loss_coeff: 4.2533e4      # K, s^2/m^5: h_out = 1.20 m at 4.6 L/s, 1.32 m at 4.9 L/s
  leak_opening_s: 30.0        # opening ramp of a leak given by position (the valves' 30 s)
  valve_emitter_coeff: 5.0e-5 # every leak valve at 100 %: Q = C*sqrt(H): 1.0e-4 m3/s at V-1, speed 0.86
  # valves: {V-2: {emitter_coeff: 5.0e-5}}   # per valve, by name
  sensors:                    # instruments; ranges default to the daq inputs' at_4ma/at_20ma
    q_in:  {rise_time_s: 0.0, update_period_s: 0.05, noise_std: 1.0e-5, slow_noise_std: 5.0e-7, slow_noise_time_s: 60.0, speed_gain: 1.0, bias: 0.0}
    q_out: {rise_time_s: 0.0, update_period_s: 0.05, noise_std: 1.0e-5, slow_noise_std: 5.0e-7, slow_noise_time_s: 60.0, speed_gain: 1.0, bias: 0.0}
    h_in:  {rise_time_s: 0.06, update_period_s: 0.0, noise_std: 3.0e-3, slow_noise_std: 2.0e-4, slow_noise_time_s: 60.0, speed_gain: 1.0, bias: 0.0}
    h_out: {rise_time_s: 0.06, update_period_s: 0.0, noise_std: 3.0e-3, slow_noise_std: 2.0e-4, slow_noise_time_s: 60.0, speed_gain: 1.0, bias: 0.0}
    saturation_low_ma: 3.8    # a transmitter clips its output here (NAMUR NE 43)
    saturation_high_ma: 20.5
  faults:                     # what a failed instrument does, unless a scenario's fault says
    open_loop_ma: 0.0
    short_ma: 25.0
    spike_amplitude: 0.5      # fraction of the span
    spike_width_s: 0.1
    spike_interval_s: 5.0     # mean (Poisson)
    drift_rate: 1.0e-3        # fraction of the span per second
  numerics:
    friction_table_points: 8192
    friction_table_max_velocity_ms: 8.0

daemon:                       # leakd on the simulated plant (docs/operations.md): valve tests on
  socket: {path: /run/leakd/leakd.sock, mode: "0660"}   # the demo and the tests pass --socket
  operator_group: leakd-operators
  valve_tests: {allowed: true, max_duration_s: 900, default_duration_s: 600}
  rt: {priority: 80, required: false, max_consecutive_misses: 5, histogram_bins: 100000}   # 1 us bins to 100 ms

recording: {enabled: true, dir: /var/lib/leakd/recordings, flush_period_s: 1.0}
