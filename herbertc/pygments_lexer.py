"""A Pygments lexer for `.hb` circuits, registered as the `hb` plugin (entry point
`pygments.lexers` in pyproject.toml), so Sphinx/MkDocs/`pygmentize` highlight ```hb
blocks.  Token classes follow the grammar (herbertc/grammar/hb.lark): declarations,
clauses, the word operators, types, builtins, quantities with their unit."""
from __future__ import annotations

from pygments.lexer import RegexLexer, bygroups, words
from pygments.token import (Comment, Keyword, Name, Number, Operator, Punctuation, String, Text,
                            Whitespace)

DECLARATIONS = ("circuit", "clock", "import", "const", "param", "type", "sensor", "actuator", "signal",
                "monostable", "level", "module", "let", "mode", "board")
CLAUSES = ("when", "output", "packets", "every", "phase", "once", "for", "set", "clear", "refractory",
           "retrig", "pulse", "peak", "oversample", "idle", "expire", "unit", "hold", "lock", "in", "if", "then", "else", "above", "below", "as",
           "levels", "modules")
WORD_OPS = ("and", "or", "not")
TYPES = ("bits", "enum", "twowire", "record", "bit", "graded", "vector", "theta")
BUILTINS = ("held", "rise", "fall", "count", "any", "all", "rotl", "rotr", "shl", "shr", "grow", "erode",
            "first", "min", "max", "abs", "prev", "updated", "frac", "strength")
UNITS = r"(?:ms|min|s|Hz|in|ft|cm|mm|m|deg|rad)"

_NAME = r"[A-Za-z_][A-Za-z0-9_]*"


class HbLexer(RegexLexer):
    name = "herbertc"
    aliases = ["hb", "herbertc"]
    filenames = ["*.hb"]
    mimetypes = ["text/x-herbertc"]
    url = "https://github.com/herbertc/herbertc"

    tokens = {
        "root": [
            (r"[ \t]+", Whitespace),
            (r"\n", Whitespace),
            (r"#[^\n]*", Comment.Single),
            (r'"[^"\n]*"', String.Double),
            (rf"(circuit)(\s+)({_NAME})", bygroups(Keyword.Declaration, Whitespace, Name.Namespace)),
            (rf"(level)(\s+)({_NAME})", bygroups(Keyword.Declaration, Whitespace, Name.Label)),
            (rf"(board)(\s+)(?!type\b)({_NAME})", bygroups(Keyword.Declaration, Whitespace, Name.Label)),
            (rf"(module)(\s+)({_NAME})", bygroups(Keyword.Declaration, Whitespace, Name.Function)),
            (rf"(type)(\s+)({_NAME})", bygroups(Keyword.Declaration, Whitespace, Name.Class)),
            (rf"(sensor|actuator|signal|monostable|const|param|let)(\s+)({_NAME})",
             bygroups(Keyword.Declaration, Whitespace, Name.Variable)),
            (words(DECLARATIONS, suffix=r"\b"), Keyword.Declaration),
            (words(CLAUSES, suffix=r"\b"), Keyword),
            (words(WORD_OPS, suffix=r"\b"), Operator.Word),
            (words(("true", "false"), suffix=r"\b"), Keyword.Constant),
            (words(TYPES, suffix=r"\b"), Keyword.Type),
            (r"[us][1-9][0-9]*\b", Keyword.Type),
            (words(BUILTINS, suffix=r"(?=\s*\()"), Name.Builtin),
            (rf"((?:\d+(?:\.\d+)?|\.\d+))([ \t]*)({UNITS})(?![A-Za-z0-9_])",
             bygroups(Number.Float, Text, Name.Constant)),
            (r"\d+\.\d+", Number.Float),  # a graded strength (0.25)
            (r"0x[0-9A-Fa-f_]+", Number.Hex),
            (r"0b[01_]+", Number.Bin),
            (r"\d+", Number.Integer),
            (_NAME, Name),
            (r"<\+|<-|->|::|==|!=|<=|>=|<<|>>|\.\.|[<>+\-*/%&|^~=@]", Operator),
            (r"[{}()\[\],:.]", Punctuation),
        ],
    }
