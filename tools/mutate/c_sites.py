"""Mutation sites of a C file: a small lexer and the campaign's operators.

Only code inside function bodies is mutated (never preprocessor lines,
comments, strings, file-scope tables).  Each site has a key that survives
edits elsewhere in the file: file, function, operator, the source line's
text (blanks collapsed), the original and the replacement, and which
occurrence of that same change on that same line it is.  The committed
list of equivalent mutants (equivalents.yaml) is matched on these keys.

Operators (the names the report uses):
  ror    relational: < <=, <= <, > >=, >= >, == !=, != ==
  aor    arithmetic: binary + -, - +, * /, / *, and += -=, -= +=, *= /=, /= *=
  const  a number: 0 -> 1, 1 -> 0, an integer n -> n + 1, a real x -> 2x
  sdl    an expression statement (assignment, call, ++/--) deleted
  neg    the condition of an if flipped: if (c) -> if (!(c))
"""
import re
from dataclasses import dataclass, field

_TOKEN = re.compile(r"""
  (?P<comment>//[^\n]*|/\*.*?\*/)
| (?P<str>"(?:[^"\\\n]|\\.)*")
| (?P<chr>'(?:[^'\\\n]|\\.)*')
| (?P<num>(?:0[xX][0-9a-fA-F]+|(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?)[uUlLfF]*)
| (?P<id>[A-Za-z_]\w*)
| (?P<op>->|\+\+|--|<<=|>>=|<<|>>|<=|>=|==|!=|&&|\|\||[-+*/%&|^]=|\.\.\.|[-+*/%<>=!&|^~?:;,.(){}\[\]])
""", re.S | re.X)

_KEYWORDS = {"return", "break", "continue", "goto", "if", "else", "for", "while", "do", "switch",
             "case", "default", "sizeof", "typedef"}
_TYPE_WORDS = {"int", "double", "float", "char", "long", "short", "unsigned", "signed", "void",
               "const", "static", "struct", "enum", "union", "bool", "size_t", "volatile",
               "register", "extern", "inline"}
_ROR = {"<": "<=", "<=": "<", ">": ">=", ">=": ">", "==": "!=", "!=": "=="}
_AOR = {"+": "-", "-": "+", "*": "/", "/": "*", "+=": "-=", "-=": "+=", "*=": "/=", "/=": "*="}
OPERATORS = ("ror", "aor", "const", "sdl", "neg")


@dataclass
class Tok:
    kind: str
    text: str
    start: int
    end: int


@dataclass
class Site:
    file: str            # path relative to the repository
    function: str
    op: str
    line: int            # for the reader only: never part of the key
    line_text: str
    orig: str
    repl: str
    edits: list = field(default_factory=list)   # (start, end, text), applied right to left
    occurrence: int = 0

    @property
    def key(self) -> str:
        return f"{self.file}::{self.function}::{self.op}::{self.line_text}::{self.orig} -> {self.repl}#{self.occurrence}"

    def apply(self, text: str) -> str:
        for start, end, new in sorted(self.edits, reverse=True):
            text = text[:start] + new + text[end:]
        return text


def tokens(text: str) -> list:
    """The significant tokens of a C file (no comments, no preprocessor lines)."""
    out, i, n = [], 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if c in " \t\r\f\v":
            i += 1
            continue
        if c == "\n":
            line_start = True
            i += 1
            continue
        if c == "#" and line_start:          # a directive, with its continuations
            while i < n and text[i] != "\n":
                i += 2 if text[i] == "\\" else 1
            continue
        line_start = False
        m = _TOKEN.match(text, i)
        if not m:                             # a stray character: skip it
            i += 1
            continue
        if m.lastgroup != "comment":
            out.append(Tok(m.lastgroup, m.group(), m.start(), m.end()))
        i = m.end()
    return out


def _match(toks, i, open_, close):
    """Index of the token closing the bracket at toks[i]."""
    depth = 0
    for j in range(i, len(toks)):
        if toks[j].text == open_:
            depth += 1
        elif toks[j].text == close:
            depth -= 1
            if depth == 0:
                return j
    return len(toks) - 1


def functions(toks):
    """(name, index of '{', index of '}') of every function body."""
    out, depth, i = [], 0, 0
    while i < len(toks):
        t = toks[i].text
        if t == "{" and depth == 0:
            end = _match(toks, i, "{", "}")
            if i > 0 and toks[i - 1].text == ")":
                j = i - 1
                d = 0
                while j >= 0:                 # back to the parameter list's "("
                    if toks[j].text == ")":
                        d += 1
                    elif toks[j].text == "(":
                        d -= 1
                        if d == 0:
                            break
                    j -= 1
                if j > 0 and toks[j - 1].kind == "id":
                    out.append((toks[j - 1].text, i, end))
            i = end + 1
            continue
        i += 1
    return out


def _is_operand_end(t):
    return t.kind in ("id", "num", "str", "chr") and t.text not in _KEYWORDS or t.text in (")", "]")


