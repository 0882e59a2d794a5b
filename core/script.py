"""BehaviorTree.CPP 4's blackboard script language (docs/guide/tree-files.md, "Scripts"): a hand-written lexer and
recursive-descent parser producing an AST, and an interpreter over it. Nothing here calls
Python's `eval`, `exec` or `ast`: a tree file never runs Python code.

Quantities carry their unit inside the code (`travel += 0.5 mm`, `force > 10 N`) and become SI
numbers when the code is parsed, so values compare in SI with what leaves write. Syntax errors
carry the offset of the offending character in the code; run-time errors (a type mismatch, a
division by zero, a key that is not on the blackboard) are ScriptRuntimeError, which leaves turn
into FAILURE with the message as reason.
"""

from __future__ import annotations

import math
import numbers
import operator
import re
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from pegbt.core.units import UnitError, parse_unit

# Bounds that keep a hostile or runaway script cheap (docs/guide/tree-files.md, "Validation"): the parser and the
# interpreter recurse, and a string or an integer doubled on every tick would grow without end.
MAX_NESTING = 32  # parentheses, unary operators and conditionals inside one another
MAX_DEPTH = 100  # levels of the expression tree (`1 + 1 + ... + 1` is as deep as it is long)
MAX_STRING = 10_000  # characters of a string a script makes
_EXACT_INT = 2**53  # beyond it integers become floats, as every number is a double in BT.CPP
_EQUAL_REL, _EQUAL_ABS = 1e-9, 1e-12  # `==` on numbers forgives rounding (0.1 + 0.2 == 0.3)


class ScriptError(Exception):
    """An error at character `offset` of the code."""

    def __init__(self, message: str, offset: int) -> None:
        super().__init__(message)
        self.message = message
        self.offset = offset


class ScriptSyntaxError(ScriptError):
    """The code does not parse (or is not what the leaf takes); found at load time."""


class ScriptRuntimeError(ScriptError):
    """The code parsed but cannot run on this blackboard: a type error, a division by zero, a
    missing key. The message names the sub-expression."""


# -- the AST ---------------------------------------------------------------------------------
# Every node records its span in the code (start, end) for messages.


@dataclass(frozen=True, slots=True)
class Literal:
    value: Any  # int, float (SI), str or bool
    start: int
    end: int


@dataclass(frozen=True, slots=True)
class Name:
    key: str  # a blackboard key, before the leaf's remapping
    start: int
    end: int


@dataclass(frozen=True, slots=True)
class Unary:
    op: str  # "-" or "!"
    operand: Expr
    start: int
    end: int


@dataclass(frozen=True, slots=True)
class Binary:
    op: str  # "+", "-", "*", "/", "&&", "||"
    left: Expr
    right: Expr
    start: int
    end: int


@dataclass(frozen=True, slots=True)
class Compare:
    """A chain `a < b <= c`, true when every link holds (as BT.CPP's comparison lists)."""

    ops: tuple[str, ...]
    operands: tuple[Expr, ...]
    start: int
    end: int


@dataclass(frozen=True, slots=True)
class Conditional:
    test: Expr
    then: Expr
    otherwise: Expr
    start: int
    end: int


@dataclass(frozen=True, slots=True)
class Assign:
    key: str
    op: str  # ":=", "=", "+=", "-=", "*=", "/="
    value: Expr
    start: int
    end: int


Expr = Literal | Name | Unary | Binary | Compare | Conditional
Statement = Assign | Expr


@dataclass(frozen=True)
class Program:
    """Parsed code. `reads`: the keys it needs on the blackboard before it runs (read before
    the script assigns them, or assigned with `=` or `+=`..., which need the key to exist);
    `writes`: the keys it assigns. Both in the order the code names them."""

    source: str
    statements: tuple[Statement, ...]
    reads: tuple[str, ...]
    writes: tuple[str, ...]

    def __str__(self) -> str:
        return self.source


def _children(node: Statement) -> tuple[Expr, ...]:
    match node:
        case Unary():
            return (node.operand,)
        case Binary():
            return (node.left, node.right)
        case Compare():
            return node.operands
        case Conditional():
            return (node.test, node.then, node.otherwise)
        case Assign():
            return (node.value,)
    return ()


# -- lexer -----------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Token:
    kind: str  # "number", "string", "bool", "name", "op", "end"
    text: str
    start: int
    end: int
    value: Any = None


