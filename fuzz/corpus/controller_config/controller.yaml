# An `mla control` configuration (docs/plc.md, "Running the controller"): the DCMA on the PLC
# simulator's default endpoints (`mla plant serve`). Relative paths are relative to this file.
scenario: dcma-sine-predicted   # the connection's settings: arm, procedure, planner, predictor, watchdogs
# arm_file: arms/my-arm.yaml    # your arm (a calibrated one carries its calibration: section)
# predictor_model: models/my-sea.json   # a model of `mla predict train`
cycle_s: 0.03                   # the PLC cycle T_e [s]
time_scale: 1                   # K: 1 on a real arm
real_time: true                 # ask for SCHED_FIFO and mlockall (a warning when refused)
real_time_priority: 80
deadline_misses_to_stop: 5      # misses in a row that stop the arm
plc:
  endpoint: 127.0.0.1:1502
  response_timeout_s: 0.01      # per Modbus transaction
  reconnect_interval_s: 0         # a failed link reconnects at the next cycle
  heartbeat_cycles: 3           # no new PLC heartbeat for this many cycles: link lost, the arm stops
  registers: {input_base: 0, holding_base: 0, coil_base: 0, word_order: high_word_first, unit_id: 1}
total_station: {endpoint: 127.0.0.1:1503, rate_hz: 10, reply_timeout_s: 0.2}
imu: {endpoint: 127.0.0.1:1504, timeout_s: 0.5}
