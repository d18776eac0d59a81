# Speed transition, method 2 (paper section 3.2, Figs. 6-8): 0.56 m/s at 1.06 Hz
# (step 0.53 m), then at 20 s to 1.0 m/s at 1.20 Hz (target step 0.83 m), self-selected mix.
# 20 s after the switch is about 24 steps.
name: transition_method2
description: 0.56 m/s at 1.06 Hz, at 20 s to 1.0 m/s at 1.20 Hz (self-selected mix).
end_time: 40.0        # s, sim time
timeline:
  - {time: 0.0, speed: 0.56, step_frequency: 1.06}   # s, m/s, Hz
  - {time: 20.0, speed: 1.0, step_frequency: 1.20}
