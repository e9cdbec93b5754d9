"""A nesting-depth limit checked before a JSON text is parsed: Python's parser recurses once per
level and a few thousand levels end in a RecursionError traceback. A study config or a glTF
needs a handful of levels; the limit leaves room for any honest file."""

import re

MAX_JSON_DEPTH = 64
_STRING = re.compile(r'"(?:[^"\\]|\\.)*"', re.DOTALL)
_BRACKET = re.compile(r"[\[\]{}]")


def nesting_depth_error(text: str, limit: int = MAX_JSON_DEPTH) -> str | None:
    """None if no array/object in `text` nests deeper than `limit`, else what is wrong. Brackets
    inside strings do not count; an unbalanced text is left for the parser to report."""
    depth = 0
    for match in _BRACKET.finditer(_STRING.sub("", text)):
        depth += 1 if match.group() in "[{" else -1
        if depth > limit:
            return f"nested deeper than {limit} arrays/objects"
    return None
