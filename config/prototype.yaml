# leakd on the CINVESTAV plastic pipeline prototype (Begovich et al. 2012), NI PCI-6014 board.
# Every value in SI units. docs/algorithm.md "The prototype" gives the provenance of each (paper/derived/chosen).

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

daq:                          # NI PCI-6014 through Comedi (docs/algorithm.md "The prototype"); hal/, docs/operations.md
  driver: comedi              # comedi | sim | replay
  device: /dev/comedi0
  board: {ai_channels: 16, ao_channels: 2}   # the PCI-6014: 16 AI, 2 AO, 16 bit
  ai: {min_v: -10.0, max_v: 10.0, aref: ground}   # the smallest board range holding this span is used
  ao: {min_v: -10.0, max_v: 10.0, aref: ground}
  settle_s: 0.0               # extra wait before each conversion (< 100 us, comedi's INSN_WAIT limit)
  lock: true                  # comedi_lock the AI and AO subdevices: no other program may use them
  require_calibration: true   # refuse to start without comedi_calibrate's file (docs/operations.md)
  # calibration_file: /var/lib/comedi/calibrations/...   # default: comedilib's path for the board
  inputs:                     # 4-20 mA through I->V converters (250 ohm: 1-5 V); value at 4 and 20 mA
    q_in:  {channel: 0, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 0.006}   # flow 0-6 L/s (paper)
    q_out: {channel: 1, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 0.006}
    h_in:  {channel: 2, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 7.0}     # head 0-7 m (paper)
    h_out: {channel: 3, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 7.0}
  namur: {open_loop_below_ma: 3.6, measure_min_ma: 3.8, measure_max_ma: 20.5, short_above_ma: 21.0}
  # The PCI-6014 has 2 AO channels for 3 valves: V-1 and V-2 are driven by the board (V->I
  # converters 0-10 V -> 0-20 mA, 4-20 mA = 2-10 V); V-3 has no drive and is operated by hand,
  # so leakd refuses remote commands for it. Swap the valve names to test V-3 remotely.
  outputs:
    - {valve: V-1, channel: 0, volts_per_ma: 0.5, offset_v: 0.0, clamp_v: [0.0, 10.0], safe_open_percent: 0.0}
    - {valve: V-2, channel: 1, volts_per_ma: 0.5, offset_v: 0.0, clamp_v: [0.0, 10.0], safe_open_percent: 0.0}
  failures:
    read_retries: 1           # a failed read is retried once in the same cycle
    max_consecutive: 10       # failed cycles before the outputs go safe and the device is reopened

daemon:                       # leakd (docs/operations.md): socket, permissions, real-time thread
  socket: {path: /run/leakd/leakd.sock, mode: "0660", group: leakd}   # docs/protocol.md
  operator_group: leakd-operators   # may open/close test valves, ack and rearm (and root)
  valve_tests:
    allowed: false            # a site allows them explicitly (the leak tests of the paper)
    max_duration_s: 900       # every opening closes by itself after at most this
    default_duration_s: 300
  rt:
    priority: 80              # SCHED_FIFO, as cyclictest's -p
    required: false           # true: refuse to run without SCHED_FIFO and locked memory
    # cpus: [1]               # pin the loop to a CPU (isolcpus= keeps others off it)
    lock_memory: true
    stack_prefault_bytes: 262144
    max_consecutive_misses: 5 # missed deadlines in a row before the outputs go safe
    histogram_bins: 10000     # 1 us bins up to 10 ms, as cyclictest -h 10000
  clients: {max_clients: 128, max_line_bytes: 65536, queue_messages: 1024}
  estimate_decimation: 1      # estimate events every cycle unless a client asks for fewer
  status_period_s: 5.0        # systemd STATUS= line
  log_level: info             # journald under systemd, else stderr; log_file: adds a file

recording:                    # every cycle to CSV (a superset of docs/recording.md's contract, docs/operations.md)
  enabled: true
  dir: /var/lib/leakd/recordings
  max_file_bytes: 268435456   # a new file past 256 MiB (about a day at 0.118 s)
  max_file_age_s: 86400       # or past a day
  flush_period_s: 1.0         # a crash loses at most this much
  max_files: 60               # the oldest are deleted beyond this count
