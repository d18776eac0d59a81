# The walker_sim model for the push-off gaits (config/pushoff/cpg.yaml): config/walker.yaml
# with Coulomb friction 0.8 at heel and toe. The push-off gaits' trailing toe slides for
# 15-40 ms before it leaves; with the paper's no-slip contacts they fall at their first step
# (research/notes/orbits.md, pieces 6 and 7).
# Parameters of the walker_sim node's model and integrator (SI units).  Every key is optional;
# a missing key keeps the default of walker_sim/params.py, where each field's unit, range and
# origin are listed.  Values outside their range stop the node at start with an error naming
# this file, the key, the value and the allowed range.

walker:
  m_body: 40.7        # kg, head, arms and trunk (Winter fractions of 60 kg)
  l_body: 0.50        # m
  c_body: 0.25        # m, hip to upper-body centre of mass
  m_thigh: 6.0        # kg, each
  l_thigh: 0.40       # m
  m_shank: 2.8        # kg, each
  l_shank: 0.40       # m
  m_foot: 0.87        # kg, each
  foot_heel: 0.05     # m, ankle to heel along the sole
  foot_toe: 0.15      # m, ankle to toe along the sole
  gravity: 9.81       # m/s^2
  slope: 0.0          # rad, positive = downhill
  step_x: .inf        # m, edge of a step-down along the ground line; .inf (or null) = no step
  step_height: 0.0    # m, [0, 0.2], how far the ground drops from the edge on; 0 = no step
  friction_coefficient: 0.8   # -, [0, 10] or .inf (null): Coulomb friction of heel and toe

simulation:
  control_period: 0.002          # s, commands are held over one period (zero-order hold)
  substeps: 1                    # RK4 steps per control period (2 changes the reference gait by <0.1 %)
  event_time_tol: 1.0e-7         # s, event location tolerance
  position_guard_offset: 1.0e-7  # m
  force_guard_offset: 1.0e-6     # N
  slide_guard_offset: 1.0e-6     # m/s, a slide ends when its speed reverses by this (finite friction)
  penetration_limit: 1.0e-6      # m, a heel or toe deeper than this is a reported fall
  damping_hip: 0.5               # N m s/rad
  damping_knee: 2.0525           # N m s/rad
  damping_ankle_contact: 2.0     # N m s/rad, foot on the ground
  damping_ankle_air: 0.2         # N m s/rad, foot in the air
  max_stiffness: 2000.0          # N m/rad, commands are clamped to [0, max_stiffness]
  max_equilibrium: 1.5           # rad, commands are clamped to [-max, max]
  fall_hip_height: 0.45          # m
  fall_body_tilt: 1.0            # rad
  swing_clearance: 0.002         # m
  bent_knee_landing: 2.0e-3      # rad
  max_events_in_window: 40       # more events than this within chatter_window is a fall
  chatter_window: 0.05           # s
  knee_release: 'heel_strike'    # 'heel_strike' or 'heel_off'
