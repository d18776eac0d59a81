# Gait supervisor (neural signal controller, DESIGN.md section 5).
# Every value is validated at load; an error names this file, the key, the value and the
# allowed range. Absent keys keep the defaults of gait_supervisor/params.py.
# Region, drive limits and feed-forward are written by `python -m cpg_walker.experiments configure`
# from the gait map data/experiments/gait_map (config/cpg.yaml); docs/experiments.md.

leg_length: 0.8          # m, l in V/sqrt(g l); paper section 3.1
gravity: 9.81            # m/s^2

initial_target:          # chased until the first message on gait/desired_*
  speed: 0.5474         # m/s, steady_medium: mid-envelope (docs/experiments.md)
  step_frequency: 1.1783 # Hz

target_limits:           # requests above these are rejected as absurd (not clipped)
  max_speed: 3.0         # m/s
  max_step_frequency: 4.0  # Hz

gains:                   # discrete PD per heel strike; checked in-process, docs/experiments.md
  speed_p: 0.15          # G_pe, u_e per m/s of speed error
  speed_d: 0.1           # G_de, u_e per m/s of step-to-step speed change
  frequency_p: 0.8       # G_ps, u_s per Hz of step frequency error
  frequency_d: 0.2       # G_ds, u_s per Hz of step-to-step frequency change

drive_limits:            # the box around the drive region below
  u_e_min: 0.46
  u_e_max: 0.64
  u_s_min: 0.85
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
    - [0.5200, 0.8500]
    - [0.5600, 0.9000]
    - [0.5800, 0.9500]
    - [0.5800, 1.0000]
    - [0.6000, 1.0500]
    - [0.6200, 1.1000]
    - [0.6400, 1.1500]
    - [0.5400, 1.1500]
    - [0.5200, 1.1000]
    - [0.5200, 1.0500]
    - [0.4800, 1.0000]
    - [0.4800, 0.9500]
    - [0.4600, 0.9000]
    - [0.4600, 0.8500]

# Desired (speed, step frequency) outside this polygon are clipped into it with a warning
# (a reachable speed is kept and the step frequency moved; beyond the reachable speeds, the
# nearest boundary point). Vertices [speed m/s, step frequency Hz], counter-clockwise: the
# measured gaits at the drive region's vertices.
reachable_region:
  vertices:
    - [0.5166, 1.1074]
    - [0.5723, 1.1454]
    - [0.6033, 1.1765]
    - [0.6170, 1.2092]
    - [0.6480, 1.2368]
    - [0.6789, 1.2642]
    - [0.7085, 1.2907]
    - [0.6179, 1.3055]
    - [0.5778, 1.2707]
    - [0.5651, 1.2392]
    - [0.4762, 1.1834]
    - [0.4685, 1.1534]
    - [0.3639, 1.0779]
    - [0.3918, 1.0650]

