"""Prediction: B-spline joint profiles, the transcription to an NLP, objectives and
constraints as composable objects, the two-stage solve (FORMULATION sec. 6)."""
