"""Safe YAML reading that keeps line numbers and refuses YAML's surprises.

Documents are composed into nodes (never constructed), so no tag can run
code. Anchors, aliases and merge keys are refused outright (an alias bomb
cannot expand), as are explicit tags and duplicate keys.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Union

import yaml

from ..errors import SpecError
from ..files import read_input

MAX_BYTES = 1 << 20
MAX_DEPTH = 32      # a robot file needs 4

_PLAIN_TAGS = {
    "tag:yaml.org,2002:str": "str",
    "tag:yaml.org,2002:int": "int",
    "tag:yaml.org,2002:float": "float",
    "tag:yaml.org,2002:bool": "bool",
    "tag:yaml.org,2002:null": "null",
}


@dataclass(frozen=True)
class Scalar:
    text: str
    kind: str  # str | int | float | bool | null
    line: int


@dataclass(frozen=True)
class Mapping:
    items: dict
    key_lines: dict
    line: int


@dataclass(frozen=True)
class Sequence:
    items: list
    line: int


Node = Union[Scalar, Mapping, Sequence]


def _line(node: yaml.Node) -> int:
    return node.start_mark.line + 1


class _Reader:
    def __init__(self, path: str):
        self.path = path
        self.seen: set[int] = set()

    def fail(self, message: str, line: int | None) -> SpecError:
        return SpecError(message, file=self.path, line=line)

    def convert(self, node: yaml.Node) -> Node:
        if id(node) in self.seen:
            raise self.fail("anchors and aliases are not supported", _line(node))
        self.seen.add(id(node))
        if isinstance(node, yaml.ScalarNode):
            kind = _PLAIN_TAGS.get(node.tag)
            if kind is None:
                raise self.fail(f"YAML tag {node.tag!r} is not allowed", _line(node))
            return Scalar(node.value, kind, _line(node))
        if isinstance(node, yaml.SequenceNode):
            if node.tag != "tag:yaml.org,2002:seq":
                raise self.fail(f"YAML tag {node.tag!r} is not allowed", _line(node))
            return Sequence([self.convert(item) for item in node.value], _line(node))
        if isinstance(node, yaml.MappingNode):
            if node.tag != "tag:yaml.org,2002:map":
                raise self.fail(f"YAML tag {node.tag!r} is not allowed", _line(node))
            items, key_lines = {}, {}
            for key_node, value_node in node.value:
                if not isinstance(key_node, yaml.ScalarNode) or key_node.tag == "tag:yaml.org,2002:merge":
                    raise self.fail("keys must be plain names (merge keys are not supported)",
                                    _line(key_node))
                key = key_node.value
                if key in items:
                    raise self.fail(f"duplicate key '{key}' (first on line {key_lines[key]})",
                                    _line(key_node))
                key_lines[key] = _line(key_node)
                items[key] = self.convert(value_node)
            return Mapping(items, key_lines, _line(node))
        raise self.fail("unsupported YAML node", _line(node))


def read(path: str, data: bytes | None = None) -> tuple[Node, bytes]:
    """The document in `path` (or `data`, named `path`) as located nodes, and its bytes."""
    if data is None:
        data = read_input(path, MAX_BYTES)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SpecError(f"file is not UTF-8 (byte {exc.start})", file=path) from None
    try:
        depth = 0
        for event in yaml.parse(text, Loader=yaml.SafeLoader):
            # Refused before composing, so an alias bomb is never built.
            if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None):
                raise SpecError("anchors and aliases are not supported", file=path,
                                line=event.start_mark.line + 1)
            # Bounded before composing, which recurses once per level.
            if isinstance(event, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
                depth += 1
                if depth > MAX_DEPTH:
                    raise SpecError(f"lists and mappings nested deeper than {MAX_DEPTH} levels",
                                    file=path, line=event.start_mark.line + 1)
            elif isinstance(event, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
                depth -= 1
        documents = list(yaml.compose_all(text, Loader=yaml.SafeLoader))
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else None
        raise SpecError(f"invalid YAML: {exc.problem or exc.context}", file=path,
                        line=line) from None
    except yaml.YAMLError as exc:
        raise SpecError(f"invalid YAML: {exc}", file=path) from None
    if len(documents) != 1 or documents[0] is None:
        raise SpecError("file must hold exactly one YAML document", file=path)
    return _Reader(path).convert(documents[0]), data
