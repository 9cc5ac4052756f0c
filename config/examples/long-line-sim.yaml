# leakd on a simulated 10 km steel line sampled at 1 s (a SCADA's rate): issue 13's long
# pipeline. The detector's grid does not fit the period at N = 2, so `detector.reaches: auto`
# takes model sub-steps (docs/algorithm.md, "The grid"); the plant runs on its own finer grid
# (200 reaches of 50 m). A reservoir feeds it through 10 km of DN300 to an outlet tank: 0.1 m3/s.
# Every value in SI units; the windows of the detector are in samples of 1 s.
#   leaksim run --config config/examples/long-line-sim.yaml --scenario config/examples/scenarios/long-line.yaml

pipe:
  length_m: 10000.0           # Z
  diameter_m: 0.3             # DN300
  wall_thickness_m: 0.008     # e
  wall_modulus_pa: 2.0e11     # steel
  wave_speed_ms: 1200.0       # measured b: overrides eq. (3)
  gravity_ms2: 9.81
  fluid:
    density_kgm3: 1000.0
    bulk_modulus_pa: 2.2e9
    kinematic_viscosity_m2s: 1.0e-6
  positions:
    - {real_m: 0.0,     equivalent_m: 0.0}
    - {real_m: 10000.0, equivalent_m: 10000.0}

valves: []

detector:
  reaches: auto               # 1 s does not fit 10 km at N = 2: N = 25 reaches, 3 model steps per sample
  sample_period_s: 1.0        # a SCADA's rate
  filter_alpha: 0.95          # alpha of (31)
  startup_s: 60.0             # observer and friction warm-up, no alarm
  fault_recovery_s: 30.0      # warm-up after a failed signal is good again
  max_gap_samples: 8          # this many failed samples in a row (about 1 s: a meter's spike) are bridged, not a fault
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
    min_flow_m3s: 1.0e-2      # guard on beta of (21)-(22): no estimate below this flow
    f_min: 0.005              # estimates outside [f_min, f_max] are discarded
    f_max: 0.1
    freeze_window_samples: 170   # W of (29)
    freeze_offset_samples: 127   # omega0 of (29)
  checks:                     # plausibility beyond NAMUR NE 43 (the HAL's)
    q_in:  {min: -0.01, max: 0.21, max_step: 0.02, spike_sigmas: 10, spike_samples: 5, stuck_samples: 30}
    q_out: {min: -0.01, max: 0.21, max_step: 0.02, spike_sigmas: 10, spike_samples: 5, stuck_samples: 30}
    h_in:  {min: -1.0, max: 155.0, max_step: 20.0, spike_samples: 5, stuck_samples: 30}
    h_out: {min: -1.0, max: 155.0, max_step: 20.0, spike_samples: 5, stuck_samples: 30}

daq:                          # SimDaq, 4-20 mA over the line's ranges
  driver: sim
  inputs:
    q_in:  {channel: 0, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 0.2}     # 0-0.2 m3/s
    q_out: {channel: 1, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 0.2}
    h_in:  {channel: 2, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 150.0}   # 0-150 m
    h_out: {channel: 3, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 150.0}
  outputs: []
  sim:
    scenario: scenarios/long-line.yaml

plant:
  reaches: 200                # dz = 50 m, time step dz/b = 42 ms
  friction:
    model: swamee_jain
    roughness_m: 4.5e-5       # commercial steel: f = 0.0165 at 0.1 m3/s
  upstream:
    type: reservoir
    head_m: 100.0
  downstream:                 # outlet tank: H = tank + K*Q|Q|
    type: outlet
    tank_head_m: 30.0
    loss_coeff: 1400.0        # with the line's 56 m of friction: 0.1 m3/s
  leak_opening_s: 30.0
  sensors:                    # the prototype's relative noise: flow 0.2 %, heads 0.05 m
    q_in:  {rise_time_s: 0.0, update_period_s: 0.0, noise_std: 2.0e-4, slow_noise_std: 1.0e-5, slow_noise_time_s: 60.0}
    q_out: {rise_time_s: 0.0, update_period_s: 0.0, noise_std: 2.0e-4, slow_noise_std: 1.0e-5, slow_noise_time_s: 60.0}
    h_in:  {rise_time_s: 0.06, update_period_s: 0.0, noise_std: 0.05, slow_noise_std: 3.0e-3, slow_noise_time_s: 60.0}
    h_out: {rise_time_s: 0.06, update_period_s: 0.0, noise_std: 0.05, slow_noise_std: 3.0e-3, slow_noise_time_s: 60.0}

recording: {enabled: false}