# two-character operators first, so that `<=` is not read as `<` then `=`
_OPERATORS: tuple[str, ...] = (":=", "+=", "-=", "*=", "/=", "==", "!=", "<=", ">=", "&&", "||")
_OPERATORS += ("<", ">", "=", "+", "-", "*", "/", "!", "(", ")", "?", ":", ";")
_ASSIGNMENTS = (":=", "=", "+=", "-=", "*=", "/=")
_COMPARISONS = ("==", "!=", "<", "<=", ">", ">=")
_UNSUPPORTED = {
    "&": "'&' is not an operator (did you mean '&&'?)",
    "|": "'|' is not an operator (did you mean '||'?)",
    '"': "strings are written in single quotes: 'text'",
    "^": "'^' is not an operator (bitwise operators are not supported)",
    "~": "'~' is not an operator (bitwise operators are not supported)",
    "%": "'%' is not an operator (a unit after a number, as in '50 %', is)",
}
_SPACE = re.compile(r"\s*")
# ASCII digits only: `²` or `٣` is a character the script refuses at its column, not a number
_NUMBER = re.compile(r"(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", re.ASCII)
_DIGITS = frozenset("0123456789")
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_UNIT_WORD = re.compile(r"[A-Za-zµ%]+(?:\^[-+]?\d+)?", re.ASCII)
_BLANK = re.compile(r"[ \t]*")


def _skip(pattern: re.Pattern[str], code: str, pos: int) -> int:
    match = pattern.match(code, pos)
    return match.end() if match else pos


def _is_unit(word: str) -> bool:
    try:
        parse_unit(word)
    except UnitError:
        return False
    return True


def _unit_end(code: str, start: int) -> int:
    """Where the unit written at `start`, right after a number, ends. The first word is the unit
    whatever it is, since a name cannot follow a number, unless it is part of a longer name or
    it is no unit and an assignment follows it (`x := 1 y := 2` lacks a `;`). Later words join
    it only when they are units: after a blank (`2 N m`) or after `/` with no blank around it
    (`5 mm/s`), so that `10 mm / t` divides by the key `t`."""
    first = _unit_word(code, start)
    if first is None:
        return start
    end = first.end()
    if not _is_unit(first.group()) and code.startswith(_ASSIGNMENTS, _skip(_SPACE, code, end)):
        return start
    while True:
        if code.startswith("/", end) and (word := _unit_word(code, end + 1)) and _is_unit(word.group()):
            end = word.end()
            continue
        blank_end = _skip(_BLANK, code, end)
        word = _unit_word(code, blank_end) if blank_end > end else None
        if word is not None and _is_unit(word.group()):
            end = word.end()
            continue
        return end


def _unit_word(code: str, start: int) -> re.Match[str] | None:
    """A unit word at `start` (`mm`, `m^2`), unless it begins a longer name (`m_x`), which is
    left for the parser to say what is wrong."""
    word = _UNIT_WORD.match(code, start)
    name = _NAME.match(code, start)
    if word is None or (name is not None and name.end() > word.end()):
        return None
    return word


def _number(code: str, start: int) -> Token:
    match = _NUMBER.match(code, start)
    assert match is not None
    digits = match.group()
    # int() of thousands of digits is refused by Python and slow before that: long ones are floats
    value: int | float = int(digits) if digits.isdigit() and len(digits) <= 15 else float(digits)
    unit_start = _skip(_BLANK, code, match.end())
    end = _unit_end(code, unit_start)
    if end > unit_start:
        try:
            scale, _ = parse_unit(code[unit_start:end], code[start:end])
        except UnitError as exc:
            raise ScriptSyntaxError(str(exc), unit_start) from None
        value = value * scale
    else:
        end = match.end()
    if not math.isfinite(value):
        written = code[start:end] if end - start <= 32 else f"{code[start : start + 24]}... ({end - start} characters)"
        raise ScriptSyntaxError(f"'{written}' is not a finite number", start)
    return Token("number", code[start:end], start, end, value)


def tokenize(code: str) -> list[Token]:
    """The tokens of `code`, then an "end" token. Newlines are blanks."""
    tokens: list[Token] = []
    pos = _skip(_SPACE, code, 0)
    while pos < len(code):
        char = code[pos]
        if char in _DIGITS or (char == "." and code[pos + 1 : pos + 2] in _DIGITS):
            token = _number(code, pos)
        elif char == "'":
            close = code.find("'", pos + 1)
            if close < 0:
                raise ScriptSyntaxError("unterminated string: a closing ' is missing", pos)
            token = Token("string", code[pos : close + 1], pos, close + 1, code[pos + 1 : close])
        elif name := _NAME.match(code, pos):
            word = name.group()
            kind = "bool" if word in ("true", "false") else "name"
            token = Token(kind, word, pos, name.end(), word == "true" if kind == "bool" else None)
        else:
            op = next((op for op in _OPERATORS if code.startswith(op, pos)), None)
            if op is None:
                raise ScriptSyntaxError(_UNSUPPORTED.get(char, f"unexpected character {char!r}"), pos)
            token = Token("op", op, pos, pos + len(op))
        tokens.append(token)
        pos = _skip(_SPACE, code, token.end)
    end = tokens[-1].end if tokens else 0  # just after the last token: trailing blanks are not the problem
    tokens.append(Token("end", "", end, end))
    return tokens


