"""Cost-weight identification (inverse optimal control; issue 17 sec. 3).

Given a task, a list of candidate cost terms and measured trials, find the weights of the
terms that make the predicted motion match the trials.

Method: bilevel inverse optimal control with a derivative-free outer loop (Mombaur,
Truong & Laumond 2010, "From human to humanoid locomotion - an inverse optimal control
approach", Autonomous Robots 28:369-383). The inner level is the prediction itself (the
task's NLP, solved by IPOPT with the weights as NLP parameters, so one build serves every
evaluation, each warm started from the previous solution); the outer level minimises the
loss over the n - 1 free log-ratios theta_i = log(w_i / w_0) of the n weights (normalised
to sum 1, so scale-free and positive) with scipy's Nelder-Mead under fixed options
(deterministic: fixed initial simplex, tolerances and evaluation budget).

Loss: the RMS (deg) of the joint-angle trajectories against the training trial(s), pooled
over trials, determinants and the points of a normalised grid: 0..100 % of the motion's
duration (time normalisation; a walking prediction's stride against a measured mean gait
cycle), and for a lift 0..100 % of the box's rise, as predyn.validate.lifting normalises
it. Test trials never enter the loss: they are evaluated at the default and the
identified weights only (fit.parquet).

Modules (one job each): weights (parametrisation and the weights table), metrics (loss
and fit measures), bilevel (the outer loop), small (the small engine's predictor),
wholebody (the whole-body engine's predictor), references (training and test data),
spec (the config entries), stage (one identification end to end).
"""
