# Gait supervisor (neural signal controller, DESIGN.md section 5).
# Every value is validated at load; an error names this file, the key, the value and the
# allowed range. Absent keys keep the defaults of gait_supervisor/params.py.
# Region, drive limits and feed-forward are written by `scripts/experiments.py configure`
# from the gait map data/experiments/gait_map (config/cpg.yaml); docs/experiments.md.

leg_length: 0.8          # m, l in V/sqrt(g l); paper section 3.1
gravity: 9.81            # m/s^2

initial_target:          # chased until the first message on gait/desired_*
  speed: 0.5967         # m/s, steady_medium: mid-envelope (docs/experiments.md)
  step_frequency: 1.2248 # Hz

target_limits:           # requests above these are rejected as absurd (not clipped)
  max_speed: 3.0         # m/s
  max_step_frequency: 4.0  # Hz

gains:                   # discrete PD per heel strike; checked in-process, docs/experiments.md
  speed_p: 0.15          # G_pe, u_e per m/s of speed error
  speed_d: 0.1           # G_de, u_e per m/s of step-to-step speed change
  frequency_p: 0.8       # G_ps, u_s per Hz of step frequency error
  frequency_d: 0.2       # G_ds, u_s per Hz of step-to-step frequency change

drive_limits:            # the largest rectangle of drives that all walked stably in the map
  u_e_min: 0.52
  u_e_max: 0.58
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
# along the boundary of the drive rectangle above (u_e 0.52-0.58, u_s 0.95-1.1).
reachable_region:
  vertices:
    - [0.5406, 1.1737]
    - [0.5662, 1.1779]
    - [0.5861, 1.1779]
    - [0.6033, 1.1765]
    - [0.6170, 1.2092]
    - [0.6318, 1.2400]
    - [0.6459, 1.2716]
    - [0.6266, 1.2723]
    - [0.6049, 1.2736]
    - [0.5778, 1.2707]
    - [0.5651, 1.2392]
    - [0.5526, 1.2063]

