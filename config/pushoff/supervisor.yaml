# Gait supervisor (neural signal controller, DESIGN.md section 5).
# Every value is validated at load; an error names this file, the key, the value and the
# allowed range. Absent keys keep the defaults of gait_supervisor/params.py.
# Region, drive limits and feed-forward are written by `python -m cpg_walker.experiments configure`
# from the gait map data/experiments/gait_map_pushoff (config/pushoff/cpg.yaml); docs/experiments.md.

leg_length: 0.8          # m, l in V/sqrt(g l); paper section 3.1
gravity: 9.81            # m/s^2

initial_target:          # chased until the first message on gait/desired_*
  speed: 0.9500         # m/s, steady_medium: mid-envelope (docs/experiments.md)
  step_frequency: 1.3000 # Hz

target_limits:           # requests above these are rejected as absurd (not clipped)
  max_speed: 3.0         # m/s
  max_step_frequency: 4.0  # Hz

gains:                   # discrete PD per heel strike; checked in-process, docs/experiments.md
  speed_p: 0.1           # G_pe, u_e per m/s of speed error
  speed_d: 0.0           # G_de, u_e per m/s of step-to-step speed change
  frequency_p: 0.8       # G_ps, u_s per Hz of step frequency error
  frequency_d: 0.2       # G_ds, u_s per Hz of step-to-step frequency change

drive_limits:            # the box around the drive region below
  u_e_min: 0.44
  u_e_max: 0.51
  u_s_min: 0.8375
  u_s_max: 1.15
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
  contact_timeout: 2.0   # s of sim time the hip may run ahead of foot_contacts before these
                         # count as stale (phase fractions then left out), in one process;
                         # the node judges by 5 s of wall time without a contacts message

# The drive is kept inside this polygon [u_e, u_s] (counter-clockwise): around the stable
# gaits of the map taken row by row (for each u_s the longest run of stable u_e), so that
# every map point inside it walked stably.
drive_region:
  vertices:
    - [0.5100, 0.8375]
    - [0.5100, 0.8500]
    - [0.5100, 0.8625]
    - [0.5100, 0.8750]
    - [0.5100, 0.8875]
    - [0.5100, 0.9000]
    - [0.5100, 0.9125]
    - [0.5100, 0.9250]
    - [0.5100, 0.9375]
    - [0.5100, 0.9500]
    - [0.5100, 0.9625]
    - [0.5100, 0.9750]
    - [0.5100, 0.9875]
    - [0.5100, 1.0000]
    - [0.5100, 1.0125]
    - [0.5100, 1.0250]
    - [0.5100, 1.0375]
    - [0.5100, 1.0500]
    - [0.4600, 1.0625]
    - [0.5100, 1.0750]
    - [0.4700, 1.0875]
    - [0.5100, 1.1000]
    - [0.4800, 1.1125]
    - [0.5100, 1.1250]
    - [0.4900, 1.1375]
    - [0.4700, 1.1500]
    - [0.4600, 1.1500]
    - [0.4400, 1.1375]
    - [0.4400, 1.1250]
    - [0.4600, 1.1125]
    - [0.4400, 1.1000]
    - [0.4400, 1.0875]
    - [0.4400, 1.0750]
    - [0.4400, 1.0625]
    - [0.4800, 1.0500]
    - [0.4800, 1.0375]
    - [0.4700, 1.0250]
    - [0.4400, 1.0125]
    - [0.4400, 1.0000]
    - [0.4400, 0.9875]
    - [0.4400, 0.9750]
    - [0.4400, 0.9625]
    - [0.4400, 0.9500]
    - [0.4400, 0.9375]
    - [0.4400, 0.9250]
    - [0.4400, 0.9125]
    - [0.4400, 0.9000]
    - [0.4400, 0.8875]
    - [0.4400, 0.8750]
    - [0.4400, 0.8625]
    - [0.4400, 0.8500]
    - [0.4400, 0.8375]

