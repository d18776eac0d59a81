"""Gait supervisor: step measurement, the neural signal controller and scenario playback."""
