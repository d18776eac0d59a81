# CPG parameters of the push-off gaits, written by research/scripts/swing_ankle_search.py
# --write research/data/pushoff/swing_ankle_search_stride.json:
# the push-off set of research/notes/orbits.md, pieces 7 and 8 (the paper's twelve units
# and feedback with the built-in defaults' programs, the hip washout off, the push-off burst
# armed at the swing knee's lock), with its swing ankle held near neutral
# against the shank from its toe-off angle (level_gain 0, offset_swing, swing_match_*), more
# knee flexion and hip amplitude (piece 12). Every key, with its unit, allowed range, and the
# built-in value where it differs. Use with config/pushoff/walker.yaml (Coulomb friction 0.8)
# and config/pushoff/supervisor.yaml (`cpg-walker run --configs pushoff`). u_s sets the speed,
# through cadence at a nearly constant step length; the gait map over (u_e, u_s) is
# data/experiments/gait_map_pushoff. The set before, with the swing foot held level, is
# test/data/pushoff_level_foot_cpg.yaml.
hip:
  tau_rise: 0.12622873941799223           # s, [0.005, 2.0], built-in 0.14935
  tau_adapt: 0.3786862182539767           # s, [0.01, 10.0], built-in 0.44805
  adaptation: 2.5                         # -, [0.0, 10.0], beta, SP and T91
  mutual_inhibition: 1.4                  # -, [0.0, 10.0], w_fe > 1 + tau_r/tau_a (M11)
  left_right_inhibition: 0.1              # -, [0.0, 5.0], w_lr: anti-phase, near-sine
  tonic_weight: 1.0                       # -, [0.01, 10.0], c_hip, SP
  output_gain: 1.3572208934547412         # rad, [0.0, 5.0], built-in 0.8945
  offset: 0.0                             # rad, [-0.6, 0.6], symmetric gait
  rate_to_equilibrium: 0.01516127910292199  # s, [0.0, 0.5], built-in 0.0203612
  rate_to_neuron: 0.0                     # s/rad, [0.0, 5.0], derivative feedback on neurons
  stiffness: 172.2522564343088            # N m/rad, [0.0, 1000.0], built-in 195.83
  reset_strength: 1.0                     # -, [0.0, 1.0], Taga-style phase reset, 1 = full
  reset_phase: 0.2196939268624915         # rad, [-3.141592653589793, 3.141592653589793], built-in 0.242882
  swing_flexion: 0.02693582505340424      # rad, [0.0, 1.0], built-in 0.0
  washout_gain: 0.0                       # s/rad, [0.0, 10.0], built-in 3.0
  washout_reference_rate: 1.0             # -, [0.001, 1.0], a: 1 = previous step, < 1 = running mean
  equilibrium_min: -0.6                   # rad, [-1.5, 1.5], SP
  equilibrium_max: 0.6                    # rad, [-1.5, 1.5], SP
  stiffness_min: 20.0                     # N m/rad, [0.0, 1000.0], SP: ~50 needed to walk
  stiffness_max: 500.0                    # N m/rad, [0.0, 2000.0], SP range x 2
knee:
  tau_rise: 0.005                         # s, [0.002, 2.0], fast: SI switches at once
  tau_adapt: 0.2                          # s, [0.005, 10.0], 10 tau_r
  adaptation: 0.0                         # -, [0.0, 10.0], beta 0: a follower, no overshoot
  mutual_inhibition: 0.5                  # -, [0.0, 10.0], gain 1 / (1 + b - w) = 2
  tonic_weight: 1.0                       # -, [0.0, 10.0], c_knee, SP
  hip_coupling: 0.0                       # -, [-5.0, 5.0], hip -> knee (f->f, e->e), SP 1.0
  output_gain: 1.5                        # rad, [0.0, 5.0], g_knee, SP
  offset: 0.0                             # rad, [-0.5, 1.2], SI: extended = 0
  flexion_drive: 0.7290843972217275       # -, [0.0, 10.0], built-in 0.4809
  extension_drive: 0.4809                 # -, [0.0, 10.0], equilibrium 0 after the gate
  extension_delay: 0.06788699470851062    # s, [0.0, 2.0], built-in 0.1410496
  extension_inter_leg_angle: 0.3934775634664963  # rad, [-1.0, 1.5], built-in 0.3921589
  extension_rate_to_equilibrium: 0.0      # s, [0.0, 0.5], extension damping k g (N m s/rad); 0: SI (speed_envelope.md)
  clearance_gain: 0.0                     # 1/m, [0.0, 100.0], SP: 10; SI walks without
  clearance_reference: 0.03               # m, [0.0, 0.3], SP
  stiffness: 25.353440333104032           # N m/rad, [0.0, 500.0], built-in 21.461
  equilibrium_min: 0.0                    # rad, [-0.5, 1.5], no hyperextension
  equilibrium_max: 1.2                    # rad, [0.0, 2.5], SP
  stiffness_min: 2.0                      # N m/rad, [0.0, 500.0], SP
  stiffness_max: 60.0                     # N m/rad, [0.0, 1000.0], SP range x 2
