# Speed transition, method 1 (paper section 3.2, Figs. 6-8): 0.56 m/s at 1.06 Hz
# (step 0.53 m), then at 20 s to 1.0 m/s at 1.12 Hz (target step 0.89 m), mainly longer steps.
# 20 s after the switch is about 22 steps.
name: transition_method1
description: 0.56 m/s at 1.06 Hz, at 20 s to 1.0 m/s at 1.12 Hz (mainly longer steps).
end_time: 40.0        # s, sim time
timeline:
  - {time: 0.0, speed: 0.56, step_frequency: 1.06}   # s, m/s, Hz
  - {time: 20.0, speed: 1.0, step_frequency: 1.12}