# Desired (speed, step frequency) outside this polygon are clipped into it with a warning
# (a reachable speed is kept and the step frequency moved; beyond the reachable speeds, the
# nearest boundary point). Vertices [speed m/s, step frequency Hz], counter-clockwise: the
# measured gaits at the drive region's vertices.
reachable_region:
  vertices:
    - [0.8210, 1.1669]
    - [0.8410, 1.1784]
    - [0.8561, 1.1897]
    - [0.8725, 1.2010]
    - [0.8873, 1.2121]
    - [0.9015, 1.2233]
    - [0.9166, 1.2340]
    - [0.9352, 1.2453]
    - [0.9461, 1.2563]
    - [0.9640, 1.2674]
    - [0.9796, 1.2787]
    - [0.9976, 1.2897]
    - [1.0141, 1.3005]
    - [1.0326, 1.3115]
    - [1.0484, 1.3223]
    - [1.0654, 1.3330]
    - [1.0759, 1.3423]
    - [1.0832, 1.3514]
    - [0.9980, 1.3643]
    - [1.0887, 1.3660]
    - [1.0062, 1.3739]
    - [1.0887, 1.3793]
    - [1.0149, 1.3832]
    - [1.0880, 1.3909]
    - [1.0236, 1.3908]
    - [1.0398, 1.4124]
    - [1.0446, 1.4200]
    - [1.0486, 1.4278]
    - [1.0428, 1.4197]
    - [1.0242, 1.3963]
    - [1.0284, 1.4032]
    - [1.0217, 1.3947]
    - [1.0139, 1.3861]
    - [1.0079, 1.3774]
    - [1.0620, 1.3621]
    - [1.0654, 1.3550]
    - [1.0462, 1.3493]
    - [0.9791, 1.3423]
    - [0.9721, 1.3331]
    - [0.9600, 1.3224]
    - [0.9719, 1.3172]
    - [0.9658, 1.3071]
    - [0.9506, 1.2953]
    - [0.9405, 1.2840]
    - [0.9242, 1.2721]
    - [0.9112, 1.2600]
    - [0.8960, 1.2479]
    - [0.8795, 1.2355]
    - [0.8635, 1.2231]
    - [0.8483, 1.2107]
    - [0.8320, 1.1979]
    - [0.8141, 1.1851]