# Nominal drive over a grid of desired gaits (rows: speeds m/s, columns: step frequencies Hz),
# the gait map inverted by linear interpolation over its stable points; null = outside
# their convex hull (the nearest measured cell is used there).
feed_forward:
  interpolation: scattered
  speeds: [0.360, 0.365, 0.370, 0.375, 0.380, 0.385, 0.390, 0.395, 0.400, 0.405, 0.410, 0.415,
           0.420, 0.425, 0.430, 0.435, 0.440, 0.445, 0.450, 0.455, 0.460, 0.465, 0.470,
           0.475, 0.480, 0.485, 0.490, 0.495, 0.500, 0.505, 0.510, 0.515, 0.520, 0.525,
           0.530, 0.535, 0.540, 0.545, 0.550, 0.555, 0.560, 0.565, 0.570, 0.575, 0.580,
           0.585, 0.590, 0.595, 0.600, 0.605, 0.610, 0.615, 0.620, 0.625, 0.630, 0.635,
           0.640, 0.645, 0.650, 0.655, 0.660, 0.665, 0.670, 0.675, 0.680, 0.685, 0.690,
           0.695, 0.700, 0.705, 0.710]
  step_frequencies: [1.06, 1.07, 1.08, 1.09, 1.10, 1.11, 1.12, 1.13, 1.14, 1.15, 1.16, 1.17,
                     1.18, 1.19, 1.20, 1.21, 1.22, 1.23, 1.24, 1.25, 1.26,
                     1.27, 1.28, 1.29, 1.30, 1.31]
  u_e:
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.461, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.462, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.462, 0.463, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.460, 0.463, 0.464, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.461, 0.463, 0.465, 0.465, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.462, 0.464, 0.466, 0.466, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.463, 0.464, 0.466, 0.467, 0.467, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.465, 0.465, 0.467, 0.468, 0.468, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.465, 0.468, 0.469, 0.469, 0.468, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.467, 0.468, 0.470, 0.470, 0.469, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.469, 0.469, 0.471, 0.471, 0.471, 0.470, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.471, 0.470, 0.471, 0.472, 0.472, 0.471, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.475, 0.471, 0.472, 0.473, 0.473, 0.472, 0.472, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.480, 0.473, 0.472, 0.474, 0.474, 0.474, 0.473, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.475, 0.474, 0.475, 0.475, 0.475, 0.474, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.477, 0.476, 0.475, 0.476, 0.476, 0.475, 0.475, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.479, 0.478, 0.477, 0.477, 0.477, 0.476, 0.476, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.484, 0.480, 0.479, 0.479, 0.478, 0.478, 0.477, 0.476, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.489, 0.482, 0.481, 0.480, 0.479, 0.479, 0.478, 0.478, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.495, 0.485, 0.484, 0.482, 0.481, 0.480, 0.479, 0.479, 0.478, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.489, 0.487, 0.485, 0.484, 0.483, 0.481, 0.480, 0.479, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.492, 0.490, 0.488, 0.487, 0.485, 0.484, 0.483, 0.481, 0.480, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.495, 0.493, 0.491, 0.490, 0.488, 0.487, 0.485, 0.484, 0.482, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.499, 0.496, 0.494, 0.492, 0.491, 0.490, 0.488, 0.486, 0.485, 0.484, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.504, 0.499, 0.497, 0.495, 0.494, 0.492, 0.490, 0.489, 0.488, 0.486, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.503, 0.500, 0.498, 0.497, 0.495, 0.493, 0.492, 0.490, 0.489, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.507, 0.504, 0.502, 0.499, 0.498, 0.496, 0.494, 0.493, 0.491, 0.490, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.510, 0.508, 0.505, 0.503, 0.501, 0.499, 0.497, 0.495, 0.494, 0.492, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.514, 0.512, 0.509, 0.507, 0.504, 0.502, 0.500, 0.498, 0.496, 0.495, 0.494, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.518, 0.515, 0.513, 0.510, 0.508, 0.505, 0.503, 0.501, 0.499, 0.497, 0.496, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.522, 0.519, 0.516, 0.514, 0.512, 0.509, 0.506, 0.504, 0.502, 0.500, 0.499, 0.497, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.523, 0.520, 0.518, 0.515, 0.512, 0.510, 0.508, 0.505, 0.503, 0.501, 0.500, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.528, 0.524, 0.521, 0.519, 0.516, 0.513, 0.511, 0.509, 0.506, 0.504, 0.502, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.533, 0.529, 0.526, 0.523, 0.520, 0.517, 0.515, 0.512, 0.510, 0.507, 0.505, 0.504, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.533, 0.530, 0.527, 0.524, 0.521, 0.518, 0.516, 0.513, 0.511, 0.508, 0.506, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.539, 0.534, 0.531, 0.528, 0.525, 0.522, 0.519, 0.516, 0.514, 0.511, 0.509, 0.507, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.539, 0.535, 0.532, 0.529, 0.526, 0.523, 0.520, 0.517, 0.515, 0.512, 0.510, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.544, 0.540, 0.536, 0.533, 0.530, 0.527, 0.524, 0.521, 0.518, 0.516, 0.513, 0.511, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.549, 0.545, 0.541, 0.537, 0.534, 0.531, 0.528, 0.525, 0.522, 0.519, 0.516, 0.514, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.550, 0.546, 0.542, 0.538, 0.535, 0.532, 0.528, 0.526, 0.523, 0.520, 0.517, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.556, 0.551, 0.547, 0.543, 0.539, 0.536, 0.532, 0.529, 0.526, 0.524, 0.520, 0.518, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.561, 0.556, 0.552, 0.548, 0.544, 0.540, 0.536, 0.533, 0.530, 0.527, 0.524, 0.521, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.562, 0.557, 0.553, 0.549, 0.544, 0.540, 0.537, 0.534, 0.531, 0.528, 0.525, 0.522, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.567, 0.562, 0.558, 0.554, 0.549, 0.545, 0.541, 0.538, 0.535, 0.532, 0.529, 0.526, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.568, 0.563, 0.559, 0.554, 0.550, 0.546, 0.543, 0.539, 0.536, 0.533, 0.530, 0.526, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.574, 0.569, 0.564, 0.560, 0.555, 0.551, 0.548, 0.544, 0.540, 0.537, 0.533, 0.530, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.575, 0.570, 0.565, 0.560, 0.556, 0.552, 0.548, 0.544, 0.541, 0.537, 0.534, 0.532, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.580, 0.576, 0.571, 0.566, 0.561, 0.557, 0.553, 0.549, 0.545, 0.541, 0.538, 0.535, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.581, 0.577, 0.572, 0.567, 0.562, 0.558, 0.554, 0.550, 0.546, 0.542, 0.539, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.586, 0.582, 0.577, 0.573, 0.568, 0.563, 0.558, 0.554, 0.550, 0.547, 0.543, 0.539, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.587, 0.583, 0.578, 0.573, 0.568, 0.563, 0.559, 0.555, 0.551, 0.547, 0.544, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.588, 0.583, 0.578, 0.573, 0.569, 0.564, 0.559, 0.556, 0.552, 0.548, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.593, 0.589, 0.583, 0.578, 0.574, 0.569, 0.565, 0.560, 0.557, 0.553, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.594, 0.589, 0.584, 0.579, 0.574, 0.570, 0.565, 0.561, 0.557, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.599, 0.595, 0.589, 0.584, 0.579, 0.575, 0.571, 0.566, 0.562, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.600, 0.595, 0.590, 0.585, 0.580, 0.576, 0.571, 0.567, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.605, 0.601, 0.596, 0.591, 0.585, 0.580, 0.576, 0.572, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.606, 0.601, 0.596, 0.591, 0.586, 0.581, 0.577, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.611, 0.607, 0.602, 0.597, 0.592, 0.587, 0.581, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.612, 0.607, 0.602, 0.597, 0.592, 0.586, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.617, 0.612, 0.607, 0.602, 0.597, 0.592, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.618, 0.613, 0.607, 0.602, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.624, 0.618, 0.613, 0.607, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.624, 0.618, 0.613, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.624, 0.619, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.630, 0.624, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.630, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.636, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
  u_s:
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.899, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.894, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.890, 0.908, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.866, 0.885, 0.904, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.861, 0.881, 0.900, 0.919, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.857, 0.876, 0.896, 0.914, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.853, 0.872, 0.891, 0.910, 0.929, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, 0.850, 0.868, 0.887, 0.906, 0.924, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.863, 0.883, 0.902, 0.920, 0.939, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.859, 0.878, 0.898, 0.916, 0.934, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.855, 0.874, 0.893, 0.912, 0.930, 0.949, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.851, 0.870, 0.889, 0.908, 0.926, 0.944, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.850, 0.866, 0.884, 0.904, 0.921, 0.940, 0.959, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, 0.850, 0.862, 0.880, 0.899, 0.917, 0.935, 0.954, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.858, 0.876, 0.895, 0.913, 0.931, 0.950, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.854, 0.872, 0.891, 0.909, 0.927, 0.946, 0.964, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.850, 0.868, 0.886, 0.905, 0.923, 0.941, 0.960, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.850, 0.864, 0.883, 0.901, 0.919, 0.937, 0.956, 0.975, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.850, 0.861, 0.879, 0.897, 0.915, 0.933, 0.951, 0.970, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, 0.850, 0.859, 0.876, 0.894, 0.911, 0.929, 0.947, 0.966, 0.985, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.856, 0.874, 0.891, 0.909, 0.926, 0.943, 0.961, 0.980, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.853, 0.871, 0.888, 0.906, 0.923, 0.941, 0.958, 0.976, 0.995, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.851, 0.868, 0.886, 0.903, 0.921, 0.938, 0.956, 0.974, 0.992, null, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.850, 0.865, 0.883, 0.901, 0.918, 0.935, 0.953, 0.971, 0.989, 1.007, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, 0.850, 0.863, 0.880, 0.898, 0.915, 0.933, 0.950, 0.968, 0.986, 1.004, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.861, 0.878, 0.895, 0.913, 0.930, 0.948, 0.966, 0.983, 1.001, null, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.859, 0.876, 0.893, 0.910, 0.928, 0.945, 0.963, 0.981, 0.998, 1.016, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.858, 0.875, 0.891, 0.908, 0.925, 0.943, 0.960, 0.978, 0.995, 1.013, null, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.856, 0.873, 0.889, 0.906, 0.923, 0.940, 0.957, 0.975, 0.992, 1.010, 1.029, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.855, 0.871, 0.887, 0.904, 0.921, 0.938, 0.955, 0.972, 0.989, 1.007, 1.026, null, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, 0.853, 0.869, 0.885, 0.902, 0.919, 0.936, 0.953, 0.970, 0.987, 1.004, 1.023, 1.041, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.868, 0.883, 0.900, 0.917, 0.934, 0.951, 0.968, 0.985, 1.002, 1.020, 1.038, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.867, 0.882, 0.898, 0.914, 0.931, 0.948, 0.965, 0.982, 0.999, 1.017, 1.035, null, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, 0.867, 0.881, 0.897, 0.913, 0.929, 0.946, 0.963, 0.980, 0.997, 1.014, 1.032, 1.051, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.880, 0.896, 0.912, 0.928, 0.944, 0.961, 0.978, 0.995, 1.012, 1.029, 1.048, null, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, 0.880, 0.895, 0.911, 0.927, 0.943, 0.959, 0.976, 0.993, 1.010, 1.026, 1.044, 1.063, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.894, 0.910, 0.926, 0.942, 0.958, 0.974, 0.991, 1.008, 1.024, 1.042, 1.060, null, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.894, 0.909, 0.924, 0.940, 0.957, 0.973, 0.989, 1.006, 1.022, 1.039, 1.057, 1.076, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, 0.893, 0.908, 0.923, 0.939, 0.955, 0.972, 0.988, 1.004, 1.020, 1.037, 1.054, 1.073, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.908, 0.923, 0.938, 0.954, 0.970, 0.987, 1.004, 1.020, 1.035, 1.052, 1.070, null, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.907, 0.922, 0.938, 0.953, 0.970, 0.986, 1.003, 1.019, 1.034, 1.050, 1.067, 1.085, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, 0.907, 0.922, 0.938, 0.953, 0.969, 0.985, 1.002, 1.018, 1.034, 1.050, 1.066, 1.083, null, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.923, 0.938, 0.953, 0.969, 0.985, 1.001, 1.017, 1.033, 1.049, 1.065, 1.082, 1.099, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, 0.923, 0.938, 0.953, 0.969, 0.985, 1.000, 1.016, 1.032, 1.048, 1.064, 1.081, 1.098, null, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.939, 0.954, 0.969, 0.984, 1.000, 1.016, 1.031, 1.047, 1.063, 1.080, 1.097, 1.113, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, 0.939, 0.954, 0.969, 0.984, 0.999, 1.015, 1.031, 1.047, 1.062, 1.079, 1.096, 1.112, null, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.955, 0.970, 0.984, 0.999, 1.015, 1.031, 1.047, 1.063, 1.078, 1.095, 1.111, 1.129, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, 0.956, 0.970, 0.985, 1.000, 1.015, 1.031, 1.047, 1.063, 1.079, 1.094, 1.111, 1.127, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.971, 0.986, 1.000, 1.016, 1.032, 1.047, 1.063, 1.079, 1.095, 1.110, 1.126, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, 0.973, 0.987, 1.001, 1.017, 1.032, 1.048, 1.063, 1.079, 1.095, 1.111, 1.126, 1.141, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, 0.989, 1.002, 1.017, 1.033, 1.048, 1.064, 1.080, 1.096, 1.111, 1.127, 1.142, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.004, 1.018, 1.034, 1.049, 1.065, 1.081, 1.096, 1.112, 1.127, 1.142, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.006, 1.020, 1.035, 1.050, 1.065, 1.081, 1.097, 1.112, 1.127, 1.142, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.022, 1.036, 1.051, 1.066, 1.081, 1.097, 1.112, 1.127, 1.142, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.024, 1.038, 1.052, 1.067, 1.082, 1.097, 1.112, 1.127, 1.142, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.040, 1.054, 1.068, 1.083, 1.097, 1.113, 1.128, 1.143, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.042, 1.055, 1.070, 1.084, 1.099, 1.114, 1.129, 1.144, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.057, 1.071, 1.085, 1.100, 1.115, 1.130, 1.146, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.060, 1.073, 1.087, 1.101, 1.116, 1.131, 1.147, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.075, 1.089, 1.102, 1.118, 1.133, 1.148, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.078, 1.091, 1.105, 1.119, 1.134, 1.150, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.093, 1.107, 1.121, 1.136, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.096, 1.109, 1.123, 1.138, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.111, 1.125, 1.139, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.127, 1.141, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.129, 1.143, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.145, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 1.147, null, null]
    - [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null]
