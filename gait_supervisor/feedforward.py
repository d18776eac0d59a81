"""Feed-forward map from desired (speed, step frequency) to the nominal drive (u_e, u_s)."""

import numpy as np
from scipy.interpolate import LinearNDInterpolator, NearestNDInterpolator
from scipy.interpolate import RegularGridInterpolator
from scipy.spatial import QhullError

from gait_supervisor.errors import ConfigError


class FeedForwardMap:
    """Interpolates a FeedForwardTable.

    Bilinear tables are evaluated on the grid with the query clamped to the grid's range;
    scattered tables use linear interpolation on the measured cells (a Delaunay
    triangulation) and the nearest measured cell outside their convex hull.
    """

    def __init__(self, table):
        """Build the interpolants of a validated FeedForwardTable."""
        self._speed_range = (table.speeds[0], table.speeds[-1])
        self._frequency_range = (table.step_frequencies[0], table.step_frequencies[-1])
        axes = (np.asarray(table.speeds, float), np.asarray(table.step_frequencies, float))
        self._channels = [self._interpolant(table.interpolation, axes, grid)
                          for grid in (table.u_e, table.u_s)]

    @staticmethod
    def _interpolant(kind, axes, grid):
        values = np.asarray(grid, dtype=float)
        if kind == 'bilinear':
            linear = RegularGridInterpolator(axes, values, method='linear')
            return lambda point: float(linear(point)[0])
        speed, frequency = np.meshgrid(axes[0], axes[1], indexing='ij')
        measured = np.isfinite(values)
        points = np.column_stack([speed[measured], frequency[measured]])
        try:
            linear = LinearNDInterpolator(points, values[measured])
        except QhullError as error:
            raise ConfigError('feed_forward: the measured cells lie on a line; '
                              f'cannot interpolate ({error})') from error
        nearest = NearestNDInterpolator(points, values[measured])

        def evaluate(point):
            value = float(linear(point)[0])
            return value if np.isfinite(value) else float(nearest(point)[0])
        return evaluate

    def __call__(self, speed, step_frequency):
        """Nominal drive for a desired gait.

        Args:
            speed: Desired speed, m/s.
            step_frequency: Desired step frequency, Hz.

        Returns:
            (u_e, u_s), dimensionless.
        """
        point = np.array([[np.clip(speed, *self._speed_range),
                           np.clip(step_frequency, *self._frequency_range)]])
        return tuple(channel(point) for channel in self._channels)
