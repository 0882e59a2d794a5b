"""Where a character of a YAML string value was written in its file, so that an error inside a
string (a script's syntax error) is reported at its own line and column, not the string's.

Exact for plain and quoted scalars on one line (quotes, `''` and backslash escapes counted) and
for literal blocks (`|`); for folded blocks (`>`) and flow scalars over several lines, whose
line breaks YAML folds into spaces, the value is matched against the text as written, which
finds the character unless folding dropped or joined the characters around it.
"""

from __future__ import annotations

from pegbt.core.yamlnodes import Node

Places = list[tuple[str, int]]  # each character the text stands for, with its index in the text

_ESCAPES = {
    "0": "\0",
    "a": "\a",
    "b": "\b",
    "t": "\t",
    "\t": "\t",
    "n": "\n",
    "v": "\v",
    "f": "\f",
    "r": "\r",
    "e": "\x1b",
    " ": " ",
    '"': '"',
    "/": "/",
    "\\": "\\",
    "N": "\x85",
    "_": "\xa0",
    "L": "\u2028",
    "P": "\u2029",
}
_HEX_DIGITS = {"x": 2, "u": 4, "U": 8}


def position(node: Node, offset: int) -> tuple[int, int]:
    """The 1-based line and column of character `offset` of `node`'s string value in its file;
    `offset` == len(value) is the place just after the last character (a closing quote). A
    value without its text as written (a pasted `${param}`, a command-line value) gives the
    value's own position."""
    if node.source is None or not isinstance(node.value, str):
        return node.line, node.col
    places = _places(node.source)
    mapped = _align(node.value, places)
    if offset < len(mapped):
        index = mapped[offset]
    elif mapped:
        index = mapped[-1] + 1
    else:
        index = places[0][1] if places else 0
    line = node.line + node.source.count("\n", 0, index)
    line_start = node.source.rfind("\n", 0, index)
    return line, (node.col + index if line_start < 0 else index - line_start)


def _places(source: str) -> Places:
    head = source[:1]
    if head in ("|", ">"):
        return _block(source)
    if head == "'":
        return _single_quoted(source)
    if head == '"':
        return _double_quoted(source)
    return _flow(source, 0, len(source))


def _flow(source: str, start: int, end: int) -> Places:
    """Plain text; a line break stands for itself (folded later) and the indentation of the
    line after it for nothing."""
    places: Places = []
    index = start
    while index < end:
        char = source[index]
        places.append((char, index))
        index += 1
        if char == "\n":
            while index < end and source[index] in " \t":
                index += 1
    return places


def _single_quoted(source: str) -> Places:
    places: Places = []
    for char, index in _flow(source, 1, len(source) - 1):
        if char == "'" and places and places[-1] == ("'", index - 1):
            continue  # the second quote of `''`, which stands for one
        places.append((char, index))
    return places


def _double_quoted(source: str) -> Places:
    places: Places = []
    index, end = 1, len(source) - 1
    while index < end:
        char = source[index]
        if char != "\\":
            places.append((char, index))
            index += 1
            if char == "\n":
                while index < end and source[index] in " \t":
                    index += 1
            continue
        code = source[index + 1 : index + 2]
        if code == "\n":  # an escaped line break stands for nothing, nor does the indentation after it
            index += 2
            while index < end and source[index] in " \t":
                index += 1
        elif code in _HEX_DIGITS:
            digits = source[index + 2 : index + 2 + _HEX_DIGITS[code]]
            places.append((chr(int(digits, 16)) if _is_hex(digits) else "\\", index))
            index += 2 + len(digits)
        else:
            places.append((_ESCAPES.get(code, code), index))
            index += 2
    return places


def _is_hex(digits: str) -> bool:
    return bool(digits) and all(c in "0123456789abcdefABCDEF" for c in digits)


def _block(source: str) -> Places:
    """A `|` or `>` block: the lines after the header, less the block's indentation (that of its
    first non-empty line), each ending in a line break."""
    lines = source.split("\n")
    offsets = [0]
    for line in lines:
        offsets.append(offsets[-1] + len(line) + 1)
    content = [line for line in lines[1:] if line.strip()]
    indent = len(content[0]) - len(content[0].lstrip(" ")) if content else 0
    places: Places = []
    for number, line in enumerate(lines[1:], start=1):
        skip = min(indent, len(line) - len(line.lstrip(" ")))
        places.extend((char, offsets[number] + column) for column, char in enumerate(line) if column >= skip)
        places.append(("\n", offsets[number] + len(line)))
    return places


def _align(value: str, places: Places) -> list[int]:
    """The index in the text of each character of `value`, matching them in order: a line break
    of the text may stand for a space of the value (folding), and text the value does not show
    (trailing blanks, a dropped line break) is passed over."""
    mapped: list[int] = []
    cursor = 0
    for char in value:
        while cursor < len(places) and places[cursor][0] != char and not (char == " " and places[cursor][0] == "\n"):
            cursor += 1
        if cursor == len(places):
            break
        mapped.append(places[cursor][1])
        cursor += 1
    return mapped
