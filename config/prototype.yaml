# leakd on the CINVESTAV plastic pipeline prototype (Begovich et al. 2012), NI PCI-6014 board.
# Every value in SI units. ALGORITHM.md §9 gives the provenance of each (paper/derived/chosen).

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
  correlation:                # (15)-(16)
    lambda: 0.99
    shifts: 10                # m
    threshold: -6.0e-9        # a, (m3/s)^2
  isolation:                  # (17)-(19)
    method: exact             # exact | linearised | sign_free
    mu: 0.995
    shifts: 0                 # autocorrelation shifts averaged in (18)
    settle_s: 60.0            # after the alarm: the valve opens in 30 s, the filters follow
    window_samples: 300       # mean and spread of the position over this window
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
    q_in:  {min: -0.0005, max: 0.0065, max_step: 0.001, spike_samples: 5, stuck_samples: 85}
    q_out: {min: -0.0005, max: 0.0065, max_step: 0.001, spike_samples: 5, stuck_samples: 85}
    h_in:  {min: -0.5, max: 7.5, max_step: 1.0, spike_samples: 5, stuck_samples: 85}
    h_out: {min: -0.5, max: 7.5, max_step: 1.0, spike_samples: 5, stuck_samples: 85}
