"""Reading a student's answer without running it: a whitelisted grammar into SymPy.

A student's string is never evaluated as Python (``sympy.parse_expr`` and
``sympify`` of a string call ``eval``). Instead the text is

1. normalised (τ -> tau, the Unicode minus − -> -, ·/× -> *, ^ -> **, the lecture's
   LaTeX-ish names such as ``p_{i-1}`` -> ``p_im1``),
2. cut into tokens by :mod:`tokenize` (lexing only), with ``*`` put in where the
   student multiplies by juxtaposition (``2(h + 1)``, ``tau (p_i - p_im2)``),
3. parsed by :func:`ast.parse` and walked: only numbers, the task's names, ``+ - * /
   **``, the functions in :data:`FUNCTIONS` and lists/tuples are allowed, and the
   walk builds the SymPy expression itself.

Everything is bounded before SymPy does any work: the text length
(:data:`MAX_CHARS`), the number of nodes (:data:`MAX_NODES`), the nesting depth,
exponents (``|k| <= MAX_POWER``, a number) and the size of every exact number
(:data:`MAX_BITS`). So ``__import__("os").system(...)``, attribute access,
``9**9**9``, ``factorial(10**8)`` and answers megabytes long are "not an answer",
each with a message that says why.

SymPy objects a student built in the notebook are held to the same bounds by
:func:`bound_sympy` before a checker touches them.

>>> import sympy as sp
>>> tau = sp.Symbol("tau")
>>> parse_answer("2τ(1 − tau)", {"tau": tau})
2*tau*(1 - tau)
>>> parse_answer("[1/2, −3]", {})
[1/2, -3]
>>> parse_answer('__import__("os").system("ls")', {})
Traceback (most recent call last):
...
lecture_splines.exercises._parse.NotAnAnswer: not an answer: an answer contains no quoted text
"""
from __future__ import annotations

import ast
import io
import keyword
import re
import tokenize

import sympy as sp

from ..i18n import get_language
from ..i18n import gettext as _

__all__ = ["FUNCTIONS", "MAX_BITS", "MAX_CHARS", "MAX_NODES", "MAX_POWER", "NotAnAnswer",
           "bound_sympy", "parse_answer", "polish_numbers"]

#: Longest answer text read (characters); longer is not an answer.
MAX_CHARS = 4000
#: Most nodes in an answer's expression tree (also for SymPy objects given directly).
MAX_NODES = 2000
#: Deepest nesting of an answer's tree.
MAX_DEPTH = 60
#: Largest |exponent| of a power; exponents must be numbers.
MAX_POWER = 12
#: Largest exact number (bits of numerator and of denominator).
MAX_BITS = 2048

#: The functions an answer may call (one argument each).
FUNCTIONS = {"sqrt": sp.sqrt, "abs": sp.Abs, "Abs": sp.Abs, "exp": sp.exp, "log": sp.log,
             "ln": sp.log, "sin": sp.sin, "cos": sp.cos, "tan": sp.tan}
#: Names every answer may use.
CONSTANTS = {"pi": sp.pi, "π": sp.pi}

_ALLOWED_CLASSES = (sp.Symbol, sp.Number, sp.NumberSymbol, type(sp.I), sp.Add, sp.Mul, sp.Pow, sp.Abs,
                    sp.exp, sp.log, sp.sin, sp.cos, sp.tan)


class NotAnAnswer(ValueError):
    """The text or object is not an answer this grammar reads; the message says why."""


def _fail(why: str):
    raise NotAnAnswer(_("not an answer: {why}").format(why=why))


# --- text -> tokens -------------------------------------------------------------

_REPLACE = (("τ", "tau"), ("−", "-"), ("–", "-"), ("·", "*"), ("×", "*"), ("⋅", "*"),
            ("^", "**"), ("π", "pi"), ("\u00a0", " "), ("\u202f", " "))


_GROUPED = re.compile(r"(?<![\w.,])\d{1,3}(?:[ \u00a0\u202f]\d{3})+(?![\w.])")
_COMMAS = re.compile(r"(?<![\w.])\d+(?:,\d+)+(?![\w.])")