# -- parser ----------------------------------------------------------------------------------


def _shown(token: Token) -> str:
    return "the end of the code" if token.kind == "end" else f"'{token.text}'"


class _Parser:
    """Recursive descent, one function per precedence level, lowest first:
    conditional `?:`, `||`, `&&`, comparisons (chained), `+ -`, `* /`, unary `- !`, atoms."""

    def __init__(self, code: str) -> None:
        self.tokens = tokenize(code)
        self.index = 0
        self.nesting = 0

    @property
    def token(self) -> Token:
        return self.tokens[self.index]

    def advance(self) -> Token:
        token = self.tokens[self.index]
        self.index += 1
        return token

    def accept(self, *ops: str) -> Token | None:
        if self.token.kind == "op" and self.token.text in ops:
            return self.advance()
        return None

    def error(self, message: str, token: Token | None = None) -> ScriptSyntaxError:
        return ScriptSyntaxError(message, (token or self.token).start)

    def nest(self) -> None:
        self.nesting += 1
        if self.nesting > MAX_NESTING:
            raise self.error(f"the code is nested deeper than {MAX_NESTING} levels")

    # statements

    def script(self) -> list[Statement]:
        statements: list[Statement] = []
        while self.token.kind != "end":
            if self.accept(";"):  # empty statements, and a trailing ';', are harmless
                continue
            statements.append(self.statement())
            if self.token.kind != "end" and not self.accept(";"):
                raise self.error(f"expected ';' between statements, got {_shown(self.token)}")
        if not statements:
            raise ScriptSyntaxError("the script is empty", 0)
        return statements

    def statement(self) -> Statement:
        target = self.token
        if target.kind == "name" and self.tokens[self.index + 1].text in _ASSIGNMENTS:
            self.advance()
            op = self.advance().text
            value = self.expression()
            return Assign(target.text, op, value, target.start, value.end)
        expression = self.expression()
        if self.token.kind == "op" and self.token.text in _ASSIGNMENTS:
            raise self.error(f"only a blackboard key can be assigned with '{self.token.text}'")
        return expression

    def condition(self) -> Expr:
        expression = self.expression()
        if self.accept("="):
            raise self.error("'=' assigns: a condition only compares (did you mean '=='?)", self.tokens[self.index - 1])
        if self.token.kind == "op" and self.token.text in _ASSIGNMENTS:
            raise self.error(f"'{self.token.text}' assigns: a condition only reads (assign in a Script)")
        if self.token.text == ";":
            raise self.error("a condition is one expression, without ';'")
        if self.token.kind != "end":
            raise self.error(f"expected an operator, got {_shown(self.token)}")
        return expression

    # expressions, lowest precedence first

    def expression(self) -> Expr:
        self.nest()
        test = self.logical_or()
        if question := self.accept("?"):
            then = self.expression()
            if not self.accept(":"):
                raise self.error(
                    f"expected ':' for the '?' at character {question.start + 1}, got {_shown(self.token)}"
                )
            otherwise = self.expression()
            test = Conditional(test, then, otherwise, test.start, otherwise.end)
        self.nesting -= 1
        return test

    def logical_or(self) -> Expr:
        left = self.logical_and()
        while self.accept("||"):
            right = self.logical_and()
            left = Binary("||", left, right, left.start, right.end)
        return left

    def logical_and(self) -> Expr:
        left = self.comparison()
        while self.accept("&&"):
            right = self.comparison()
            left = Binary("&&", left, right, left.start, right.end)
        return left

    def comparison(self) -> Expr:
        operands = [self.additive()]
        ops: list[str] = []
        while op := self.accept(*_COMPARISONS):
            ops.append(op.text)
            operands.append(self.additive())
        if not ops:
            return operands[0]
        return Compare(tuple(ops), tuple(operands), operands[0].start, operands[-1].end)

    def additive(self) -> Expr:
        left = self.multiplicative()
        while op := self.accept("+", "-"):
            right = self.multiplicative()
            left = Binary(op.text, left, right, left.start, right.end)
        return left

    def multiplicative(self) -> Expr:
        left = self.unary()
        while op := self.accept("*", "/"):
            right = self.unary()
            left = Binary(op.text, left, right, left.start, right.end)
        return left

    def unary(self) -> Expr:
        if op := self.accept("-", "!"):
            self.nest()
            operand = self.unary()
            self.nesting -= 1
            return Unary(op.text, operand, op.start, operand.end)
        return self.atom()

    def atom(self) -> Expr:
        token = self.token
        if token.kind in ("number", "string", "bool"):
            self.advance()
            return Literal(token.value, token.start, token.end)
        if token.kind == "name":
            self.advance()
            return Name(token.text, token.start, token.end)
        if self.accept("("):
            inner = self.expression()
            close = self.accept(")")
            if close is None:
                raise self.error(
                    f"expected ')' to close the '(' at character {token.start + 1}, got {_shown(self.token)}"
                )
            return replace(inner, start=token.start, end=close.end)  # messages quote the parentheses
        raise self.error(f"expected a value, got {_shown(token)}")


