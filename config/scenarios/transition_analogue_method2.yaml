# Nearest reachable analogue of the paper's method-2 transition (section 3.2).
# Paper: 0.56 -> 1.0 m/s, 1.06 -> 1.2 Hz: step frequency carries 21.4% of ln(V1/V0).
# Here the same share over the largest speed ratio from 0.56 m/s whose four
# targets lie in the reachable region of config/supervisor.yaml
# (`python -m cpg_walker.experiments configure`).
name: transition_analogue_method2
description: 0.560 m/s at 1.232 Hz, at 20 s to 0.663 m/s at 1.277 Hz (paper method 2, scaled)
end_time: 40.0        # s, sim time
timeline:
  - {time: 0.0, speed: 0.5600, step_frequency: 1.2321}   # s, m/s, Hz
  - {time: 20.0, speed: 0.6632, step_frequency: 1.2775}
