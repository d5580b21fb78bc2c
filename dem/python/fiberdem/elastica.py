"""Closed-form references (docs/verification.md)."""
from __future__ import annotations

from . import _fiberdem


def cantilever(alpha: float) -> dict:
    """Large-deflection cantilever with a vertical tip load F (inextensible
    Euler-Bernoulli elastica, shooting method), alpha = F L^2 / (E I): tip
    deflection / L, shortening / L, tip angle (rad), root curvature."""
    return _fiberdem._elastica_cantilever(float(alpha))
