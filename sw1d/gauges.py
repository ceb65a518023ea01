"""Diagnostics of a depth profile: depth at gauge stations, front position, deposit.

* Gauge depth: h at station x [m], linear interpolation between cell centres (the
  station's bed-normal thickness, as an ultrasonic gauge would see it).
* Front position: the **downstream face** of the downstream-most cell whose depth
  exceeds ``threshold`` [m]; NaN when no cell does. A cell is an average over its width,
  so the front is known to +- dx; the threshold must be stated with any comparison
  (model guide, 'Sources' 5: 0.1 mm vs 1 mm moves a mud front by a few percent).
* Deposit: the final profile, with its length (span of cells above the threshold),
  maximum thickness and volume per unit width.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def depth_at_stations(centres: np.ndarray, depth: np.ndarray, stations: np.ndarray) -> np.ndarray:
    """Depth [m] at each station, linearly interpolated between cell centres."""
    return np.interp(stations, centres, depth)


def front_position(faces: np.ndarray, depth: np.ndarray, threshold: float) -> float:
    """Downstream face [m] of the downstream-most cell with depth > threshold (NaN if none)."""
    wet = np.flatnonzero(depth > threshold)
    if wet.size == 0:
        return float("nan")
    return float(faces[wet[-1] + 1])


def rear_position(faces: np.ndarray, depth: np.ndarray, threshold: float) -> float:
    """Upstream face [m] of the upstream-most cell with depth > threshold (NaN if none)."""
    wet = np.flatnonzero(depth > threshold)
    if wet.size == 0:
        return float("nan")
    return float(faces[wet[0]])


@dataclass(frozen=True)
class Deposit:
    """Summary of a final (or any) profile: rear and front [m], max thickness [m], volume [m^2]."""

    rear: float
    front: float
    max_thickness: float
    volume: float

    @property
    def length(self) -> float:
        return self.front - self.rear


def deposit_summary(faces: np.ndarray, depth: np.ndarray, threshold: float) -> Deposit:
    """:class:`Deposit` of a profile, with the front/rear definitions above."""
    dx = faces[1] - faces[0]
    return Deposit(
        rear=rear_position(faces, depth, threshold),
        front=front_position(faces, depth, threshold),
        max_thickness=float(np.max(depth)) if depth.size else 0.0,
        volume=float(np.sum(depth) * dx),
    )