# Nominal drive over a grid of desired gaits (rows: speeds m/s, columns: step frequencies Hz),
# the gait map inverted by linear interpolation over its stable points; null = outside
# their convex hull (the nearest measured cell is used there).
feed_forward:
  interpolation: scattered
  speeds: [0.540, 0.545, 0.550, 0.555, 0.560, 0.565, 0.570, 0.575, 0.580, 0.585, 0.590, 0.595,
           0.600, 0.605, 0.610, 0.615, 0.620, 0.625, 0.630, 0.635, 0.640, 0.645, 0.650]
  step_frequencies: [1.17, 1.18, 1.19, 1.20, 1.21, 1.22, 1.23, 1.24, 1.25, 1.26, 1.27, 1.28]
  u_e:
    - [0.521, 0.518, 0.516, 0.513, 0.511, 0.508, 0.506, null, null, null, null, null]
    - [0.525, 0.522, 0.519, 0.516, 0.514, 0.511, 0.509, 0.507, null, null, null, null]
    - [0.529, 0.526, 0.523, 0.520, 0.517, 0.515, 0.512, 0.510, null, null, null, null]
    - [0.533, 0.530, 0.527, 0.524, 0.521, 0.518, 0.516, 0.513, 0.511, null, null, null]
    - [0.537, 0.534, 0.531, 0.528, 0.525, 0.522, 0.519, 0.516, 0.514, null, null, null]
    - [0.542, 0.538, 0.535, 0.532, 0.528, 0.526, 0.523, 0.520, 0.517, null, null, null]
    - [0.547, 0.543, 0.539, 0.536, 0.532, 0.529, 0.526, 0.524, 0.520, 0.518, null, null]
    - [0.552, 0.548, 0.544, 0.540, 0.536, 0.533, 0.530, 0.527, 0.524, 0.521, null, null]
    - [0.557, 0.553, 0.549, 0.544, 0.540, 0.537, 0.534, 0.531, 0.528, 0.525, 0.522, null]
    - [0.562, 0.558, 0.554, 0.549, 0.545, 0.541, 0.538, 0.535, 0.532, 0.529, 0.526, null]
    - [0.568, 0.563, 0.559, 0.554, 0.550, 0.546, 0.543, 0.539, 0.536, 0.533, 0.530, 0.526]
    - [0.574, 0.569, 0.564, 0.560, 0.555, 0.551, 0.548, 0.544, 0.540, 0.537, 0.533, 0.530]
    - [null, 0.575, 0.570, 0.565, 0.560, 0.556, 0.552, 0.548, 0.544, 0.541, 0.537, 0.534]
    - [null, 0.580, 0.576, 0.571, 0.566, 0.561, 0.557, 0.553, 0.549, 0.545, 0.541, 0.538]
    - [null, null, 0.581, 0.577, 0.572, 0.567, 0.562, 0.558, 0.554, 0.550, 0.546, 0.542]
    - [null, null, 0.586, 0.582, 0.577, 0.573, 0.568, 0.563, 0.558, 0.554, 0.550, 0.547]
    - [null, null, null, 0.587, 0.583, 0.578, 0.573, 0.568, 0.563, 0.559, 0.555, 0.551]
    - [null, null, null, null, 0.588, 0.583, 0.578, 0.573, 0.569, 0.564, 0.559, 0.556]
    - [null, null, null, null, 0.593, 0.589, 0.583, 0.578, 0.574, 0.569, 0.565, 0.560]
    - [null, null, null, null, null, 0.594, 0.589, 0.584, 0.579, 0.574, 0.570, 0.565]
    - [null, null, null, null, null, 0.599, 0.595, 0.589, 0.584, 0.579, 0.575, 0.571]
    - [null, null, null, null, null, null, 0.600, 0.595, 0.590, 0.585, 0.580, 0.576]
    - [null, null, null, null, null, null, 0.605, 0.601, 0.596, 0.591, 0.585, 0.580]
  u_s:
    - [0.944, 0.961, 0.978, 0.995, 1.012, 1.029, 1.048, null, null, null, null, null]
    - [0.943, 0.959, 0.976, 0.993, 1.010, 1.026, 1.044, 1.063, null, null, null, null]
    - [0.942, 0.958, 0.974, 0.991, 1.008, 1.024, 1.042, 1.060, null, null, null, null]
    - [0.940, 0.957, 0.973, 0.989, 1.006, 1.022, 1.039, 1.057, 1.076, null, null, null]
    - [0.939, 0.955, 0.972, 0.988, 1.004, 1.020, 1.037, 1.054, 1.073, null, null, null]
    - [0.938, 0.954, 0.970, 0.987, 1.004, 1.020, 1.035, 1.052, 1.070, null, null, null]
    - [0.938, 0.953, 0.970, 0.986, 1.003, 1.019, 1.034, 1.050, 1.067, 1.085, null, null]
    - [0.938, 0.953, 0.969, 0.985, 1.002, 1.018, 1.034, 1.050, 1.066, 1.083, null, null]
    - [0.938, 0.953, 0.969, 0.985, 1.001, 1.017, 1.033, 1.049, 1.065, 1.082, 1.099, null]
    - [0.938, 0.953, 0.969, 0.985, 1.000, 1.016, 1.032, 1.048, 1.064, 1.081, 1.098, null]
    - [0.939, 0.954, 0.969, 0.984, 1.000, 1.016, 1.031, 1.047, 1.063, 1.080, 1.097, 1.113]
    - [0.939, 0.954, 0.969, 0.984, 0.999, 1.015, 1.031, 1.047, 1.062, 1.079, 1.096, 1.112]
    - [null, 0.955, 0.970, 0.984, 0.999, 1.015, 1.031, 1.047, 1.063, 1.078, 1.095, 1.111]
    - [null, 0.956, 0.970, 0.985, 1.000, 1.015, 1.031, 1.047, 1.063, 1.079, 1.094, 1.111]
    - [null, null, 0.971, 0.986, 1.000, 1.016, 1.032, 1.047, 1.063, 1.079, 1.095, 1.110]
    - [null, null, 0.973, 0.987, 1.001, 1.017, 1.032, 1.048, 1.063, 1.079, 1.095, 1.111]
    - [null, null, null, 0.989, 1.002, 1.017, 1.033, 1.048, 1.064, 1.080, 1.096, 1.111]
    - [null, null, null, null, 1.004, 1.018, 1.034, 1.049, 1.065, 1.081, 1.096, 1.112]
    - [null, null, null, null, 1.006, 1.020, 1.035, 1.050, 1.065, 1.081, 1.097, 1.112]
    - [null, null, null, null, null, 1.022, 1.036, 1.051, 1.066, 1.081, 1.097, 1.112]
    - [null, null, null, null, null, 1.024, 1.038, 1.052, 1.067, 1.082, 1.097, 1.112]
    - [null, null, null, null, null, null, 1.040, 1.054, 1.068, 1.083, 1.097, 1.113]
    - [null, null, null, null, null, null, 1.042, 1.055, 1.070, 1.084, 1.099, 1.114]
