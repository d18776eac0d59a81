# Nearest reachable analogue of the paper's steady 0.83 m/s (section 3.1):
# the paper's 0.46-1.15 m/s mapped linearly onto the reachable speeds
# (0.364-0.708 m/s, 5 % margins), at the middle of the reachable
# step frequencies at that speed (config/supervisor.yaml).
name: steady_medium
description: Steady walking at 0.547 m/s and 1.178 Hz for 30 s (analogue of 0.83 m/s).
end_time: 30.0        # s, sim time
timeline:
  - {time: 0.0, speed: 0.5474, step_frequency: 1.1783}   # s, m/s, Hz
