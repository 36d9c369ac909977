"""The one Jinja2 environment; templates live in the top-level `templates/`."""

from __future__ import annotations

from functools import lru_cache
from importlib import resources
from pathlib import Path

import jinja2


def _template_root() -> Path:
    try:
        installed = Path(str(resources.files("generator.templates")))
        if (installed / "c").is_dir():
            return installed
    except ModuleNotFoundError:
        pass
    # Running from a source checkout: templates/ beside generator/.
    return Path(__file__).resolve().parents[2] / "templates"


@lru_cache(maxsize=1)
def environment() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(_template_root())),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
    )


def render(name: str, **context) -> str:
    return environment().get_template(name).render(**context)
