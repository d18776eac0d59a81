# Steady walking at 0.83 m/s (paper section 3.1, Fig. 3).
# Step frequency from a constant walk ratio (step length / step frequency), which humans
# keep nearly constant over their range of walking speeds (Sekiya and Nagasaki 1998),
# anchored at the paper's 0.56 m/s, 1.06 Hz (walk ratio 0.4984 m s):
# f = sqrt(V / 0.4984) = 1.29 Hz, step length 0.643 m, V/sqrt(g l) = 0.30 (l = 0.8 m).
# See docs/supervisor.md.
name: steady_0.83
description: Steady walking at 0.83 m/s and 1.29 Hz for 30 s.
end_time: 30.0        # s, sim time
timeline:
  - {time: 0.0, speed: 0.83, step_frequency: 1.29}    # s, m/s, Hz
