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
  u_e_max: 0.6
  u_s_min: 0.875
  u_s_max: 1.35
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
    - [0.5000, 0.8750]
    - [0.5400, 0.8875]
    - [0.5600, 0.9000]
    - [0.6000, 0.9125]
    - [0.5600, 0.9250]
    - [0.5800, 0.9375]
    - [0.5400, 0.9500]
    - [0.5400, 0.9625]
    - [0.5600, 0.9750]
    - [0.6000, 0.9875]
    - [0.6000, 1.0000]
    - [0.5800, 1.0125]
    - [0.6000, 1.0250]
    - [0.6000, 1.0375]
    - [0.6000, 1.0500]
    - [0.6000, 1.0625]
    - [0.6000, 1.0750]
    - [0.6000, 1.0875]
    - [0.6000, 1.1000]
    - [0.6000, 1.1125]
    - [0.6000, 1.1250]
    - [0.6000, 1.1375]
    - [0.6000, 1.1500]
    - [0.5600, 1.1625]
    - [0.5600, 1.1750]
    - [0.5600, 1.1875]
    - [0.5600, 1.2000]
    - [0.5200, 1.2125]
    - [0.5400, 1.2250]
    - [0.5600, 1.2375]
    - [0.5800, 1.2500]
    - [0.6000, 1.2625]
    - [0.5800, 1.2750]
    - [0.5800, 1.2875]
    - [0.5600, 1.3000]
    - [0.6000, 1.3125]
    - [0.5800, 1.3250]
    - [0.6000, 1.3375]
    - [0.5800, 1.3500]
    - [0.5200, 1.3500]
    - [0.5200, 1.3375]
    - [0.5200, 1.3250]
    - [0.5200, 1.3125]
    - [0.5200, 1.3000]
    - [0.5200, 1.2875]
    - [0.5200, 1.2750]
    - [0.5200, 1.2625]
    - [0.5600, 1.2500]
    - [0.5200, 1.2375]
    - [0.5000, 1.2250]
    - [0.5000, 1.2125]
    - [0.5000, 1.2000]
    - [0.5000, 1.1875]
    - [0.5000, 1.1750]
    - [0.4800, 1.1625]
    - [0.4800, 1.1500]
    - [0.4800, 1.1375]
    - [0.4800, 1.1250]
    - [0.4800, 1.1125]
    - [0.4600, 1.1000]
    - [0.4600, 1.0875]
    - [0.4600, 1.0750]
    - [0.4600, 1.0625]
    - [0.4600, 1.0500]
    - [0.4400, 1.0375]
    - [0.4400, 1.0250]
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

# Desired (speed, step frequency) outside this polygon are clipped into it with a warning
# (a reachable speed is kept and the step frequency moved; beyond the reachable speeds, the
# nearest boundary point). Vertices [speed m/s, step frequency Hz], counter-clockwise: the
# measured gaits at the drive region's vertices.
reachable_region:
  vertices:
    - [0.8730, 1.2170]
    - [0.8862, 1.2151]
    - [0.9040, 1.2180]
    - [0.9154, 1.2136]
    - [0.9353, 1.2392]
    - [0.9452, 1.2422]
    - [0.9641, 1.2690]
    - [0.9782, 1.2804]
    - [0.9929, 1.2821]
    - [1.0068, 1.2739]
    - [1.0173, 1.2853]
    - [1.0371, 1.3038]
    - [1.0505, 1.3038]
    - [1.0613, 1.3141]
    - [1.0747, 1.3228]
    - [1.0885, 1.3316]
    - [1.0991, 1.3405]
    - [1.1090, 1.3495]
    - [1.1167, 1.3587]
    - [1.1324, 1.3661]
    - [1.1384, 1.3755]
    - [1.1559, 1.3850]
    - [1.1592, 1.3928]
    - [1.1636, 1.4204]
    - [1.1623, 1.4286]
    - [1.1651, 1.4347]
    - [1.1658, 1.4409]
    - [1.1198, 1.4577]
    - [1.1305, 1.4537]
    - [1.1701, 1.4577]
    - [1.1813, 1.4556]
    - [1.1877, 1.4514]
    - [1.1823, 1.4684]
    - [1.1830, 1.4749]
    - [1.1644, 1.4866]
    - [1.1903, 1.4771]
    - [1.1858, 1.4926]
    - [1.1936, 1.4881]
    - [1.1851, 1.5037]
    - [1.1740, 1.5337]
    - [1.1674, 1.5274]
    - [1.1632, 1.5207]
    - [1.1603, 1.5136]
    - [1.1526, 1.5073]
    - [1.1509, 1.5002]
    - [1.1487, 1.4925]
    - [1.1421, 1.4859]
    - [1.1695, 1.4642]
    - [1.1300, 1.4721]
    - [1.1384, 1.4792]
    - [1.1340, 1.4719]
    - [1.1298, 1.4641]
    - [1.1214, 1.4568]
    - [1.1179, 1.4493]
    - [1.1201, 1.4577]
    - [1.1172, 1.4493]
    - [1.1112, 1.4409]
    - [1.1065, 1.4326]
    - [1.1010, 1.4245]
    - [1.1016, 1.4327]
    - [1.0909, 1.4243]
    - [1.0744, 1.4124]
    - [1.0644, 1.4006]
    - [1.0504, 1.3908]
    - [1.0446, 1.3947]
    - [1.0302, 1.3831]
    - [1.0155, 1.3717]
    - [1.0017, 1.3587]
    - [0.9845, 1.3470]
    - [0.9706, 1.3333]
    - [0.9529, 1.3210]
    - [0.9410, 1.3106]
    - [0.9342, 1.2987]
    - [0.9214, 1.2870]
    - [0.9067, 1.2755]
    - [0.8948, 1.2626]
    - [0.8785, 1.2516]
    - [0.8676, 1.2392]

