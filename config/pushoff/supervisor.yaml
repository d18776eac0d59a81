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
  speed_p: 0.0           # G_pe, u_e per m/s of speed error
  speed_d: 0.0           # G_de, u_e per m/s of step-to-step speed change
  frequency_p: 0.8       # G_ps, u_s per Hz of step frequency error
  frequency_d: 0.2       # G_ds, u_s per Hz of step-to-step frequency change

drive_limits:            # the box around the drive region below
  u_e_min: 0.44
  u_e_max: 0.51
  u_s_min: 0.8
  u_s_max: 1.075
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
    - [0.4800, 0.8000]
    - [0.5100, 0.8250]
    - [0.5100, 0.8500]
    - [0.5100, 0.8750]
    - [0.5100, 0.9000]
    - [0.4700, 0.9250]
    - [0.4900, 0.9500]
    - [0.4400, 0.9750]
    - [0.4500, 1.0000]
    - [0.5000, 1.0250]
    - [0.4500, 1.0500]
    - [0.4600, 1.0750]
    - [0.4500, 1.0750]
    - [0.4400, 1.0500]
    - [0.4500, 1.0250]
    - [0.4400, 1.0000]
    - [0.4700, 0.9500]
    - [0.4400, 0.9250]
    - [0.4600, 0.9000]
    - [0.4500, 0.8750]
    - [0.4400, 0.8500]
    - [0.4400, 0.8250]

# Desired (speed, step frequency) outside this polygon are clipped into it with a warning
# (a reachable speed is kept and the step frequency moved; beyond the reachable speeds, the
# nearest boundary point). Vertices [speed m/s, step frequency Hz], counter-clockwise: the
# measured gaits at the drive region's vertices.
reachable_region:
  vertices:
    - [0.8059, 1.1677]
    - [0.8501, 1.1849]
    - [0.8856, 1.2110]
    - [0.9247, 1.2370]
    - [0.9655, 1.2639]
    - [0.9624, 1.3017]
    - [0.9863, 1.3125]
    - [1.0184, 1.3662]
    - [1.0367, 1.3806]
    - [1.0358, 1.3629]
    - [1.0795, 1.4231]
    - [1.0952, 1.4344]
    - [1.1006, 1.4438]
    - [1.0856, 1.4328]
    - [1.0581, 1.4022]
    - [1.0400, 1.3883]
    - [0.9858, 1.3230]
    - [0.9631, 1.3181]
    - [0.9310, 1.2822]
    - [0.8958, 1.2587]
    - [0.8540, 1.2326]
    - [0.8206, 1.2038]

