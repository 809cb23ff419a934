scenario: olaf-sine
cycle_s: 0.02
time_scale: 5
real_time: false
hmi: {listen: "127.0.0.1:0", token: "s3cret"}
plc: {endpoint: "plc.local:502", heartbeat_cycles: 5, registers: {word_order: low_word_first, unit_id: 7}}