def polish_numbers(text: str) -> str:
    """Numbers as Polish writes them, in the grammar's form: the decimal comma ``0,5`` ->
    ``0.5`` and digits grouped by a space or a no-break space ``2 265`` -> ``2265`` (as
    :func:`lecture_splines.i18n.grouped` prints them); ``;`` separates list entries.
    A run of several commas between digits (``1,2,3``) stays a list.

    >>> polish_numbers("[0,5; 2 265,25; 1,2,3]")
    '[0.5, 2265.25, 1,2,3]'
    """
    text = _GROUPED.sub(lambda m: re.sub(r"[ \u00a0\u202f]", "", m.group()), text)
    text = _COMMAS.sub(lambda m: m.group().replace(",", ".") if m.group().count(",") == 1
                       else m.group(), text)
    return text.replace(";", ",")


def normalise(text: str, aliases: dict[str, str] | None = None) -> str:
    """The lecture's spellings in plain names: τ, −, ·, ^ and aliases like ``p_{i-1}``."""
    for a, b in _REPLACE:
        text = text.replace(a, b)
    for written in sorted(aliases or {}, key=len, reverse=True):  # p_{i} is inside others
        if not re.fullmatch(r"\w+", written):
            text = text.replace(written, f" {aliases[written]} ")
    return text


def _juxtaposed(prev, tok, functions) -> bool:
    """Is ``prev tok`` a product written without ``*`` (``2 x``, ``2(x)``, ``(a)(b)``)?"""
    ends = prev.type in (tokenize.NUMBER, tokenize.NAME) or prev.string in (")", "]")
    if prev.type == tokenize.NAME and keyword.iskeyword(prev.string):
        return False
    starts = tok.type in (tokenize.NUMBER, tokenize.NAME) or tok.string == "("
    if tok.type == tokenize.NAME and keyword.iskeyword(tok.string):
        return False
    if not (ends and starts):
        return False
    if tok.string == "(" and prev.type == tokenize.NAME and prev.string in functions:
        return False  # sqrt(2) is a call
    return True


def _side_by_side(first: str, second: str):
    """Refuse two numbers written next to each other (``2 3``, ``1 000``): a product or
    one number with a space in it? The student says which."""
    written = f"{first} {second}"
    if re.fullmatch(r"\d{1,3}", first) and re.fullmatch(r"\d{3}", second):
        _fail(_("two numbers next to each other ({written}) — did you mean {joined}? Write a "
                "number without spaces in it").format(written=written, joined=first + second))
    _fail(_("two numbers next to each other ({written}) — did you mean {product}? Write * "
            "between numbers you multiply").format(written=written, product=f"{first}*{second}"))


def _with_products(text: str, functions) -> str:
    try:
        tokens = [t for t in tokenize.generate_tokens(io.StringIO(text).readline)
                  if t.type not in (tokenize.NEWLINE, tokenize.NL, tokenize.ENDMARKER,
                                    tokenize.INDENT, tokenize.DEDENT, tokenize.COMMENT)]
    except (tokenize.TokenError, SyntaxError, IndentationError):
        _fail(_("the brackets or the characters do not make a formula"))
    out = []
    for prev, tok in zip([None] + tokens[:-1], tokens):
        if tok.type == tokenize.ERRORTOKEN and not tok.string.isspace():
            _fail(_("the character {char} cannot be read").format(char=repr(tok.string)))
        if tok.type == tokenize.STRING:
            _fail(_("an answer contains no quoted text"))
        if prev is not None and prev.type == tok.type == tokenize.NUMBER:
            _side_by_side(prev.string, tok.string)
        if prev is not None and _juxtaposed(prev, tok, functions):
            out.append("*")
        out.append(tok.string)
    return " ".join(out)


# --- tree -> SymPy ----------------------------------------------------------------

_BINOPS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}
_CHAIN = (ast.Add, ast.Sub, ast.Mult, ast.Div)


def _check_number(value):
    if isinstance(value, sp.Rational):
        if max(abs(value.p).bit_length(), abs(value.q).bit_length()) > MAX_BITS:
            _fail(_("a number with more than {bits} bits is too large to be an answer").format(bits=MAX_BITS))
    elif isinstance(value, sp.Float) and not value.is_finite:
        _fail(_("the number is infinite"))
    return value


