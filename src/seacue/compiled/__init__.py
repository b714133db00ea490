"""Core: formulas written once, compiled to C.

- :mod:`seacue.compiled.ops`: the ``ops`` backends (:data:`MATH_OPS` for plain Python floats,
  :data:`CASADI_OPS` for CasADi graphs) that a formula is written against;
- :mod:`seacue.compiled.cache`: C generation from CasADi Functions, the system compiler and a
  per-user cache of the shared libraries (named by the code's hash, or by a key of the
  model's structure so that a cached model loads without building its graph).
"""
