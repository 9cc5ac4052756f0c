
daq:                          # the kernel's comedi_test board, used as a loopback (scripts/comedi-vm-test)
  driver: comedi
  device: /dev/comedi0
  board: {ai_channels: 8, ao_channels: 8}   # comedi_test: 8 AI, 8 AO, 16 bit, +-10 V and +-5 V
  ai: {min_v: -10.0, max_v: 10.0, aref: ground}
  ao: {min_v: -10.0, max_v: 10.0, aref: ground}
  lock: false                 # the plant's process writes and reads the same subdevices
  require_calibration: false  # comedi_test has no calibration
  inputs:                     # the plant writes AO 0-3; comedi_test returns them on AI 0-3
    q_in:  {channel: 0, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 0.006}
    q_out: {channel: 1, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 0.006}
    h_in:  {channel: 2, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 7.0}
    h_out: {channel: 3, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 7.0}
  outputs:                    # leakd writes AO 4-6; the plant reads them back on AI 4-6
    - {valve: V-1, channel: 4, volts_per_ma: 0.5, clamp_v: [0.0, 10.0], safe_open_percent: 0.0}
    - {valve: V-2, channel: 5, volts_per_ma: 0.5, clamp_v: [0.0, 10.0], safe_open_percent: 0.0}
    - {valve: V-3, channel: 6, volts_per_ma: 0.5, clamp_v: [0.0, 10.0], safe_open_percent: 0.0}
  failures: {read_retries: 1, max_consecutive: 10}
