# leakd on the WHUT liquid-pipeline test bench (tests/data/whut-bench/README.md): 144 m of DN40
# 304 stainless steel (42 mm inside, 3 mm wall), two electromagnetic flow meters and two pressure
# transmitters (0.2-1.4 MPa) at 10 Hz. Every value in SI units. Undocumented by the bench, and so
# chosen here: the wave speed (eq. 3 for the steel pipe: 1 379 m/s), the taps' positions (the
# ends of the 144 m), the 4-20 mA ranges and the checks. No leak valves are driven. Replay its
# recordings with
#   leaksim replay --config config/examples/whut-bench.yaml --input tests/data/whut-bench/run2-2pumps.csv
# (docs/accuracy.md, "The real bench").

pipe:
  length_m: 144.0             # Z: the loop between the two sensor pairs (assumed: its ends)
  diameter_m: 0.042           # DN40 inner diameter
  wall_thickness_m: 0.003
  wall_modulus_pa: 1.93e11    # 304 stainless steel: b = 1 379 m/s by eq. (3)
  gravity_ms2: 9.80665
  fluid:
    density_kgm3: 998.2
    bulk_modulus_pa: 2.2e9
    kinematic_viscosity_m2s: 1.0e-6
  positions:
    - {real_m: 0.0,   equivalent_m: 0.0}
    - {real_m: 144.0, equivalent_m: 144.0}

valves: []

detector:
  reaches: auto               # N and the model steps per sample chosen to fit 0.1 s (docs/algorithm.md, "The grid")
  sample_period_s: 0.1        # the bench's 10 Hz
  filter_alpha: 0.95          # alpha of (31)
  startup_s: 60.0             # observer and friction warm-up, no alarm
  fault_recovery_s: 30.0      # warm-up after a failed signal is good again
  max_gap_samples: 12         # this many failed samples in a row are bridged, not a fault: an outlet-meter spike and its tail last up to 1.2 s here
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
    datasheet: 0.028          # f0: Blasius at Re = 14 000 (0.33 m/s in 42 mm)
    roughness_m: 1.5e-6       # for initial: swamee_jain (drawn stainless steel)
    zeta: 0.05                # (28)
    min_flow_m3s: 5.0e-5      # guard on beta of (21)-(22): no estimate below this flow (the bench runs 2.2-4.6e-4 m3/s)
    f_min: 0.005              # estimates outside [f_min, f_max] are discarded
    f_max: 0.1
    freeze_window_samples: 170   # W of (29)
    freeze_offset_samples: 127   # omega0 of (29)
  checks:                     # plausibility beyond NAMUR NE 43 (the HAL's)
    q_in:  {min: -0.0001, max: 0.0018, max_step: 0.0005, spike_sigmas: 10, spike_samples: 5, stuck_samples: 100}
    q_out: {min: -0.0001, max: 0.0018, max_step: 0.0005, spike_sigmas: 10, spike_samples: 5, stuck_samples: 100}
    h_in:  {min: -1.0, max: 145.0, max_step: 10.0, spike_samples: 5, stuck_samples: 100}
    h_out: {min: -1.0, max: 145.0, max_step: 10.0, spike_samples: 5, stuck_samples: 100}

daq:
  driver: replay              # the bench's recordings; comedi with a board wired as below
  inputs:                     # 4-20 mA, 250 ohm; value at 4 and 20 mA
    q_in:  {channel: 0, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 0.0016667}   # 0-6 m3/h
    q_out: {channel: 1, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 0.0016667}
    h_in:  {channel: 2, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 142.97}      # 0-1.4 MPa of water
    h_out: {channel: 3, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 142.97}
  outputs: []

recording:
  enabled: false
