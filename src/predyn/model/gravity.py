"""Gravitational acceleration: the one place its values are written.

A model carries its own gravity vector (its file's `gravity`, read by
predyn.model.skeleton; `Skeleton.gravity_magnitude`, `evaluation.Body.gravity`): code that
has a model or a body reads it from there. These constants are for what has no model at hand
(body weights of measured data, the generated whole-body model file, defaults).

G: 9.8062 m/s^2, the value the book's tasks and every model of config/models use (so
   measured body weights m G are in the same units as the predictions').
STANDARD_GRAVITY: 9.80665 m/s^2 (standard gravity, CGPM 1901), the gravity of a model file
   that states none.
"""

G = 9.8062
GRAVITY = (0.0, -G, 0.0)
STANDARD_GRAVITY = 9.80665

__all__ = ["G", "GRAVITY", "STANDARD_GRAVITY"]