ankle:
  tau_rise: 0.0425                        # s, [0.002, 2.0], SP: half the hip (DESIGN)
  tau_adapt: 0.51                         # s, [0.005, 10.0], SP: half the hip (DESIGN)
  adaptation: 2.5                         # -, [0.0, 10.0], SP
  mutual_inhibition: 2.0                  # -, [0.0, 10.0], SP
  tonic_weight: 1.0                       # -, [0.0, 10.0], SP
  hip_coupling: 1.0                       # -, [-5.0, 5.0], hip -> ankle (f->f, e->e), SP
  output_gain: 0.0                        # rad, [0.0, 2.0], SP 0.3; 0 reproduces SI
  offset_stance: 0.02797698007613638      # rad, [-0.5, 0.5], built-in 0.0212156
  offset_trailing: -0.13062879141313696   # rad, [-0.5, 0.5], built-in -0.0613977
  offset_swing: 0.11284370333416606       # rad, [-0.5, 0.7], built-in 0.0
  drive_gain_stance: 0.0                  # rad, [-1.0, 1.0], d offset_stance / d u_e; 0: SI (speed_envelope.md)
  drive_gain_trailing: 0.0                # rad, [-1.0, 1.0], d offset_trailing / d u_e; 0: SI
  stiffness_stance: 226.45781360956846    # N m/rad, [0.0, 2000.0], built-in 244.585
  stiffness_trailing: 220.0359374092119   # N m/rad, [0.0, 2000.0], built-in 143.2335
  stiffness_swing: 148.08740626420888     # N m/rad, [0.0, 500.0], built-in 23.3515
  level_gain: 0.0                         # -, [0.0, 1.0], built-in 1.0
  level_angle: 0.15490481194836347        # rad, [-0.5, 0.7], built-in 0.1550566
  clearance_gain: 0.0                     # 1/m, [0.0, 100.0], into the dorsiflexor
  rate_to_equilibrium: 0.0013209734465586217  # s, [0.0, 0.5], built-in 0.0
  rate_to_neuron: 0.05                    # s/rad, [0.0, 5.0], SP (0 effect if gain 0)
  touchdown_match_gain: 1.0               # -, [0.0, 1.0], SI: a_0 = ankle at strike
  touchdown_match_tau: 0.034              # s, [0.001, 1.0], SI smoothstep, 0.1135 s
  swing_match_gain: 0.5863912618227762    # -, [0.0, 1.0], built-in 0.0
  swing_match_tau: 0.08971562832817226    # s, [0.001, 1.0], built-in 0.1
  push_off_offset: -0.07305751089334052   # rad, [-1.0, 0.0], built-in 0.0
  push_off_stiffness: 11.464753841177332  # N m/rad, [0.0, 1000.0], built-in 0.0
  push_off_height: 0.13601672460340544    # m, [0.0, 0.3], built-in 0.02
  push_off_knee_angle: 0.006387911069883989  # rad, [0.0, 0.5], built-in 0.01
  heel_off_push_offset: 0.0               # rad, [-1.0, 0.0], burst from the stance heel lift off; 0 = off (reference.py)
  heel_off_push_stiffness: 0.0            # N m/rad, [0.0, 1000.0], added to the stance ankle at full burst
  heel_off_push_rise_tau: 0.0             # s, [0.0, 1.0], first-order onset of that burst; 0 = a step
  heel_off_height: 0.0                    # m, [0.0, 0.1], stance heel off its contact and at least this high
  dorsiflexion_stiffness: 0.0             # N m/rad^2, [0.0, 5000.0], SP: 1000
  dorsiflexion_rate_stiffness: 0.0        # N m s/rad^2, [0.0, 500.0], SP: 50
  equilibrium_min: -0.3                   # rad, [-1.0, 1.0], SP, SI clip
  equilibrium_max: 0.7                    # rad, [-1.0, 1.2], SP, SI clip
  stiffness_min: 5.0                      # N m/rad, [0.0, 500.0], SP
  stiffness_max: 800.0                    # N m/rad, [0.0, 2000.0], SP
stiffness_units:
  time_constant: 0.05                     # s, [0.002, 5.0], tau_s, SP
  coactivation_hip: 0.0                   # -, [0.0, 10.0], sigma_hip
  coactivation_knee: 0.0                  # -, [0.0, 10.0], sigma_knee
  coactivation_ankle: 0.0                 # -, [0.0, 10.0], sigma_ankle
  modulation_hip: 0.2                     # -, [0.0, 5.0], rho, SP
  modulation_knee: 0.2                    # -, [0.0, 5.0], rho, SP
  modulation_ankle: 0.2                   # -, [0.0, 5.0], rho, SP
  hip_left_right: 0.5                     # -, [0.0, 0.95], SP; < 1 keeps the units stable
  hip_to_knee: 1.0                        # -, [0.0, 5.0], ipsilateral, SP
  hip_to_ankle: 1.0                       # -, [0.0, 5.0], ipsilateral, SP
drive:
  u_e_nominal: 0.475                      # -, [0.01, 5.0], built-in 0.5
  u_e_min: 0.2                            # -, [0.01, 5.0], supervisor saturation, SP
  u_e_max: 1.0                            # -, [0.01, 5.0], supervisor saturation, SP
  u_s_nominal: 1.0                        # -, [0.05, 10.0], SP
  u_s_min: 0.5                            # -, [0.05, 10.0], supervisor saturation, SP
  u_s_max: 2.5                            # -, [0.05, 10.0], supervisor saturation, SP
  rhythm_exponent: 0.5                    # -, [0.0, 2.0], tau ~ u_s^-p: tracks sqrt(k)
  stiffness_exponent: 1.0                 # -, [0.0, 2.0], k ~ u_s^q, SP
timing:
  control_period: 0.002                   # s, [0.0001, 0.05], DESIGN: 2 ms
  max_step: 0.02                          # s, [0.0001, 0.2], longer steps are clamped
