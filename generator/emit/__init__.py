"""Code out of optimised routines: the printers, one backend per language (c,
cpp, python), the CasADi file, the report and its LaTeX, the IK solver's
statements (ik_code), and the Jinja2 environment (env). Imports routines and
below."""
