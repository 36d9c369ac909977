"""Expression algebra for kinematic entries: memoised tree walks (exprtools),
polynomials as dictionaries with budgets (poly), and the trig shorthands and
identities c^2 + s^2 = 1 and angle sums (trig). Knows nothing of robots.
Imports only errors, files and spec."""
