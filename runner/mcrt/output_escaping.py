"""Text from configs and results (a `why`, a claim, a scene stem, a failure message) made inert
for the programs that open mcrt's outputs: spreadsheets (csv), markdown renderers (tables, and
the raw HTML markdown lets through). One module, so every output escapes the same way."""

import html
import math
import re
from typing import TypeVar

T = TypeVar("T")

# OWASP, "CSV Injection": a cell starting with one of these is a formula to Excel, LibreOffice
# and Google Sheets (=HYPERLINK(...), +cmd|..., @SUM(...)); tab and carriage return as well,
# because some programs drop them and read the rest.
_FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")
_LINE_BREAK = re.compile(r"\r\n|\r|\n")


def _is_number(text: str) -> bool:
    """Whether a spreadsheet reads `text` as a plain number (-0.5, +1e3): left as it is."""
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


def csv_cell(value: T) -> T | str:
    """A csv cell that no spreadsheet evaluates: text starting with a formula character gets
    OWASP's leading single quote (shown as text, the quote hidden); numbers, and text that is
    a plain number, stay as they are. The csv module quotes the rest (commas, quotes, newlines)."""
    if isinstance(value, str) and value.startswith(_FORMULA_STARTS) and not _is_number(value):
        return "'" + value
    return value


def markdown_text(text: str) -> str:
    """Running markdown text with no raw HTML: <, > and & escaped, so `<img onerror=...>` is
    shown, not run, by a renderer that passes HTML through (GitHub strips some, not all)."""
    return html.escape(text, quote=False)


def markdown_cell(text: str) -> str:
    """A markdown table cell: HTML escaped, `|` escaped and line breaks turned into spaces,
    so a value can neither add a column nor end its row."""
    return _LINE_BREAK.sub(" ", markdown_text(text)).replace("|", "\\|")
