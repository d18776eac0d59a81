"""Pure analysis of walker bags: steps, gait-cycle curves, human comparison, figures."""