# Nominal drive over a grid of desired gaits (rows: speeds m/s, columns: step frequencies Hz),
# the gait map inverted by linear interpolation over its stable points; null = outside
# their convex hull (the nearest measured cell is used there).
feed_forward:
  interpolation: scattered
  speeds: [0.865, 0.870, 0.875, 0.880, 0.885, 0.890, 0.895, 0.900, 0.905, 0.910, 0.915, 0.920,
           0.925, 0.930, 0.935, 0.940, 0.945, 0.950, 0.955, 0.960, 0.965, 0.970, 0.975,
           0.980, 0.985, 0.990, 0.995, 1.000, 1.005, 1.010, 1.015, 1.020, 1.025, 1.030,
           1.035, 1.040, 1.045, 1.050, 1.055, 1.060, 1.065, 1.070, 1.075, 1.080, 1.085,
           1.090, 1.095, 1.100, 1.105, 1.110, 1.115, 1.120, 1.125, 1.130, 1.135, 1.140,
           1.145, 1.150, 1.155, 1.160, 1.165, 1.170, 1.175, 1.180, 1.185, 1.190, 1.195]
  step_frequencies: [1.21, 1.22, 1.23, 1.24, 1.25, 1.26, 1.27, 1.28, 1.29, 1.30, 1.31, 1.32,
                     1.33, 1.34, 1.35, 1.36, 1.37, 1.38, 1.39, 1.40, 1.41,
                     1.42, 1.43, 1.44, 1.45, 1.46, 1.47, 1.48, 1.49, 1.50,
                     1.51, 1.52, 1.53, 1.54]
  u_e:
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.464, 0.443, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.497, 0.474, 0.453, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.507, 0.485, 0.463, 0.445, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.516, 0.496, 0.472, 0.451, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.527, 0.506, 0.479, 0.458, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.536, 0.515, 0.486, 0.464, 0.445, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.547, 0.524, 0.493, 0.471, 0.453, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.557, 0.534, 0.501, 0.481, 0.461, 0.445, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.568, 0.543, 0.511, 0.491, 0.469, 0.453, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.579, 0.551, 0.521, 0.501, 0.477, 0.459, 0.443, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.591, 0.561, 0.531, 0.509, 0.485, 0.465, 0.449, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.600, 0.571, 0.540, 0.516, 0.493, 0.472, 0.454, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.581, 0.549, 0.523, 0.501, 0.479, 0.460, 0.446, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.595, 0.557, 0.531, 0.509, 0.487, 0.466, 0.452, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.600, 0.572, 0.540, 0.518, 0.495, 0.473, 0.458, 0.448, 0.452, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.585, 0.550, 0.527, 0.503, 0.480, 0.464, 0.453, 0.444, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.594, 0.559, 0.536, 0.512, 0.488, 0.470, 0.456, 0.447, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.600, 0.575, 0.547, 0.521, 0.497, 0.476, 0.460, 0.451, 0.443, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.586, 0.561, 0.530, 0.505, 0.484, 0.466, 0.455, 0.446, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.592, 0.566, 0.539, 0.514, 0.492, 0.474, 0.459, 0.450, 0.440, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.600, 0.574, 0.548, 0.524, 0.501, 0.481, 0.465, 0.453, 0.443, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.583, 0.556, 0.534, 0.511, 0.489, 0.472, 0.460, 0.449, 0.443, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.591, 0.565, 0.544, 0.519, 0.497, 0.479, 0.466, 0.455, 0.443, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.600, 0.573, 0.552, 0.526, 0.504, 0.488, 0.473, 0.461, 0.449, 0.449, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.582, 0.560, 0.533, 0.510, 0.496, 0.478, 0.467, 0.456, 0.442, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.590, 0.568, 0.541, 0.517, 0.503, 0.483, 0.471, 0.463, 0.449, 0.456, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.599, 0.576, 0.549, 0.527, 0.510, 0.489, 0.475, 0.467, 0.457, 0.443, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.584, 0.557, 0.538, 0.517, 0.495, 0.479, 0.471, 0.462, 0.444, 0.462, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.595, 0.565, 0.547, 0.524, 0.501, 0.484, 0.474, 0.466, 0.453, 0.452, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.600, 0.577, 0.555, 0.532, 0.508, 0.490, 0.478, 0.469, 0.461, 0.443, 0.468, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.588, 0.563, 0.541, 0.516, 0.496, 0.483, 0.474, 0.465, 0.452, 0.461, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.599, 0.571, 0.548, 0.524, 0.502, 0.490, 0.478, 0.469, 0.460, 0.444, 0.475, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.600, 0.578, 0.556, 0.532, 0.510, 0.494, 0.483, 0.473, 0.466, 0.446, 0.470, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.585, 0.565, 0.541, 0.517, 0.498, 0.487, 0.477, 0.472, 0.453, 0.453, 0.481, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.592, 0.572, 0.549, 0.525, 0.505, 0.492, 0.483, 0.480, 0.462, 0.442, 0.479, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.580, 0.556, 0.532, 0.513, 0.497, 0.491, 0.485, 0.478, 0.451, 0.462, 0.488, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.587, 0.562, 0.540, 0.520, 0.503, 0.494, 0.489, 0.482, 0.461, 0.446, 0.488, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.596, 0.570, 0.548, 0.529, 0.510, 0.498, 0.492, 0.485, 0.472, 0.448, 0.471, 0.502, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.578, 0.555, 0.539, 0.517, 0.503, 0.495, 0.488, 0.481, 0.455, 0.458, 0.497, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.586, 0.563, 0.546, 0.526, 0.509, 0.498, 0.491, 0.484, 0.463, 0.458, 0.480, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.599, 0.574, 0.554, 0.534, 0.514, 0.501, 0.494, 0.486, 0.477, 0.457, 0.470, 0.506, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.585, 0.562, 0.541, 0.519, 0.506, 0.497, 0.491, 0.485, 0.466, 0.469, 0.489, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.592, 0.571, 0.548, 0.526, 0.512, 0.500, 0.498, 0.492, 0.476, 0.469, 0.481, 0.510, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.599, 0.578, 0.556, 0.534, 0.518, 0.506, 0.500, 0.500, 0.485, 0.460, 0.481, 0.498, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.586, 0.565, 0.541, 0.525, 0.513, 0.502, 0.502, 0.495, 0.469, 0.482, 0.493, 0.514, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.594, 0.573, 0.548, 0.533, 0.518, 0.506, 0.506, 0.501, 0.481, 0.473, 0.493, 0.507, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.580, 0.557, 0.542, 0.525, 0.511, 0.510, 0.505, 0.515, 0.464, 0.495, 0.505, 0.518, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.590, 0.567, 0.549, 0.530, 0.516, 0.512, 0.509, 0.514, 0.506, 0.486, 0.506, 0.517, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.600, 0.577, 0.556, 0.535, 0.522, 0.516, 0.512, 0.508, 0.491, 0.478, 0.508, 0.516, 0.521, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.591, 0.564, 0.539, 0.527, 0.520, 0.516, 0.512, 0.515, 0.502, 0.502, 0.519, 0.528, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.600, 0.577, 0.549, 0.532, 0.520, 0.520, 0.515, 0.511, 0.514, 0.512, 0.522, 0.529, 0.525, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.584, 0.562, 0.538, 0.524, 0.520, 0.519, 0.521, 0.522, 0.527, 0.532, 0.532, 0.540, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.590, 0.568, 0.544, 0.531, 0.525, 0.523, 0.525, 0.526, 0.534, 0.517, 0.514, 0.542, 0.530, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.600, 0.574, 0.551, 0.537, 0.532, 0.528, 0.529, 0.531, 0.540, 0.512, 0.503, 0.527, 0.553, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.589, 0.558, 0.544, 0.539, 0.532, 0.533, 0.535, 0.532, 0.520, 0.511, 0.505, 0.539, 0.536, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.597, 0.568, 0.553, 0.544, 0.538, 0.537, 0.539, 0.536, 0.527, 0.519, 0.516, 0.524, 0.541, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.580, 0.562, 0.549, 0.542, 0.542, 0.544, 0.543, 0.535, 0.527, 0.527, 0.527, 0.523, 0.539, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.589, 0.571, 0.555, 0.549, 0.549, 0.549, 0.548, 0.542, 0.536, 0.538, 0.536, 0.536, 0.522, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.574, 0.564, 0.555, 0.556, 0.554, 0.553, 0.549, 0.544, 0.548, 0.551, 0.552, 0.528, 0.535, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.580, 0.562, 0.564, 0.559, 0.557, 0.556, 0.553, 0.556, 0.562, 0.560, 0.535, 0.524, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.583, 0.570, 0.567, 0.564, 0.560, 0.561, 0.564, 0.566, 0.567, 0.543, 0.533, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.586, 0.576, 0.572, 0.568, 0.569, 0.569, 0.570, 0.572, 0.554, 0.542, 0.527, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.588, 0.580, 0.577, 0.576, 0.575, 0.574, 0.576, 0.563, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.593, 0.589, 0.586, 0.581, 0.579, 0.580, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.599, 0.596, 0.591, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
  u_s:
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.875, 0.877, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.877, 0.879, 0.881, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.881, 0.883, 0.885, 0.888, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.885, 0.888, 0.889, 0.891, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.889, 0.891, 0.892, 0.893, 0.897, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.893, 0.895, 0.895, 0.896, 0.899, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.897, 0.898, 0.898, 0.899, 0.902, 0.907, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.901, 0.903, 0.901, 0.903, 0.905, 0.909, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.906, 0.907, 0.905, 0.907, 0.909, 0.912, 0.917, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.911, 0.911, 0.909, 0.911, 0.912, 0.915, 0.919, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.916, 0.915, 0.913, 0.915, 0.915, 0.918, 0.921, 0.928, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.920, 0.919, 0.917, 0.918, 0.919, 0.921, 0.924, 0.928, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.924, 0.921, 0.921, 0.922, 0.924, 0.926, 0.931, 0.939, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.930, 0.925, 0.925, 0.926, 0.927, 0.929, 0.933, 0.939, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.933, 0.931, 0.929, 0.930, 0.931, 0.932, 0.936, 0.942, 0.971, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.938, 0.933, 0.934, 0.935, 0.935, 0.939, 0.944, 0.951, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.942, 0.937, 0.938, 0.938, 0.939, 0.942, 0.946, 0.953, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.945, 0.945, 0.943, 0.943, 0.943, 0.944, 0.948, 0.955, 0.962, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.950, 0.949, 0.947, 0.947, 0.948, 0.951, 0.957, 0.964, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.954, 0.952, 0.951, 0.951, 0.952, 0.954, 0.958, 0.965, 0.971, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.958, 0.957, 0.955, 0.955, 0.956, 0.957, 0.961, 0.966, 0.973, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.961, 0.960, 0.960, 0.960, 0.961, 0.964, 0.969, 0.975, 0.986, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.966, 0.964, 0.964, 0.964, 0.964, 0.967, 0.971, 0.978, 0.983, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.970, 0.969, 0.968, 0.967, 0.968, 0.971, 0.974, 0.980, 0.985, 1.008, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.973, 0.973, 0.971, 0.971, 0.974, 0.977, 0.983, 0.989, 0.992, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.978, 0.977, 0.975, 0.975, 0.978, 0.980, 0.985, 0.993, 0.997, 1.030, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.982, 0.981, 0.979, 0.979, 0.981, 0.983, 0.987, 0.996, 1.002, 1.005, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.986, 0.984, 0.985, 0.985, 0.986, 0.990, 0.998, 1.006, 1.004, 1.052, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.991, 0.988, 0.989, 0.989, 0.989, 0.992, 0.999, 1.007, 1.010, 1.030, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.995, 0.994, 0.993, 0.993, 0.993, 0.995, 1.000, 1.008, 1.016, 1.013, 1.073, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 1.000, 0.998, 0.998, 0.997, 0.998, 1.003, 1.010, 1.018, 1.020, 1.056, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 1.006, 1.002, 1.002, 1.001, 1.001, 1.006, 1.012, 1.019, 1.026, 1.027, 1.095, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 1.008, 1.006, 1.006, 1.005, 1.005, 1.009, 1.015, 1.022, 1.030, 1.026, 1.081, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 1.011, 1.011, 1.010, 1.009, 1.011, 1.018, 1.024, 1.034, 1.033, 1.052, 1.117, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 1.016, 1.015, 1.014, 1.013, 1.015, 1.020, 1.028, 1.040, 1.040, 1.034, 1.106, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 1.020, 1.018, 1.018, 1.019, 1.022, 1.032, 1.042, 1.052, 1.041, 1.078, 1.139, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 1.025, 1.022, 1.022, 1.022, 1.025, 1.033, 1.043, 1.054, 1.050, 1.052, 1.131, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 1.030, 1.027, 1.026, 1.027, 1.029, 1.034, 1.044, 1.055, 1.059, 1.051, 1.103, 1.174, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 1.032, 1.031, 1.032, 1.032, 1.036, 1.046, 1.056, 1.067, 1.057, 1.081, 1.156, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 1.038, 1.035, 1.037, 1.037, 1.040, 1.047, 1.057, 1.068, 1.065, 1.076, 1.128, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 1.045, 1.042, 1.041, 1.042, 1.043, 1.048, 1.058, 1.069, 1.077, 1.070, 1.109, 1.181, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 1.049, 1.046, 1.046, 1.046, 1.052, 1.060, 1.071, 1.083, 1.078, 1.104, 1.153, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 1.054, 1.053, 1.051, 1.050, 1.055, 1.061, 1.077, 1.088, 1.088, 1.099, 1.138, 1.200, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 1.059, 1.058, 1.056, 1.055, 1.058, 1.064, 1.077, 1.093, 1.097, 1.083, 1.133, 1.178, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 1.063, 1.062, 1.060, 1.061, 1.068, 1.077, 1.093, 1.107, 1.092, 1.129, 1.166, 1.218, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 1.070, 1.067, 1.065, 1.067, 1.070, 1.079, 1.095, 1.112, 1.105, 1.113, 1.161, 1.203, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.073, 1.070, 1.072, 1.074, 1.081, 1.096, 1.113, 1.144, 1.101, 1.159, 1.195, 1.236, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.080, 1.077, 1.077, 1.078, 1.083, 1.098, 1.113, 1.139, 1.149, 1.143, 1.191, 1.229, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.088, 1.085, 1.082, 1.081, 1.085, 1.098, 1.114, 1.129, 1.130, 1.133, 1.190, 1.223, 1.254, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.095, 1.089, 1.085, 1.089, 1.099, 1.114, 1.131, 1.156, 1.163, 1.178, 1.221, 1.257, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.102, 1.098, 1.091, 1.093, 1.097, 1.115, 1.134, 1.150, 1.174, 1.192, 1.220, 1.253, 1.273, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.104, 1.100, 1.097, 1.100, 1.114, 1.136, 1.158, 1.181, 1.206, 1.232, 1.252, 1.286, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.109, 1.106, 1.102, 1.105, 1.117, 1.137, 1.160, 1.182, 1.210, 1.212, 1.227, 1.284, 1.292, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.118, 1.111, 1.107, 1.109, 1.122, 1.139, 1.161, 1.183, 1.214, 1.202, 1.212, 1.261, 1.315, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.122, 1.112, 1.115, 1.127, 1.140, 1.163, 1.184, 1.203, 1.209, 1.218, 1.232, 1.295, 1.313, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.129, 1.121, 1.123, 1.130, 1.144, 1.164, 1.185, 1.205, 1.215, 1.225, 1.242, 1.275, 1.316, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.131, 1.130, 1.135, 1.147, 1.167, 1.188, 1.212, 1.221, 1.233, 1.253, 1.277, 1.291, 1.331, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.137, 1.137, 1.139, 1.152, 1.171, 1.191, 1.215, 1.228, 1.240, 1.264, 1.285, 1.305, 1.309, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.138, 1.146, 1.158, 1.176, 1.194, 1.216, 1.234, 1.248, 1.273, 1.298, 1.322, 1.315, 1.346, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.163, 1.164, 1.182, 1.198, 1.218, 1.240, 1.255, 1.281, 1.308, 1.328, 1.321, 1.328, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.185, 1.190, 1.206, 1.222, 1.242, 1.262, 1.287, 1.311, 1.335, 1.327, 1.336, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.206, 1.214, 1.230, 1.249, 1.269, 1.291, 1.313, 1.337, 1.337, 1.344, 1.349, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.228, 1.239, 1.256, 1.275, 1.295, 1.316, 1.339, 1.346, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.253, 1.268, 1.285, 1.300, 1.319, 1.343, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.298, 1.315, 1.331, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
