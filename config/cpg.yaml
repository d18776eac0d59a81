# CPG controller parameters (cpg_controller/params.py documents every equation).
# Each line: value  # unit, allowed range, origin. Missing keys take the defaults below.
# Origins: SI = stand-in gait (reference/stand-in-gait.md), SP = starting point
# (reference/cpg-starting-point.md), M11 = Matsuoka (2011), T91 = Taga et al. (1991).
# The built-in defaults reproduce the stand-in programs (test_cpg_network.py); terms the
# stand-in did not have start at 0 there (clearance, stance-ankle stiffening, co-activation)
# with the starting-point value named in the comment. This file departs from them by the
# ankle drive gains and set G below (test_cpg_params.py lists every departure).
# The two ankle drive gains (research/notes/speed_envelope.md, "One set") make u_e move the stance and
# trailing ankle offsets, so that u_e sets speed through step length (0.47-0.63 m/s) and u_s
# sets cadence; at u_e = u_e_nominal the offsets are unchanged.
# "Set G" (research/notes/gait_map.md, "Searching for stable faster gaits"; research/data/stability/
# opt_robust_g.json): stronger hip and a little ankle derivative feedback, the paper's
# stance-ankle stiffening in dorsiflexion (angle and rate), knee extension damping and a weak
# hip washout make the gaits stable limit cycles (largest step-to-step multiplier 0.72-0.87
# at u_e 0.50-0.58) that survive +-5 % kicks of every rate. The built-in defaults
# (CpgParams()) stay the stand-in reproduction.

# Hip equilibrium units: the rhythm generator, reset at heel strike; hip stiffness.
hip:
  tau_rise: 0.14935                     # s, [0.005, 2], tau_a / 3; period 2 T_s of SI (M11)
  tau_adapt: 0.44805                    # s, [0.01, 10], 3 tau_r: near-sinusoidal (M11)
  adaptation: 2.5                       # -, [0, 10], beta, SP and T91
  mutual_inhibition: 1.4                # -, [0, 10], w_fe > 1 + tau_r/tau_a (M11)
  left_right_inhibition: 0.1            # -, [0, 5], w_lr: anti-phase, near-sine
  tonic_weight: 1.0                     # -, [0.01, 10], c_hip, SP
  output_gain: 0.8945                   # rad, [0, 5], A_h = 0.2156 rad at u_e = 0.5 (SI)
  offset: 0.0                           # rad, [-0.6, 0.6], symmetric gait
  rate_to_equilibrium: 0.059984         # s, [0, 0.5], g_d; set G (research/notes/gait_map.md), SI 0.0204
  rate_to_neuron: 0.0                   # s/rad, [0, 5], derivative feedback on neurons
  stiffness: 195.83                     # N m/rad, [0, 1000], SI
  reset_strength: 1.0                   # -, [0, 1], Taga-style phase reset, 1 = full
  reset_phase: 0.242882                 # rad, [-3.14159, 3.14159], psi, SI
  swing_flexion: 0.0                    # rad, [0, 1], non-stance hip from heel strike to its knee gate; 0 = off
  washout_gain: 0.306925                # s/rad, [0, 10], set G; 3.0 gave a complex pair
  washout_reference_rate: 1.0           # -, [0.001, 1], 1 = previous step; < 1 = running mean
  equilibrium_min: -0.6                 # rad, [-1.5, 1.5], SP
  equilibrium_max: 0.6                  # rad, [-1.5, 1.5], SP
  stiffness_min: 20.0                   # N m/rad, [0, 1000], SP: ~50 needed to walk
  stiffness_max: 500.0                  # N m/rad, [0, 2000], SP range x 2

# Knee equilibrium units: a fast follower switched between flexion and extension.
knee:
  tau_rise: 0.005                       # s, [0.002, 2], fast: SI switches at once
  tau_adapt: 0.2                        # s, [0.005, 10], 10 tau_r
  adaptation: 0.0                       # -, [0, 10], beta 0: a follower, no overshoot
  mutual_inhibition: 0.5                # -, [0, 10], gain 1 / (1 + b - w) = 2
  tonic_weight: 1.0                     # -, [0, 10], c_knee, SP
  hip_coupling: 0.0                     # -, [-5, 5], hip -> knee (f->f, e->e), SP 1.0
  output_gain: 1.5                      # rad, [0, 5], g_knee, SP
  offset: 0.0                           # rad, [-0.5, 1.2], SI: extended = 0
  flexion_drive: 0.4809                 # -, [0, 10], K_f = 0.7214 rad at u_e 0.5, SI
  extension_drive: 0.4809               # -, [0, 10], equilibrium 0 after the gate
  extension_delay: 0.1410496            # s, [0, 2], t_ke, SI
  extension_inter_leg_angle: 0.3921589  # rad, [-1, 1.5], alpha_ke, SI
  extension_rate_to_equilibrium: 0.0168 # s, [0, 0.5], extension damping k g; set G
  clearance_gain: 0.0                   # 1/m, [0, 100], SP: 10; SI walks without
  clearance_reference: 0.03             # m, [0, 0.3], SP
  stiffness: 21.461                     # N m/rad, [0, 500], SI
  equilibrium_min: 0.0                  # rad, [-0.5, 1.5], no hyperextension
  equilibrium_max: 1.2                  # rad, [0, 2.5], SP
  stiffness_min: 2.0                    # N m/rad, [0, 500], SP
  stiffness_max: 60.0                   # N m/rad, [0, 1000], SP range x 2

