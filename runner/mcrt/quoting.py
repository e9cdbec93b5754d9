"""How the runner quotes what it was given (a URI, a config value, a renderer's message): a short
prefix and the full length, so a 200 MB data URI cannot turn one error into a 200 MB line."""

import json

QUOTE_LIMIT = 80   # characters of an input shown in a message


def short(text: str, limit: int = QUOTE_LIMIT) -> str:
    """`text` if short, else its first `limit` characters, an ellipsis and its length."""
    if len(text) <= limit:
        return text
    return f"{text[:limit]}... ({len(text)} characters)"


def quote(value: object) -> str:
    """A value as it appears in a message: strings in quotes, everything else as JSON, short."""
    if isinstance(value, str):
        return short(repr(value))
    try:
        return short(json.dumps(value))
    except (TypeError, ValueError, RecursionError):
        return short(repr(value))