class _Builder:
    def __init__(self, names: dict[str, sp.Basic], functions: dict):
        self.names = names
        self.functions = functions
        self.nodes = 0

    def build(self, node, depth=0):
        self.nodes += 1
        if self.nodes > MAX_NODES:
            _fail(_("the answer has more than {n} parts").format(n=MAX_NODES))
        if depth > MAX_DEPTH:
            _fail(_("the answer is nested more than {n} levels deep").format(n=MAX_DEPTH))
        d = depth + 1
        if isinstance(node, ast.Expression):
            return self.build(node.body, d)
        if isinstance(node, ast.Constant):
            v = node.value
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                _fail(_("{value} is not a number").format(value=repr(v)))
            if isinstance(v, int):
                return _check_number(sp.Integer(v))
            if v != v or v in (float("inf"), float("-inf")):
                _fail(_("the number is too large (infinite)"))
            return _check_number(sp.Rational(repr(v)))  # 0.1 -> 1/10 exactly
        if isinstance(node, ast.Name):
            if node.id in self.names:
                return self.names[node.id]
            if node.id in CONSTANTS:
                return CONSTANTS[node.id]
            if node.id in self.functions:
                _fail(_("`{name}` is a function: call it, e.g. {name}(2)").format(name=node.id))
            allowed = ", ".join(sorted(self.names)) or _("none: numbers only")
            raise _UnknownName(node.id, allowed)
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            arg = self._scalar(self.build(node.operand, d))
            return _check_number(-arg) if isinstance(node.op, ast.USub) else arg
        if isinstance(node, ast.BinOp) and type(node.op) in _CHAIN:
            # a + b - c + ... is one flat chain, not nesting: walk its left spine
            chain = []
            while isinstance(node, ast.BinOp) and type(node.op) in _CHAIN:
                chain.append((node.op, node.right))
                node = node.left
                self.nodes += 1
                if self.nodes > MAX_NODES:
                    _fail(_("the answer has more than {n} parts").format(n=MAX_NODES))
            value = self._scalar(self.build(node, d))
            for op, right in reversed(chain):
                value = self._apply(op, value, self._scalar(self.build(right, d)))
            return value
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
            left = self._scalar(self.build(node.left, d))
            right = self._scalar(self.build(node.right, d))
            if isinstance(node.op, ast.Pow):
                return self._power(left, right)
            if isinstance(node.op, ast.Div) and right == 0:
                _fail(_("it divides by zero"))
            op = _BINOPS[type(node.op)]
            out = {"+": lambda: left + right, "-": lambda: left - right,
                   "*": lambda: left * right, "/": lambda: left / right}[op]()
            return _check_number(out)
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name):
                _fail(_("only the functions {names} may be called (no attributes or methods)")
                      .format(names=", ".join(sorted(self.functions))))
            name = node.func.id
            if name not in self.functions:
                _fail(_("`{name}` is not one of the allowed functions ({names})")
                      .format(name=name, names=", ".join(sorted(self.functions))))
            if node.keywords or len(node.args) != 1 or isinstance(node.args[0], ast.Starred):
                _fail(_("{name}(...) takes exactly one argument").format(name=name))
            arg = self._scalar(self.build(node.args[0], d))
            return self.functions[name](arg)
        if isinstance(node, (ast.List, ast.Tuple)):
            return [self.build(e, d) for e in node.elts]
        if isinstance(node, ast.Attribute):
            _fail(_("attribute access (a dot after a name) is not allowed"))
        what = type(node).__name__
        _fail(_("this kind of expression ({what}) is not allowed; use numbers, the task's names, "
                "+ - * / ** and brackets").format(what=what))

    def _apply(self, op, left, right):
        if isinstance(op, ast.Div) and right == 0:
            _fail(_("it divides by zero"))
        out = {ast.Add: lambda: left + right, ast.Sub: lambda: left - right,
               ast.Mult: lambda: left * right, ast.Div: lambda: left / right}[type(op)]()
        return _check_number(out)

    @staticmethod
    def _scalar(value):
        if isinstance(value, list):
            _fail(_("a list cannot be used inside a formula"))
        return value

    @staticmethod
    def _power(base, exponent):
        if exponent.free_symbols:
            _fail(_("exponents must be numbers"))
        if not exponent.is_Rational:
            _fail(_("exponents must be whole numbers or fractions"))
        if abs(exponent) > MAX_POWER or exponent.q > MAX_POWER:
            _fail(_("powers are limited to exponents of at most {n}").format(n=MAX_POWER))
        if base == 0 and exponent < 0:
            _fail(_("it divides by zero"))
        return _check_number(sp.Pow(base, exponent))


