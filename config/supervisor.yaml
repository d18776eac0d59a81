# Gait supervisor (neural signal controller, DESIGN.md section 5).
# Every value is validated at load; an error names this file, the key, the value and the
# allowed range. Absent keys keep the defaults of gait_supervisor/params.py.
# Region, drive limits and feed-forward are written by `scripts/experiments.py configure`
# from the gait map data/experiments/gait_map (config/cpg.yaml); docs/experiments.md.

leg_length: 0.8          # m, l in V/sqrt(g l); paper section 3.1
gravity: 9.81            # m/s^2

initial_target:          # chased until the first message on gait/desired_*
  speed: 0.5420         # m/s, steady_medium: mid-envelope (docs/experiments.md)
  step_frequency: 1.2027 # Hz

target_limits:           # requests above these are rejected as absurd (not clipped)
  max_speed: 3.0         # m/s
  max_step_frequency: 4.0  # Hz

gains:                   # discrete PD per heel strike; checked in-process, docs/experiments.md
  speed_p: 0.15          # G_pe, u_e per m/s of speed error
  speed_d: 0.1           # G_de, u_e per m/s of step-to-step speed change
  frequency_p: 0.8       # G_ps, u_s per Hz of step frequency error
  frequency_d: 0.2       # G_ds, u_s per Hz of step-to-step frequency change

drive_limits:            # the largest rectangle of drives that all walked stably in the map
  u_e_min: 0.46
  u_e_max: 0.5
  u_s_min: 0.95
  u_s_max: 1.1
  u_e_max_change: 0.01   # per heel strike: a ramp, not a jump (docs/experiments.md)
  u_s_max_change: 0.01

washout:                 # zero on a periodic gait, damps left/right alternation (DESIGN.md 3)
  enabled: false
  speed_gain: 0.0        # u_e per m/s of V(n) - V(n-1), added for one step only
  frequency_gain: 0.0    # u_s per Hz of f(n) - f(n-1)

step_limits:             # measured steps outside these are discarded, not used
  min_step_period: 0.2   # s; a second heel strike sooner than this is a duplicate
  max_step_period: 3.0   # s
  max_step_length: 1.5   # m
  contact_timeout: 0.5   # s; older foot_contacts are stale (phase fractions become NaN)

# Desired (speed, step frequency) outside this polygon are clipped to its boundary with a
# warning. Vertices [speed m/s, step frequency Hz], counter-clockwise: the measured gaits
# along the boundary of the drive rectangle above (u_e 0.46-0.5, u_s 0.95-1.1).
reachable_region:
  vertices:
    - [0.4851, 1.1471]
    - [0.5286, 1.1608]
    - [0.5640, 1.1717]
    - [0.5738, 1.2002]
    - [0.5829, 1.2273]
    - [0.5919, 1.2563]
    - [0.5508, 1.2437]
    - [0.4857, 1.2195]
    - [0.4866, 1.1965]
    - [0.4868, 1.1723]

