# Nearest reachable analogue of the paper's method-1 transition (section 3.2).
# Paper: 0.56 -> 1.0 m/s, 1.06 -> 1.12 Hz: step frequency carries 9.5% of ln(V1/V0).
# Here the same share over the largest speed ratio from 0.56 m/s whose four
# targets lie in the reachable region of config/supervisor.yaml
# (`python -m cpg_walker.experiments configure`).
name: transition_analogue_method1
description: 0.560 m/s at 1.232 Hz, at 20 s to 0.663 m/s at 1.252 Hz (paper method 1, scaled)
end_time: 40.0        # s, sim time
timeline:
  - {time: 0.0, speed: 0.5600, step_frequency: 1.2321}   # s, m/s, Hz
  - {time: 20.0, speed: 0.6632, step_frequency: 1.2520}
