"""Commands beside generate: `diff` (diff), `draw` (draw) and the orphan check
of `check` (orphans). Imports pipeline and below; only cli imports them."""
