"""Sparse symmetric linear algebra of the time loop, compiled (private: no track physics here).

The track's matrices are symmetric, positive definite and sparse with a short envelope; scipy
has no solver for them that numba can call, so the factors, solves and products are written
here and take only arrays.

Modules, in the order the time loop uses them:

``skyline``    envelope (skyline) storage: Cholesky factor, solve, the column pairs
``twisted``    a matrix factored from both ends, its two halves substituted side by side
``band``       the twisted solve's substitutions on dense rows (half-bandwidth 5 at most)
``symmetric``  the product of two symmetric matrices of one pattern with two vectors
"""
