"""Ceres fits of `fiberdem calibrate` on arrays (docs/calibration.md).

Each returns the dict the command line writes as result.json."""
from __future__ import annotations

import json
from typing import Sequence

from . import _fiberdem


def _floats(x, name: str) -> list[float]:
    try:
        return [float(v) for v in (x.tolist() if hasattr(x, "tolist") else x)]
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a sequence of numbers") from None


def kappa(overlap: Sequence[float], force: Sequence[float], *, radius: float, youngs: float,
          poisson: float = 0.3, angle: float = 90.0, force_std: Sequence[float] | None = None,
          contact_length: float | None = None, fit_modulus: bool = False, loss: str = "none",
          alpha: float = 0.974) -> dict:
    """Fit kappa of Eqs. 18-22 to one crossed-cylinder force-overlap curve (angle in
    degrees between the axes; Eq. 19 at 90, Eq. 21 otherwise). SI units."""
    std = None if force_std is None else _floats(force_std, "force_std")
    text = _fiberdem._calibrate_kappa(_floats(overlap, "overlap"), _floats(force, "force"),
                                      float(radius), float(youngs), float(poisson), float(angle),
                                      std, contact_length, bool(fit_modulus), str(loss), float(alpha))
    return json.loads(text)


def damping(impact_speed: Sequence[float], restitution: Sequence[float], *,
            restitution_std: Sequence[float] | None = None, radius: float = 1.2e-3,
            length: float = 60e-3, density: float = 1157.5, nodes: int = 11,
            youngs: float = 6.35e6, poisson: float = 0.3, dt: float = 6e-6) -> dict:
    """Fit beta_c (Eq. 27) to restitution against impact speed of end-on fiber impacts."""
    std = None if restitution_std is None else _floats(restitution_std, "restitution_std")
    text = _fiberdem._calibrate_damping(_floats(impact_speed, "impact_speed"),
                                        _floats(restitution, "restitution"), std, float(radius),
                                        float(length), float(density), int(nodes), float(youngs),
                                        float(poisson), float(dt))
    return json.loads(text)