def _const_repl(text):
    m = re.fullmatch(r"(0[xX][0-9a-fA-F]+|[^uUlLfF]*)([uUlLfF]*)", text)
    body, suffix = m.group(1), m.group(2)
    if re.fullmatch(r"\d+", body) or body.lower().startswith("0x"):
        v = int(body, 0) if not re.fullmatch(r"0\d+", body) else int(body, 8)
        return str(0 if v == 1 else v + 1) + suffix
    v = float(body)
    return (repr(v * 2) if v != 0 else "1.0") + suffix


def _statement_starts(toks, lo, hi):
    """Indices of the first token of each statement directly in [lo, hi)."""
    starts, paren = [], 0
    prev = toks[lo - 1].text if lo > 0 else ";"
    for i in range(lo, hi):
        t = toks[i].text
        if paren == 0 and prev in (";", "{", "}"):
            starts.append(i)
        if t in "([":
            paren += 1
        elif t in ")]":
            paren -= 1
        prev = t if paren == 0 else "("
        if t == ")" and paren == 0:
            prev = ")"
    return starts


def sites(path: str, text: str) -> list:
    toks = tokens(text)
    lines = text.split("\n")
    line_of = _line_index(text)
    out = []

    def add(fn, op, tok_i, orig, repl, edits):
        ln = line_of(toks[tok_i].start)
        out.append(Site(path, fn, op, ln, " ".join(lines[ln - 1].split()), orig, repl, edits))

    for fn, lo, hi in functions(toks):
        for i in range(lo + 1, hi):
            t = toks[i]
            prev = toks[i - 1]
            if t.kind == "op" and t.text in _ROR:
                add(fn, "ror", i, t.text, _ROR[t.text], [(t.start, t.end, _ROR[t.text])])
            elif t.kind == "op" and t.text in _AOR:
                pointer_decl = t.text == "*" and prev.kind == "id" and (
                    prev.text in _TYPE_WORDS or toks[i - 2].text in (";", "{", "}", "const", "static")
                    or toks[i + 1].text in (")", "*"))    # a declaration, a cast (T *) or T **
                if len(t.text) == 2 or _is_operand_end(prev) and prev.text not in _TYPE_WORDS and not pointer_decl:
                    add(fn, "aor", i, t.text, _AOR[t.text], [(t.start, t.end, _AOR[t.text])])
            elif t.kind == "num":
                if prev.text == "[" and toks[i + 1].text == "]" and toks[i - 2].kind == "id" \
                        and toks[i - 3].kind == "id" and toks[i - 3].text not in _KEYWORDS:
                    continue                   # an array's size in a declaration
                r = _const_repl(t.text)
                add(fn, "const", i, t.text, r, [(t.start, t.end, r)])
            elif t.kind == "id" and t.text == "if" and toks[i + 1].text == "(":
                close = _match(toks, i + 1, "(", ")")
                cond = text[toks[i + 1].end:toks[close].start]
                add(fn, "neg", i, f"if ({' '.join(cond.split())})", f"if (!({' '.join(cond.split())}))",
                    [(toks[i + 1].end, toks[i + 1].end, "!("), (toks[close].start, toks[close].start, ")")])
        for s in _statement_starts(toks, lo + 1, hi):
            first = toks[s]
            if first.text in _KEYWORDS or first.text in _TYPE_WORDS or first.text in ("{", "}", ";"):
                continue
            if first.kind == "id" and s + 1 < hi and toks[s + 1].kind == "id":
                continue                       # a declaration: "type name ..."
            if first.kind == "id" and s + 1 < hi and toks[s + 1].text == "*" and s + 2 < hi \
                    and toks[s + 2].kind == "id" and s + 3 < hi and toks[s + 3].text in ("=", ";", "["):
                continue                       # a declaration of a pointer
            if first.kind == "id" and s + 1 < hi and toks[s + 1].text == ":":
                continue                       # a label
            e = s
            paren = 0
            while e < hi and not (paren == 0 and toks[e].text == ";"):
                if toks[e].text in "([{":
                    paren += 1
                elif toks[e].text in ")]}":
                    paren -= 1
                e += 1
            if e >= hi or paren != 0:
                continue
            body = [t.text for t in toks[s:e]]
            if not any(x in ("=", "(", "++", "--") or (len(x) == 2 and x.endswith("=") and x[0] in "+-*/%&|^")
                       for x in body):
                continue
            stmt = " ".join(text[first.start:toks[e].end].split())
            add(fn, "sdl", s, stmt, "{}", [(first.start, toks[e].end, "{}")])
    counts = {}
    for st in out:
        k = (st.file, st.function, st.op, st.line_text, st.orig, st.repl)
        st.occurrence = counts.get(k, 0)
        counts[k] = st.occurrence + 1
    return out


def _line_index(text):
    import bisect
    starts = [0] + [m.end() for m in re.finditer("\n", text)]
    return lambda pos: bisect.bisect_right(starts, pos)