# Ankle equilibrium units, role programs (stance / trailing / swing) and reflexes.
ankle:
  tau_rise: 0.0425                      # s, [0.002, 2], SP: half the hip (DESIGN)
  tau_adapt: 0.51                       # s, [0.005, 10], SP: half the hip (DESIGN)
  adaptation: 2.5                       # -, [0, 10], SP
  mutual_inhibition: 2.0                # -, [0, 10], SP
  tonic_weight: 1.0                     # -, [0, 10], SP
  hip_coupling: 1.0                     # -, [-5, 5], hip -> ankle (f->f, e->e), SP
  output_gain: 0.0                      # rad, [0, 2], SP 0.3; 0 reproduces SI
  offset_stance: 0.0212156              # rad, [-0.5, 0.5], a_mid, SI
  offset_trailing: -0.0613977           # rad, [-0.5, 0.5], trailing push, SI
  offset_swing: 0.0                     # rad, [-0.5, 0.7], overridden by level_gain = 1
  drive_gain_stance: 0.424              # rad, [-1, 1], d offset_stance / d u_e; speed_envelope.md
  drive_gain_trailing: -0.168           # rad, [-1, 1], d offset_trailing / d u_e; one set
  stiffness_stance: 244.585             # N m/rad, [0, 2000], SI
  stiffness_trailing: 143.2335          # N m/rad, [0, 2000], SI
  stiffness_swing: 23.3515              # N m/rad, [0, 500], SI
  level_gain: 1.0                       # -, [0, 1], swing foot held level, SI
  level_angle: 0.1550566                # rad, [-0.5, 0.7], delta_f toe-up, SI
  clearance_gain: 0.0                   # 1/m, [0, 100], into the dorsiflexor
  rate_to_equilibrium: 0.006346         # s, [0, 0.5], ankle derivative feedback; set G
  rate_to_neuron: 0.05                  # s/rad, [0, 5], SP (0 effect if gain 0)
  touchdown_match_gain: 1.0             # -, [0, 1], SI: a_0 = ankle at strike
  touchdown_match_tau: 0.033955         # s, [0.001, 1], set G; SI 0.034
  swing_match_gain: 0.0                 # -, [0.0, 1.0], swing ankle starts at its toe-off angle; 0 = off (reference.py)
  swing_match_tau: 0.1                  # s, [0.001, 1.0], two cascaded lags from the toe-off angle to the program
  push_off_offset: 0.0                  # rad, [-1, 0], stance plantarflexion burst; 0 = off
  push_off_stiffness: 0.0               # N m/rad, [0, 1000], added during the burst
  push_off_height: 0.02                 # m, [0, 0.3], swing heel below this: burst on
  push_off_knee_angle: 0.01             # rad, [0, 0.5], and the swing knee this straight
  heel_off_push_offset: 0.0             # rad, [-1, 0], burst from the stance heel lift off; 0 = off
  heel_off_push_stiffness: 0.0          # N m/rad, [0, 1000], added at full burst
  heel_off_push_rise_tau: 0.0           # s, [0, 1], first-order onset; 0 = a step
  heel_off_height: 0.0                  # m, [0, 0.1], stance heel this high, toe on: trigger
  dorsiflexion_stiffness: 49.19289      # N m/rad^2, [0, 5000], set G; SP: 1000
  dorsiflexion_rate_stiffness: 6.156251 # N m s/rad^2, [0, 500], set G; SP: 50
  equilibrium_min: -0.3                 # rad, [-1, 1], SP, SI clip
  equilibrium_max: 0.7                  # rad, [-1, 1.2], SP, SI clip
  stiffness_min: 5.0                    # N m/rad, [0, 500], SP
  stiffness_max: 800.0                  # N m/rad, [0, 2000], SP

# Stiffness units: k = kappa[role] u_s^q (1 + rho s), s driven by co-activation.
stiffness_units:
  time_constant: 0.05                   # s, [0.002, 5], tau_s, SP
  coactivation_hip: 0.0                 # -, [0, 10], sigma_hip
  coactivation_knee: 0.0                # -, [0, 10], sigma_knee
  coactivation_ankle: 0.0               # -, [0, 10], sigma_ankle
  modulation_hip: 0.2                   # -, [0, 5], rho, SP
  modulation_knee: 0.2                  # -, [0, 5], rho, SP
  modulation_ankle: 0.2                 # -, [0, 5], rho, SP
  hip_left_right: 0.5                   # -, [0, 0.95], SP; < 1 keeps the units stable
  hip_to_knee: 1.0                      # -, [0, 5], ipsilateral, SP
  hip_to_ankle: 1.0                     # -, [0, 5], ipsilateral, SP

# Admissible descending inputs and how u_s sets the rhythm and the stiffness.
drive:
  u_e_nominal: 0.5                      # -, [0.01, 5], SP
  u_e_min: 0.2                          # -, [0.01, 5], supervisor saturation, SP
  u_e_max: 1.0                          # -, [0.01, 5], supervisor saturation, SP
  u_s_nominal: 1.0                      # -, [0.05, 10], SP
  u_s_min: 0.5                          # -, [0.05, 10], supervisor saturation, SP
  u_s_max: 2.5                          # -, [0.05, 10], supervisor saturation, SP
  rhythm_exponent: 0.5                  # -, [0, 2], tau ~ u_s^-p: tracks sqrt(k)
  stiffness_exponent: 1.0               # -, [0, 2], k ~ u_s^q, SP

# Control period and the longest step accepted (longer gaps are clamped).
timing:
  control_period: 0.002                 # s, [0.0001, 0.05], DESIGN: 2 ms
  max_step: 0.02                        # s, [0.0001, 0.2], longer steps are clamped
