"""Pinhole-camera optics: where ``d_opt`` and ``fov`` come from.

The paper says ``d_opt`` "takes into account the optical configuration of the
camera and the size of the target" (Section IV.A). For a pinhole camera of focal
length ``f`` and sensor height ``h_s``, a target of height ``H`` at distance
``d`` images to ``f H / d``; filling a fraction ``q`` of the sensor needs
``d = f H / (q h_s)``. The full horizontal field of view of a sensor of width
``w_s`` is ``2 atan(w_s / 2f)``.
"""

from __future__ import annotations

import math

from ._validate import positive
from .errors import ParameterError

__all__ = ["field_of_view", "focal_length_px", "image_fraction", "optimal_distance"]


def optimal_distance(
    *, focal_length: float, sensor_height: float, target_height: float, fill: float
) -> float:
    """Distance at which a target fills ``fill`` of the image height.

    Parameters
    ----------
    focal_length : float
        Lens focal length (same unit as ``sensor_height``, e.g. mm), > 0.
        In pixels if ``sensor_height`` is the image height in pixels.
    sensor_height : float
        Sensor (or image) height, > 0.
    target_height : float
        Height of the target in the scene (metres), > 0.
    fill : float
        Desired fraction of the image height the target should occupy, in (0, 1].

    Returns
    -------
    float
        ``focal_length * target_height / (fill * sensor_height)``, in the unit of
        ``target_height``.

    Examples
    --------
    A person 1.7 m tall filling 80% of a 1/3" sensor (3.6 mm high) behind a 4 mm lens:

    >>> round(optimal_distance(focal_length=4.0, sensor_height=3.6, target_height=1.7, fill=0.8), 4)
    2.3611
    """
    positive("optimal_distance", "focal_length", focal_length)
    positive("optimal_distance", "sensor_height", sensor_height)
    positive("optimal_distance", "target_height", target_height)
    positive("optimal_distance", "fill", fill)
    if fill > 1:
        raise ParameterError(f"optimal_distance.fill must be in (0, 1], got {fill!r}")
    return focal_length * target_height / (fill * sensor_height)


def image_fraction(
    distance: float, *, focal_length: float, sensor_height: float, target_height: float
) -> float:
    """Fraction of the image height a target fills at ``distance`` (inverse of the above).

    Examples
    --------
    >>> round(image_fraction(2.3611111, focal_length=4.0, sensor_height=3.6, target_height=1.7), 4)
    0.8
    """
    positive("image_fraction", "distance", distance)
    positive("image_fraction", "focal_length", focal_length)
    positive("image_fraction", "sensor_height", sensor_height)
    positive("image_fraction", "target_height", target_height)
    return focal_length * target_height / (distance * sensor_height)


def field_of_view(*, focal_length: float, sensor_width: float) -> float:
    """Full angular field of view ``2 atan(sensor_width / (2 focal_length))``, radians.

    Examples
    --------
    A 4.8 mm wide sensor behind a 4 mm lens sees about 62 degrees:

    >>> round(math.degrees(field_of_view(focal_length=4.0, sensor_width=4.8)), 2)
    61.93
    """
    positive("field_of_view", "focal_length", focal_length)
    positive("field_of_view", "sensor_width", sensor_width)
    return 2.0 * math.atan(sensor_width / (2.0 * focal_length))


def focal_length_px(*, fov: float, image_width_px: float) -> float:
    """Focal length in pixels of an image ``image_width_px`` wide with field of view ``fov``.

    Examples
    --------
    >>> round(focal_length_px(fov=math.pi / 2, image_width_px=640), 6)
    320.0
    """
    positive("focal_length_px", "fov", fov)
    positive("focal_length_px", "image_width_px", image_width_px)
    if fov >= math.pi:
        raise ParameterError(f"focal_length_px.fov must be < pi for a pinhole camera, got {fov!r}")
    return image_width_px / (2.0 * math.tan(fov / 2.0))