class _UnknownName(NotAnAnswer):
    def __init__(self, name, allowed):
        self.name, self.allowed = name, allowed
        super().__init__(_("not an answer: {why}").format(
            why=_("`{name}` is not a name of this task or an allowed function").format(name=name)))


def parse_answer(text: str, names: dict[str, sp.Basic], aliases: dict[str, str] | None = None,
                 functions: dict | None = None, decimal_comma: bool | None = None):
    """``text`` as a SymPy expression (or nested lists of them), never evaluated as code.

    Parameters
    ----------
    text : str
        The student's answer.
    names : dict
        Names the answer may use -> their SymPy symbols.
    aliases : dict, optional
        Other spellings -> names in ``names`` (``"p_{i-1}": "p_im1"``).
    functions : dict, optional
        Callable names; default :data:`FUNCTIONS`.
    decimal_comma : bool, optional
        Read numbers as Polish writes them (:func:`polish_numbers`); default: when the
        course's language is Polish.

    Raises
    ------
    NotAnAnswer
        When the text is too long, does not parse, or uses anything outside the grammar.

    Examples
    --------
    >>> parse_answer("9**9**9", {})
    Traceback (most recent call last):
    ...
    lecture_splines.exercises._parse.NotAnAnswer: not an answer: powers are limited to exponents of at most 12
    """
    if not isinstance(text, str):
        raise TypeError(f"text must be a str, got {type(text).__name__}")
    if len(text) > MAX_CHARS:
        _fail(_("the answer is {n} characters long; answers are at most {most}")
              .format(n=len(text), most=MAX_CHARS))
    functions = FUNCTIONS if functions is None else functions
    if decimal_comma is None:
        decimal_comma = get_language() == "pl"
    if decimal_comma:
        text = polish_numbers(text)
    text = normalise(text, aliases).strip()
    if not text:
        _fail(_("the answer is empty"))
    joined = _with_products(text, functions)
    try:
        tree = ast.parse(joined, mode="eval")
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        _fail(_("it does not parse as a formula (check the brackets and the operators)"))
    try:
        return _Builder(dict(names), functions).build(tree)
    except RecursionError:
        _fail(_("the answer is nested more than {n} levels deep").format(n=MAX_DEPTH))


def bound_sympy(expr: sp.Basic) -> sp.Basic:
    """``expr`` itself if it is within the same bounds as a parsed answer, else NotAnAnswer.

    For SymPy objects built in the notebook (``sp.factorial(10**8, evaluate=False)``,
    huge unevaluated powers) before a checker simplifies or evaluates them.
    """
    count = 0
    stack = [expr]
    while stack:
        node = stack.pop()
        count += 1
        if count > MAX_NODES:
            _fail(_("the expression has more than {n} parts").format(n=MAX_NODES))
        if not isinstance(node, _ALLOWED_CLASSES):
            _fail(_("{what} is not allowed in an answer (allowed: numbers, the task's names, "
                    "+ - * / **, sqrt, abs, exp, log, sin, cos, tan)").format(what=type(node).__name__))
        if isinstance(node, sp.Number):
            _check_number(node)
        if isinstance(node, sp.Pow):
            e = node.exp
            if not e.is_Rational or abs(e) > MAX_POWER or e.q > MAX_POWER:
                _fail(_("powers are limited to number exponents of at most {n}").format(n=MAX_POWER))
        stack.extend(node.args)
    return expr
