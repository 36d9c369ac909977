"""The one Jinja2 environment; templates live in the top-level `templates/`."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import jinja2


def _loader() -> jinja2.BaseLoader:
    try:
        # Installed: pyproject maps templates/ to generator/templates.
        return jinja2.PackageLoader("generator", "templates")
    except ValueError:
        # A source checkout: templates/ beside generator/.
        return jinja2.FileSystemLoader(str(Path(__file__).resolve().parents[2] / "templates"))


@lru_cache(maxsize=1)
def environment() -> jinja2.Environment:
    return jinja2.Environment(
        loader=_loader(),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
    )


def render(name: str, **context) -> str:
    return environment().get_template(name).render(**context)