def _check_depth(statement: Statement) -> None:
    """Refuse an expression tree deeper than MAX_DEPTH, walked without recursion, so that the
    interpreter's recursion stays bounded."""
    stack: list[tuple[Statement, int]] = [(statement, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise ScriptSyntaxError(f"the expression is nested deeper than {MAX_DEPTH} levels", node.start)
        stack.extend((child, depth + 1) for child in _children(node))


def _names(node: Statement) -> list[str]:
    found: list[str] = []
    stack: list[Statement] = [node]
    while stack:
        current = stack.pop()
        if isinstance(current, Name):
            found.append(current.key)
        stack.extend(reversed(_children(current)))
    return found


def _program(code: str, statements: list[Statement]) -> Program:
    reads: dict[str, None] = {}  # dicts as ordered sets
    writes: dict[str, None] = {}
    for statement in statements:
        _check_depth(statement)
        reads.update((key, None) for key in _names(statement) if key not in writes)
        if isinstance(statement, Assign):
            if statement.op != ":=" and statement.key not in writes:
                reads[statement.key] = None  # `=` and `+=` need the key on the blackboard already
            writes[statement.key] = None
    return Program(code, tuple(statements), tuple(reads), tuple(writes))


def parse_script(code: str) -> Program:
    """Statements separated by `;` (a Script leaf). Raises ScriptSyntaxError."""
    return _program(code, _Parser(code).script())


_NOT_BOOLEAN = {"-": "a number", "+": "a number or a string", "*": "a number", "/": "a number"}


def parse_condition(code: str) -> Program:
    """One expression that gives true or false (a ScriptCondition): no assignment, no `;`.
    Raises ScriptSyntaxError, also for an expression that can only give a number or a string."""
    expression = _Parser(code).condition()
    gives = None
    if isinstance(expression, Literal) and not isinstance(expression.value, bool):
        gives = "a string" if isinstance(expression.value, str) else "a number"
    elif isinstance(expression, Binary | Unary):
        gives = _NOT_BOOLEAN.get(expression.op)
    if gives is not None:
        raise ScriptSyntaxError(f"a condition gives true or false, this gives {gives}", expression.start)
    return _program(code, [expression])


# -- interpreter -----------------------------------------------------------------------------

_ARITHMETIC = {"+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv}
# on two numbers or two strings (`_compares` checks first), so a bool
_ORDER: dict[str, Callable[[Any, Any], bool]] = {
    "<": operator.lt,
    "<=": operator.le,
    ">": operator.gt,
    ">=": operator.ge,
}

Read = Callable[[str], Any]  # the value of a key; raises KeyError when it is not on the blackboard
Write = Callable[[str, Any], None]


def _kind(value: Any) -> str:
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, numbers.Real):
        return "number"
    if isinstance(value, str):
        return "string"
    return "null" if value is None else type(value).__name__


def shown(value: Any) -> str:
    """A value as the script language writes it (`true`, `'text'`, `0.0005`), cut to 40 characters."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f"'{value}'" if len(value) <= 40 else f"'{value[:37]}...'"
    text = "null" if value is None else repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _described(value: Any) -> str:
    kind = _kind(value)
    article = "an" if kind[0] in "aeiou" else "a"
    return f"{shown(value)} ({article} {kind})"


class _Interpreter:
    def __init__(self, program: Program, read: Read, write: Write | None) -> None:
        self.source = program.source
        self.read = read
        self.write = write

    def error(self, node: Statement, message: str) -> ScriptRuntimeError:
        return ScriptRuntimeError(f"{message} in `{self.source[node.start : node.end]}`", node.start)

    def run(self, statement: Statement) -> Any:
        if isinstance(statement, Assign):
            return self.assign(statement)
        return self.value(statement)

    def assign(self, node: Assign) -> Any:
        assert self.write is not None, "conditions parse without assignments"
        if node.op == ":=":
            result = self.value(node.value)
        elif node.op == "=":
            self.lookup(node.key, node, "'=' assigns a key that exists, ':=' creates one")
            result = self.value(node.value)
        else:
            current = self.lookup(node.key, node)
            result = self.arithmetic(node.op[0], current, self.value(node.value), node)
        self.write(node.key, result)
        return result

    def lookup(self, key: str, node: Statement, hint: str = "") -> Any:
        try:
            return self.read(key)
        except KeyError:
            raise self.error(node, f"blackboard key '{key}' is not set" + (f" ({hint})" if hint else "")) from None

    def value(self, node: Expr) -> Any:
        match node:
            case Literal():
                return node.value
            case Name():
                return self.lookup(node.key, node)
            case Unary(op="-"):
                operand = self.value(node.operand)
                if _kind(operand) != "number":
                    raise self.error(node, f"'-' needs a number, got {_described(operand)}")
                return -operand
            case Unary():
                return not self.boolean(node.operand, "!")
            case Binary(op="&&"):
                return self.boolean(node.left, "&&") and self.boolean(node.right, "&&")  # short-circuit
            case Binary(op="||"):
                return self.boolean(node.left, "||") or self.boolean(node.right, "||")
            case Binary():
                return self.arithmetic(node.op, self.value(node.left), self.value(node.right), node)
            case Compare():
                return self.compare(node)
        return self.value(node.then if self.boolean(node.test, "?") else node.otherwise)  # a Conditional

    def boolean(self, node: Expr, op: str) -> bool:
        value = self.value(node)
        if not isinstance(value, bool):
            raise self.error(node, f"'{op}' needs true or false, got {_described(value)}")
        return value

    def arithmetic(self, op: str, left: Any, right: Any, node: Statement) -> Any:
        kinds = (_kind(left), _kind(right))
        if op == "+" and kinds == ("string", "string"):
            if len(left) + len(right) > MAX_STRING:
                raise self.error(node, f"the string would be longer than {MAX_STRING:,} characters")
            return left + right
        if kinds != ("number", "number"):
            wanted = "two numbers or two strings" if op == "+" else "two numbers"
            raise self.error(node, f"'{op}' needs {wanted}, got {_described(left)} and {_described(right)}")
        if op == "/" and right == 0:
            raise self.error(node, "division by zero")
        result = _ARITHMETIC[op](left, right)
        if isinstance(result, numbers.Integral) and abs(int(result)) > _EXACT_INT:
            result = float(result)
        if not math.isfinite(result):
            raise self.error(node, f"'{op}' overflows: the result is not a finite number")
        return result

    def compare(self, node: Compare) -> bool:
        left = self.value(node.operands[0])
        for op, operand in zip(node.ops, node.operands[1:], strict=True):
            right = self.value(operand)
            if not _compares(op, left, right):
                kinds = (_kind(left), _kind(right))
                if kinds[0] != kinds[1] or kinds[0] not in ("number", "string", "boolean"):
                    raise self.error(node, f"cannot compare {_described(left)} with {_described(right)}")
                raise self.error(
                    node, f"'{op}' orders numbers or strings, got {_described(left)} and {_described(right)}"
                )
            if not _holds(op, left, right):
                return False
            left = right
        return True


def _compares(op: str, left: Any, right: Any) -> bool:
    """Whether `left op right` is defined: two numbers, two strings, or two booleans for == and !=."""
    kinds = (_kind(left), _kind(right))
    if kinds in (("number", "number"), ("string", "string")):
        return True
    return kinds == ("boolean", "boolean") and op in ("==", "!=")


def _holds(op: str, left: Any, right: Any) -> bool:
    if op in ("==", "!="):
        same = left == right
        if not same and _kind(left) == "number" and not (isinstance(left, int) and isinstance(right, int)):
            same = math.isclose(left, right, rel_tol=_EQUAL_REL, abs_tol=_EQUAL_ABS)
        return same if op == "==" else not same
    return _ORDER[op](left, right)


def run(program: Program, read: Read, write: Write | None = None) -> Any:
    """Run `program` on a blackboard seen through `read` and `write`; returns the value of its
    last statement (an assignment's: the value assigned). Raises ScriptRuntimeError."""
    interpreter = _Interpreter(program, read, write)
    result: Any = None
    for statement in program.statements:
        result = interpreter.run(statement)
    return result
