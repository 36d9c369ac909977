"""The emitted functions, language-neutral: what they are, their arguments,
shapes and entries (routine, catalog), the cheapest of several equivalent
forms (forms), and CSE with op counts (optimize). Imports derive and below."""