# Nominal drive over a grid of desired gaits (rows: speeds m/s, columns: step frequencies Hz),
# the gait map inverted by linear interpolation over its stable points; null = outside
# their convex hull (the nearest measured cell is used there).
feed_forward:
  interpolation: scattered
  speeds: [0.485, 0.490, 0.495, 0.500, 0.505, 0.510, 0.515, 0.520, 0.525, 0.530, 0.535, 0.540,
           0.545, 0.550, 0.555, 0.560, 0.565, 0.570, 0.575, 0.580, 0.585, 0.590, 0.595]
  step_frequencies: [1.14, 1.15, 1.16, 1.17, 1.18, 1.19, 1.20, 1.21, 1.22, 1.23, 1.24, 1.25, 1.26]
  u_e:
    - [0.461, 0.460, 0.460, 0.460, 0.460, 0.460, 0.460, 0.460, null, null, null, null, null]
    - [0.463, 0.462, 0.462, 0.462, 0.461, 0.461, 0.461, 0.462, 0.461, null, null, null, null]
    - [0.466, 0.465, 0.464, 0.464, 0.463, 0.463, 0.464, 0.464, 0.463, null, null, null, null]
    - [0.469, 0.467, 0.467, 0.466, 0.465, 0.465, 0.466, 0.466, 0.465, null, null, null, null]
    - [0.471, 0.470, 0.469, 0.468, 0.467, 0.467, 0.468, 0.468, 0.467, 0.466, null, null, null]
    - [0.474, 0.472, 0.471, 0.471, 0.469, 0.469, 0.470, 0.469, 0.468, 0.467, null, null, null]
    - [0.476, 0.475, 0.474, 0.473, 0.472, 0.471, 0.472, 0.471, 0.470, 0.469, 0.468, null, null]
    - [0.479, 0.477, 0.476, 0.475, 0.474, 0.473, 0.473, 0.473, 0.472, 0.471, 0.470, null, null]
    - [0.481, 0.480, 0.478, 0.477, 0.476, 0.475, 0.475, 0.474, 0.473, 0.472, 0.471, null, null]
    - [0.484, 0.483, 0.481, 0.480, 0.478, 0.478, 0.477, 0.476, 0.475, 0.474, 0.473, 0.472, null]
    - [0.487, 0.486, 0.484, 0.482, 0.481, 0.480, 0.479, 0.478, 0.477, 0.476, 0.475, 0.474, null]
    - [null, 0.489, 0.487, 0.485, 0.484, 0.482, 0.481, 0.479, 0.478, 0.478, 0.477, 0.476, null]
    - [null, 0.492, 0.490, 0.489, 0.487, 0.485, 0.483, 0.482, 0.480, 0.479, 0.478, 0.477, 0.476]
    - [null, null, 0.493, 0.492, 0.490, 0.488, 0.486, 0.485, 0.483, 0.482, 0.480, 0.479, 0.478]
    - [null, null, 0.497, 0.495, 0.493, 0.491, 0.489, 0.488, 0.486, 0.484, 0.483, 0.481, 0.480]
    - [null, null, null, 0.498, 0.496, 0.494, 0.492, 0.490, 0.489, 0.487, 0.486, 0.484, 0.483]
    - [null, null, null, 0.502, 0.499, 0.497, 0.495, 0.493, 0.491, 0.490, 0.488, 0.487, 0.485]
    - [null, null, null, null, 0.502, 0.500, 0.498, 0.496, 0.494, 0.493, 0.491, 0.489, 0.488]
    - [null, null, null, null, null, 0.503, 0.501, 0.499, 0.497, 0.495, 0.494, 0.492, 0.490]
    - [null, null, null, null, null, 0.507, 0.504, 0.502, 0.500, 0.498, 0.496, 0.495, 0.493]
    - [null, null, null, null, null, null, 0.508, 0.506, 0.503, 0.501, 0.499, 0.497, 0.496]
    - [null, null, null, null, null, null, 0.512, 0.509, 0.507, 0.504, 0.502, 0.500, 0.499]
    - [null, null, null, null, null, null, null, 0.513, 0.510, 0.508, 0.506, 0.504, 0.502]
  u_s:
    - [0.936, 0.956, 0.977, 0.997, 1.017, 1.038, 1.059, 1.080, null, null, null, null, null]
    - [0.933, 0.953, 0.973, 0.993, 1.014, 1.034, 1.055, 1.077, 1.098, null, null, null, null]
    - [0.930, 0.950, 0.970, 0.990, 1.010, 1.030, 1.052, 1.073, 1.094, null, null, null, null]
    - [0.927, 0.947, 0.967, 0.987, 1.006, 1.027, 1.048, 1.069, 1.090, null, null, null, null]
    - [0.924, 0.943, 0.964, 0.983, 1.003, 1.023, 1.044, 1.066, 1.086, 1.107, null, null, null]
    - [0.921, 0.940, 0.960, 0.980, 0.999, 1.020, 1.041, 1.062, 1.082, 1.103, null, null, null]
    - [0.918, 0.937, 0.957, 0.977, 0.996, 1.016, 1.037, 1.058, 1.078, 1.099, 1.120, null, null]
    - [0.914, 0.934, 0.954, 0.973, 0.993, 1.013, 1.034, 1.054, 1.075, 1.095, 1.116, null, null]
    - [0.911, 0.931, 0.951, 0.970, 0.989, 1.009, 1.030, 1.050, 1.071, 1.091, 1.112, null, null]
    - [0.909, 0.928, 0.948, 0.967, 0.986, 1.005, 1.026, 1.046, 1.067, 1.088, 1.108, 1.129, null]
    - [0.908, 0.925, 0.945, 0.964, 0.983, 1.002, 1.022, 1.043, 1.063, 1.084, 1.105, 1.126, null]
    - [null, 0.922, 0.942, 0.961, 0.980, 0.999, 1.019, 1.039, 1.059, 1.080, 1.101, 1.122, null]
    - [null, 0.921, 0.939, 0.958, 0.977, 0.996, 1.016, 1.036, 1.056, 1.076, 1.097, 1.118, 1.139]
    - [null, null, 0.936, 0.955, 0.974, 0.993, 1.013, 1.033, 1.053, 1.073, 1.093, 1.114, 1.135]
    - [null, null, 0.938, 0.952, 0.971, 0.991, 1.010, 1.030, 1.050, 1.070, 1.090, 1.110, 1.131]
    - [null, null, null, 0.949, 0.968, 0.988, 1.007, 1.027, 1.048, 1.068, 1.087, 1.107, 1.128]
    - [null, null, null, 0.958, 0.966, 0.985, 1.004, 1.025, 1.045, 1.065, 1.085, 1.104, 1.125]
    - [null, null, null, null, 0.964, 0.982, 1.002, 1.022, 1.042, 1.062, 1.082, 1.101, 1.121]
    - [null, null, null, null, null, 0.981, 0.999, 1.019, 1.040, 1.060, 1.079, 1.098, 1.118]
    - [null, null, null, null, null, 0.980, 0.998, 1.017, 1.037, 1.057, 1.076, 1.095, 1.115]
    - [null, null, null, null, null, null, 0.996, 1.015, 1.035, 1.054, 1.073, 1.092, 1.113]
    - [null, null, null, null, null, null, 0.997, 1.013, 1.033, 1.052, 1.071, 1.089, 1.110]
    - [null, null, null, null, null, null, null, 1.012, 1.030, 1.050, 1.069, 1.087, 1.108]