# Nominal drive over a grid of desired gaits (rows: speeds m/s, columns: step frequencies Hz),
# the gait map inverted by linear interpolation over its stable points; null = outside
# their convex hull (the nearest measured cell is used there).
feed_forward:
  interpolation: scattered
  speeds: [0.810, 0.815, 0.820, 0.825, 0.830, 0.835, 0.840, 0.845, 0.850, 0.855, 0.860, 0.865,
           0.870, 0.875, 0.880, 0.885, 0.890, 0.895, 0.900, 0.905, 0.910, 0.915, 0.920,
           0.925, 0.930, 0.935, 0.940, 0.945, 0.950, 0.955, 0.960, 0.965, 0.970, 0.975,
           0.980, 0.985, 0.990, 0.995, 1.000, 1.005, 1.010, 1.015, 1.020, 1.025, 1.030,
           1.035, 1.040, 1.045, 1.050, 1.055, 1.060, 1.065, 1.070, 1.075, 1.080, 1.085,
           1.090]
  step_frequencies: [1.16, 1.17, 1.18, 1.19, 1.20, 1.21, 1.22, 1.23, 1.24, 1.25, 1.26, 1.27,
                     1.28, 1.29, 1.30, 1.31, 1.32, 1.33, 1.34, 1.35, 1.36,
                     1.37, 1.38, 1.39, 1.40, 1.41, 1.42, 1.43]
  u_e:
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.498, 0.463, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.504, 0.471, 0.447, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.480, 0.456, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.491, 0.464, 0.441, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.503, 0.474, 0.450, 0.442, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.484, 0.460, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.495, 0.469, 0.445, 0.444, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.506, 0.477, 0.453, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.488, 0.462, 0.441, 0.444, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.498, 0.472, 0.448, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.507, 0.481, 0.455, 0.440, 0.443, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.487, 0.463, 0.444, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.499, 0.469, 0.451, 0.440, 0.442, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.510, 0.480, 0.457, 0.440, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.492, 0.466, 0.446, 0.440, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.503, 0.477, 0.454, 0.440, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.510, 0.488, 0.462, 0.442, 0.440, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.490, 0.464, 0.450, 0.440, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.507, 0.476, 0.457, 0.440, 0.440, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.510, 0.488, 0.466, 0.445, 0.440, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.494, 0.471, 0.451, 0.440, 0.440, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.499, 0.480, 0.458, 0.443, 0.440, 0.442, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.510, 0.490, 0.466, 0.448, 0.440, 0.440, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.497, 0.473, 0.455, 0.440, 0.440, 0.444, 0.440, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.510, 0.480, 0.462, 0.445, 0.440, 0.440, 0.440, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.492, 0.469, 0.450, 0.440, 0.440, 0.446, 0.440, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.502, 0.476, 0.456, 0.444, 0.440, 0.440, 0.440, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.510, 0.483, 0.463, 0.448, 0.440, 0.440, 0.448, 0.440, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.494, 0.472, 0.453, 0.443, 0.440, 0.440, 0.440, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.504, 0.480, 0.459, 0.446, 0.440, 0.440, 0.450, 0.440, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.510, 0.489, 0.465, 0.450, 0.442, 0.440, 0.440, 0.440, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.498, 0.471, 0.456, 0.446, 0.443, 0.443, 0.452, 0.440, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.507, 0.479, 0.461, 0.449, 0.446, 0.447, 0.443, 0.440, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.510, 0.484, 0.467, 0.453, 0.449, 0.450, 0.450, 0.446, 0.440, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.494, 0.473, 0.457, 0.450, 0.450, 0.450, 0.450, 0.440, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.504, 0.479, 0.463, 0.452, 0.450, 0.452, 0.458, 0.457, 0.440, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.510, 0.486, 0.468, 0.457, 0.452, 0.456, 0.460, 0.460, 0.441, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.494, 0.473, 0.461, 0.454, 0.457, 0.460, 0.460, 0.457, 0.440, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.503, 0.481, 0.465, 0.456, 0.459, 0.460, 0.460, 0.462, 0.460, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.510, 0.489, 0.469, 0.459, 0.460, 0.460, 0.460, 0.477, 0.485, 0.440, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.492, 0.475, 0.463, 0.460, 0.460, 0.471, 0.477, 0.485, 0.477, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.500, 0.482, 0.468, 0.461, 0.465, 0.471, 0.477, 0.486, 0.489, 0.440, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.510, 0.488, 0.472, 0.464, 0.465, 0.471, 0.478, 0.486, 0.480, 0.471, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.493, 0.476, 0.467, 0.466, 0.472, 0.478, 0.485, 0.474, 0.473, 0.449, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.500, 0.482, 0.470, 0.468, 0.472, 0.478, 0.482, 0.477, 0.475, 0.471, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.510, 0.490, 0.474, 0.470, 0.474, 0.479, 0.478, 0.480, 0.477, 0.474, 0.460, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.495, 0.479, 0.473, 0.475, 0.479, 0.481, 0.482, 0.479, 0.474, 0.461, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.501, 0.484, 0.478, 0.477, 0.481, 0.485, 0.484, 0.483, 0.475, 0.461, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.509, 0.490, 0.480, 0.479, 0.483, 0.487, 0.488, 0.488, 0.481, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.496, 0.490, 0.482, 0.485, 0.489, 0.492, 0.489, 0.487, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.503, 0.497, 0.487, 0.488, 0.492, 0.497, 0.494, 0.489, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.504, 0.492, 0.492, 0.496, 0.500, 0.501, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.508, 0.500, 0.498, 0.500, 0.504, 0.507, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.504, 0.505, 0.506, 0.508, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
  u_s:
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.838, 0.838, 0.843, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.839, 0.840, 0.844, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.843, 0.846, 0.854, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.846, 0.849, 0.852, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.850, 0.852, 0.855, 0.867, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.855, 0.858, 0.863, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.858, 0.860, 0.863, 0.880, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.862, 0.863, 0.866, 0.874, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.867, 0.869, 0.872, 0.892, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.870, 0.872, 0.874, 0.885, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.873, 0.875, 0.877, 0.883, 0.902, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.877, 0.879, 0.883, 0.896, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.881, 0.881, 0.885, 0.894, 0.913, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.885, 0.885, 0.888, 0.892, 0.908, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.890, 0.891, 0.894, 0.905, 0.923, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.894, 0.895, 0.897, 0.903, 0.919, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.897, 0.899, 0.900, 0.903, 0.917, 0.935, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.900, 0.901, 0.906, 0.915, 0.930, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.906, 0.905, 0.908, 0.913, 0.928, 0.947, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.908, 0.910, 0.912, 0.914, 0.926, 0.941, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.912, 0.914, 0.917, 0.924, 0.939, 0.958, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.915, 0.918, 0.919, 0.924, 0.937, 0.954, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.920, 0.922, 0.923, 0.926, 0.935, 0.950, 0.970, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.925, 0.926, 0.928, 0.933, 0.948, 0.967, 0.991, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.930, 0.929, 0.931, 0.935, 0.946, 0.961, 0.982, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.934, 0.935, 0.937, 0.945, 0.959, 0.980, 1.003, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.938, 0.938, 0.940, 0.946, 0.958, 0.973, 0.993, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.942, 0.941, 0.943, 0.947, 0.956, 0.971, 0.993, 1.015, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.946, 0.947, 0.949, 0.956, 0.969, 0.984, 1.005, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.950, 0.950, 0.952, 0.957, 0.967, 0.982, 1.006, 1.026, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.953, 0.954, 0.954, 0.958, 0.967, 0.980, 0.996, 1.017, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.958, 0.957, 0.961, 0.968, 0.980, 0.996, 1.020, 1.038, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.962, 0.961, 0.963, 0.969, 0.981, 0.998, 1.010, 1.028, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.964, 0.963, 0.966, 0.970, 0.982, 0.998, 1.015, 1.028, 1.050, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.968, 0.969, 0.972, 0.981, 0.997, 1.014, 1.031, 1.040, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.973, 0.971, 0.975, 0.981, 0.995, 1.014, 1.038, 1.053, 1.062, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.976, 0.975, 0.977, 0.983, 0.995, 1.016, 1.037, 1.054, 1.053, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.979, 0.979, 0.984, 0.994, 1.015, 1.035, 1.052, 1.069, 1.073, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.984, 0.983, 0.986, 0.994, 1.014, 1.033, 1.051, 1.072, 1.086, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.987, 0.987, 0.988, 0.995, 1.013, 1.030, 1.049, 1.085, 1.112, 1.085, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.989, 0.991, 0.997, 1.011, 1.029, 1.058, 1.083, 1.110, 1.121, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.993, 0.995, 0.999, 1.009, 1.032, 1.056, 1.081, 1.108, 1.134, 1.097, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.998, 0.998, 1.001, 1.010, 1.030, 1.054, 1.079, 1.106, 1.121, 1.130, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.000, 1.002, 1.011, 1.028, 1.052, 1.077, 1.104, 1.111, 1.130, 1.121, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.004, 1.006, 1.011, 1.028, 1.050, 1.075, 1.098, 1.111, 1.129, 1.146, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.010, 1.010, 1.013, 1.027, 1.049, 1.073, 1.091, 1.112, 1.129, 1.146, 1.150, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.012, 1.016, 1.028, 1.048, 1.071, 1.092, 1.112, 1.129, 1.144, 1.147, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.016, 1.018, 1.031, 1.047, 1.070, 1.093, 1.112, 1.131, 1.141, 1.144, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.021, 1.022, 1.031, 1.046, 1.069, 1.093, 1.113, 1.134, 1.145, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.025, 1.038, 1.048, 1.069, 1.093, 1.115, 1.132, 1.149, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.030, 1.042, 1.051, 1.070, 1.093, 1.118, 1.135, 1.148, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.045, 1.054, 1.073, 1.095, 1.119, 1.139, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.047, 1.058, 1.075, 1.098, 1.120, 1.143, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.061, 1.079, 1.100, 1.122, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
