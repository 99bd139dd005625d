"""predyn: predictive-dynamics human motion simulation.

Packages (arrows point down): model -> dynamics -> predict -> tasks; strength, fatigue,
mocap and validate are numerics of their own stage; io is used by workflow scripts.
"""

import os

__version__ = "0.1.0"

# IPOPT's linear solves (MUMPS over casadi's bundled OpenBLAS, loaded with the first
# solver) round differently with 1 or 2 BLAS threads, and a whole-body step's iterations
# then end in different local optima (measured on the walking step: 58 + 106 iterations,
# J 0.1190 with 2 threads; 145 + 64, J 0.1278 with 1). Snakemake runs every job with one
# thread (it sets OPENBLAS_NUM_THREADS to the rule's threads); every other caller (tests,
# benchmarks, notebooks) is held to the same, so one config gives one answer everywhere.
# casadi reads the variable when it loads the IPOPT plugin, after this import.
os.environ["OPENBLAS_NUM_THREADS"] = "1"
