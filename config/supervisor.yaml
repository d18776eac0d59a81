# Gait supervisor (neural signal controller, DESIGN.md section 5).
# Every value is validated at load; an error names this file, the key, the value and the
# allowed range. Absent keys keep the defaults of gait_supervisor/params.py.

leg_length: 0.8          # m, l in V/sqrt(g l); paper section 3.1
gravity: 9.81            # m/s^2

initial_target:          # chased until the first message on gait/desired_*
  speed: 0.56            # m/s, paper section 3.2 (transition start)
  step_frequency: 1.06   # Hz

target_limits:           # requests above these are rejected as absurd (not clipped)
  max_speed: 3.0         # m/s
  max_step_frequency: 4.0  # Hz

gains:                   # discrete PD per heel strike; reference/cpg-starting-point.md
  speed_p: 0.3           # G_pe, u_e per m/s of speed error
  speed_d: 0.1           # G_de, u_e per m/s of step-to-step speed change
  frequency_p: 0.8       # G_ps, u_s per Hz of step frequency error
  frequency_d: 0.2       # G_ds, u_s per Hz of step-to-step frequency change

drive_limits:            # saturation; reference/cpg-starting-point.md
  u_e_min: 0.2
  u_e_max: 1.0
  u_s_min: 0.5
  u_s_max: 2.5

washout:                 # zero on a periodic gait, damps left/right alternation (DESIGN.md 3)
  enabled: false
  speed_gain: 0.3        # u_e per m/s of V(n) - V(n-1), added for one step only
  frequency_gain: 0.0    # u_s per Hz of f(n) - f(n-1)

step_limits:             # measured steps outside these are discarded, not used
  min_step_period: 0.2   # s; a second heel strike sooner than this is a duplicate
  max_step_period: 3.0   # s
  max_step_length: 1.5   # m
  contact_timeout: 0.5   # s; older foot_contacts are stale (phase fractions become NaN)

# Desired (speed, step frequency) outside this polygon are clipped to its boundary with a
# warning. Vertices [speed m/s, step frequency Hz], counter-clockwise: the box
# 0.3-1.3 m/s x 0.8-1.6 Hz cut by step lengths V/f from 0.30 m to 0.95 m. It covers the
# paper's gaits (0.46-1.15 m/s, 1.06-1.26 Hz, steps 0.53-0.89 m) with a margin; replace it
# with the region a gait map of the walker actually reached.
reachable_region:
  vertices:
    - [0.30, 0.80]
    - [0.76, 0.80]
    - [1.30, 1.36842]
    - [1.30, 1.60]
    - [0.48, 1.60]
    - [0.30, 1.00]

# Nominal drive over a grid of desired gaits: rows follow speeds, columns follow
# step_frequencies. Nothing is measured yet, so every cell holds the CPG's nominal drive
# (u_e 0.5, u_s 1.0; reference/cpg-starting-point.md) and the PD law does all the work.
# Fill it from a gait map (the drive that held each gait); with 'scattered', cells that
# were not reached may be null.
feed_forward:
  interpolation: bilinear    # bilinear (every cell) or scattered (null cells allowed)
  speeds: [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3]    # m/s
  step_frequencies: [0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6]    # Hz
  u_e:
    - [0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50]
    - [0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50]
    - [0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50]
    - [0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50]
    - [0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50]
    - [0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50]
    - [0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50]
    - [0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50]
    - [0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50]
    - [0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50]
    - [0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50, 0.50]
  u_s:
    - [1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00]
    - [1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00]
    - [1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00]
    - [1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00]
    - [1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00]
    - [1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00]
    - [1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00]
    - [1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00]
    - [1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00]
    - [1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00]
    - [1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00]