# Nominal drive over a grid of desired gaits (rows: speeds m/s, columns: step frequencies Hz),
# the gait map inverted by linear interpolation over its stable points; null = outside
# their convex hull (the nearest measured cell is used there).
feed_forward:
  interpolation: scattered
  speeds: [0.805, 0.810, 0.815, 0.820, 0.825, 0.830, 0.835, 0.840, 0.845, 0.850, 0.855, 0.860,
           0.865, 0.870, 0.875, 0.880, 0.885, 0.890, 0.895, 0.900, 0.905, 0.910, 0.915,
           0.920, 0.925, 0.930, 0.935, 0.940, 0.945, 0.950, 0.955, 0.960, 0.965, 0.970,
           0.975, 0.980, 0.985, 0.990, 0.995, 1.000, 1.005, 1.010, 1.015, 1.020, 1.025,
           1.030, 1.035, 1.040, 1.045, 1.050, 1.055, 1.060, 1.065, 1.070, 1.075, 1.080,
           1.085, 1.090, 1.095, 1.100, 1.105]
  step_frequencies: [1.16, 1.17, 1.18, 1.19, 1.20, 1.21, 1.22, 1.23, 1.24, 1.25, 1.26, 1.27,
                     1.28, 1.29, 1.30, 1.31, 1.32, 1.33, 1.34, 1.35, 1.36,
                     1.37, 1.38, 1.39, 1.40, 1.41, 1.42, 1.43, 1.44, 1.45]
  u_e:
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.481, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.470, 0.455, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.476, 0.460, 0.445, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.483, 0.465, 0.450, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.490, 0.471, 0.455, 0.442, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.498, 0.478, 0.460, 0.446, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.485, 0.464, 0.451, 0.441, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.492, 0.470, 0.457, 0.445, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.499, 0.478, 0.462, 0.451, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.507, 0.485, 0.469, 0.455, 0.444, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.493, 0.476, 0.459, 0.447, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.501, 0.483, 0.466, 0.451, 0.442, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.509, 0.490, 0.473, 0.457, 0.446, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.497, 0.480, 0.459, 0.449, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.504, 0.485, 0.465, 0.454, 0.444, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.510, 0.488, 0.472, 0.459, 0.449, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.493, 0.479, 0.466, 0.453, 0.441, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.502, 0.485, 0.472, 0.460, 0.447, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.510, 0.490, 0.478, 0.465, 0.451, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.495, 0.483, 0.470, 0.454, 0.444, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.502, 0.488, 0.475, 0.457, 0.448, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.510, 0.493, 0.478, 0.460, 0.451, 0.441, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.499, 0.481, 0.466, 0.455, 0.445, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.504, 0.484, 0.473, 0.463, 0.450, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.510, 0.490, 0.476, 0.469, 0.461, 0.443, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.496, 0.481, 0.471, 0.464, 0.448, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.504, 0.487, 0.474, 0.466, 0.454, 0.441, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.510, 0.492, 0.480, 0.469, 0.459, 0.447, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.498, 0.485, 0.472, 0.465, 0.455, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.504, 0.491, 0.475, 0.470, 0.462, 0.443, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.510, 0.496, 0.477, 0.473, 0.469, 0.450, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.498, 0.479, 0.476, 0.473, 0.456, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.501, 0.483, 0.480, 0.478, 0.465, 0.448, 0.440, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.509, 0.489, 0.483, 0.482, 0.475, 0.458, 0.440, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.495, 0.484, 0.486, 0.484, 0.467, 0.446, 0.440, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.501, 0.486, 0.487, 0.489, 0.475, 0.455, 0.440, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.507, 0.491, 0.488, 0.490, 0.484, 0.465, 0.443, 0.440, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.496, 0.489, 0.490, 0.490, 0.476, 0.454, 0.440, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.501, 0.489, 0.490, 0.490, 0.487, 0.466, 0.440, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.506, 0.496, 0.496, 0.495, 0.492, 0.477, 0.452, 0.440, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.506, 0.502, 0.498, 0.494, 0.488, 0.464, 0.440, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.508, 0.505, 0.500, 0.496, 0.492, 0.476, 0.449, 0.440, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.507, 0.505, 0.499, 0.494, 0.488, 0.461, 0.440, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.505, 0.505, 0.500, 0.494, 0.473, 0.447, 0.440, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.503, 0.504, 0.500, 0.489, 0.460, 0.440, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.502, 0.503, 0.500, 0.474, 0.447, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.500, 0.502, 0.489, 0.461, 0.440, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.490, 0.498, 0.501, 0.475, 0.447, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.488, 0.496, 0.493, 0.459, 0.440, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.487, 0.495, 0.475, 0.448, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.485, 0.493, 0.459, 0.440, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.483, 0.474, 0.447, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.481, 0.460, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.475, 0.447, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.470, 0.459, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.468, 0.446, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.458, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
  u_s:
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.802, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.809, 0.816, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.810, 0.816, 0.823, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.812, 0.817, 0.823, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.814, 0.818, 0.824, 0.831, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.817, 0.820, 0.825, 0.831, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.822, 0.825, 0.832, 0.839, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.824, 0.826, 0.833, 0.839, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.826, 0.828, 0.833, 0.841, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.829, 0.831, 0.835, 0.841, 0.848, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.834, 0.837, 0.841, 0.848, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.836, 0.840, 0.844, 0.848, 0.857, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.839, 0.842, 0.846, 0.850, 0.857, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.845, 0.849, 0.850, 0.857, 0.866, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.847, 0.850, 0.852, 0.858, 0.866, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.849, 0.850, 0.854, 0.860, 0.867, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.852, 0.857, 0.862, 0.867, 0.874, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.856, 0.859, 0.864, 0.870, 0.875, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.859, 0.860, 0.866, 0.872, 0.876, 0.884, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.862, 0.868, 0.873, 0.876, 0.883, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.865, 0.870, 0.875, 0.876, 0.884, 0.896, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.868, 0.871, 0.875, 0.876, 0.884, 0.891, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.873, 0.875, 0.878, 0.885, 0.891, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.875, 0.876, 0.882, 0.888, 0.893, 0.901, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.878, 0.878, 0.882, 0.890, 0.898, 0.900, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.881, 0.884, 0.890, 0.898, 0.902, 0.913, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.884, 0.886, 0.891, 0.898, 0.904, 0.908, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.887, 0.889, 0.893, 0.898, 0.906, 0.912, 0.925, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.891, 0.895, 0.899, 0.908, 0.916, 0.919, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.894, 0.898, 0.900, 0.910, 0.919, 0.919, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.896, 0.900, 0.900, 0.911, 0.922, 0.923, 0.931, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.900, 0.900, 0.912, 0.924, 0.925, 0.927, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.901, 0.902, 0.914, 0.926, 0.931, 0.932, 0.943, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.905, 0.904, 0.915, 0.929, 0.938, 0.939, 0.939, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.907, 0.913, 0.930, 0.943, 0.945, 0.942, 0.955, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.910, 0.912, 0.929, 0.946, 0.950, 0.948, 0.950, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.913, 0.915, 0.927, 0.945, 0.956, 0.955, 0.950, 0.967, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.917, 0.926, 0.943, 0.959, 0.963, 0.958, 0.961, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.919, 0.925, 0.941, 0.957, 0.971, 0.968, 0.959, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.922, 0.928, 0.944, 0.960, 0.973, 0.976, 0.967, 0.973, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.935, 0.948, 0.961, 0.973, 0.984, 0.977, 0.969, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.936, 0.949, 0.961, 0.973, 0.986, 0.987, 0.975, 0.985, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.949, 0.964, 0.975, 0.986, 0.997, 0.986, 0.981, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.962, 0.979, 0.991, 1.002, 0.997, 0.986, 0.997, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.975, 0.993, 1.006, 1.011, 0.997, 0.992, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.988, 1.007, 1.021, 1.010, 0.997, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.002, 1.021, 1.024, 1.010, 1.003, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.987, 1.015, 1.035, 1.023, 1.009, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.000, 1.028, 1.041, 1.020, 1.015, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.013, 1.041, 1.036, 1.021, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.026, 1.054, 1.032, 1.026, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.040, 1.047, 1.031, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.053, 1.044, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.060, 1.042, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.052, 1.056, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.065, 1.053, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.068, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
