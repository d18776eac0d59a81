# Steady walking at 1.15 m/s (paper section 3.1, Fig. 3).
# Step frequency from a constant walk ratio (step length / step frequency), which humans
# keep nearly constant over their range of walking speeds (Sekiya and Nagasaki 1998),
# anchored at the paper's 0.56 m/s, 1.06 Hz (walk ratio 0.4984 m s):
# f = sqrt(V / 0.4984) = 1.52 Hz, step length 0.757 m, V/sqrt(g l) = 0.41 (l = 0.8 m).
# See docs/supervisor.md.
name: steady_1.15
description: Steady walking at 1.15 m/s and 1.52 Hz for 30 s.
end_time: 30.0        # s, sim time
timeline:
  - {time: 0.0, speed: 1.15, step_frequency: 1.52}    # s, m/s, Hz
