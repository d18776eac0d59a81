# Speed transition, method 3 (paper section 3.2, Figs. 6-8): 0.56 m/s at 1.06 Hz
# (step 0.53 m), then at 20 s to 1.0 m/s at 1.26 Hz (target step 0.79 m), mainly faster steps.
# 20 s after the switch is about 25 steps.
name: transition_method3
description: 0.56 m/s at 1.06 Hz, at 20 s to 1.0 m/s at 1.26 Hz (mainly faster steps).
end_time: 40.0        # s, sim time
timeline:
  - {time: 0.0, speed: 0.56, step_frequency: 1.06}   # s, m/s, Hz
  - {time: 20.0, speed: 1.0, step_frequency: 1.26}
