"""Prediction: B-spline joint profiles, the transcription to an NLP, objectives and
constraints as composable objects, the two-stage solve (FORMULATION sec. 6)."""

# The term catalogue first: terms.py registers predyn.predict.strength_terms at its end, and
# strength_terms subclasses terms.Term, so importing strength_terms before terms would meet
# a half-initialised module. Loading the catalogue with the package fixes the order.
from predyn.predict import terms as _terms  # noqa: E402,F401
