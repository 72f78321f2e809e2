"""main.c for `herbertc compile --backend c --standalone`: a host program around the step
function.  It may use stdio and the C library (it is the host, not the controller).

    cc -O2 -o NAME *.c
    ./NAME [--trace] [--ticks N] [--kill MODULE]... [--disable-level LEVEL]... [-P NAME=VALUE]... < stimulus.csv

stdin is a CSV stimulus exactly like `simulate --stimulus FILE.csv` reads
(runtime/stimulus.py): a header `tick,FIELD,...` naming any sensor fields (records as
`can.seen`), then rows in increasing tick order; a row sets values from its tick on,
an empty cell keeps the previous value, everything starts at 0.  Values: decimal, 0x..,
0o.., 0b.., `_` separators; for bits[N] fields a string of 0s and 1s is binary.  The
run lasts until the last row's tick (inclusive), or exactly N ticks with --ticks.
stdout: `tick,ACTUATOR,...` and one row per tick, values as in traces (labels for
enumerations and two-wire bundles, 0/1 strings for bits); with --trace every wire,
byte-identical to `simulate --trace`.  -P sets a parameter as an integer (durations in
ticks).  Errors go to stderr with exit status 1 (bad input) or 2 (bad arguments).
"""
from __future__ import annotations

from ..lower import Program
from ..types import BitsT, EnumT, GradedT, IntT, ThetaT, TwoWireT, Type, VectorT
from .layout import Layout
from .names import c_string

_MAIN = r"""
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "@X@.h"

#define MAX_LINE 65536

/* value formats: 0 integer, 1 bits (binary digits), 2 label table */
typedef struct { const char *name; int fmt; int width; int64_t lo, hi; const char *const *labels; int n_labels; } fmt_t;

@TABLES@

static void fail(int status, long line, const char *msg, const char *what)
{
    if (line > 0) fprintf(stderr, "stdin:%ld: error: %s%s%s\n", line, msg, what ? ": " : "", what ? what : "");
    else fprintf(stderr, "error: %s%s%s\n", msg, what ? ": " : "", what ? what : "");
    exit(status);
}

static char *trim(char *s)
{
    char *e;
    while (*s == ' ' || *s == '\t') s++;
    e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '\n')) *--e = 0;
    return s;
}

/* Python's int(s, 0) for the forms stimuli use (sign, 0x/0o/0b, `_`), or binary for bits. */
static int parse_int(const char *cell, int binary, int64_t *out)
{
    char buf[256];
    size_t n = 0;
    const char *c;
    int neg = 0, base = 10, digits = 0;
    uint64_t v = 0;
    for (c = cell; *c; c++) {
        if (*c == '_') continue;
        if (n + 1 >= sizeof buf) return 0;
        buf[n++] = *c;
    }
    buf[n] = 0;
    c = buf;
    if (binary && n > 0 && strspn(buf, "01") == n) base = 2;
    else {
        if (*c == '+' || *c == '-') neg = (*c++ == '-');
        if (c[0] == '0' && (c[1] == 'x' || c[1] == 'X')) { base = 16; c += 2; }
        else if (c[0] == '0' && (c[1] == 'o' || c[1] == 'O')) { base = 8; c += 2; }
        else if (c[0] == '0' && (c[1] == 'b' || c[1] == 'B')) { base = 2; c += 2; }
        else if (c[0] == '0' && c[1] != 0 && strspn(c, "0") != strlen(c)) return 0; /* 007 */
    }
    for (; *c; c++) {
        int d;
        if (*c >= '0' && *c <= '9') d = *c - '0';
        else if (*c >= 'a' && *c <= 'f') d = *c - 'a' + 10;
        else if (*c >= 'A' && *c <= 'F') d = *c - 'A' + 10;
        else return 0;
        if (d >= base) return 0;
        if (v > (UINT64_C(1) << 62) / (uint64_t)base) return 0; /* far out of any range */
        v = v * (uint64_t)base + (uint64_t)d;
        digits++;
    }
    if (!digits) return 0;
    *out = neg ? -(int64_t)v : (int64_t)v;
    return 1;
}

static void print_value(int64_t v, const fmt_t *f)
{
    if (f->fmt == 2 && v >= 0 && v < f->n_labels) { fputs(f->labels[v], stdout); return; }
    if (f->fmt == 3) { /* a graded dual bundle: the two unary counts, L:R (width = one count's bits) */
        printf("%" PRId64 ":%" PRId64, v >> f->width, v & ((INT64_C(1) << f->width) - 1));
        return;
    }
    if (f->fmt == 5) { /* a theta-space pattern: its n_labels cells of width bits, heading 0 first, by '/' */
        int j;
        for (j = 0; j < f->n_labels; j++)
            printf("%s%" PRId64, j ? "/" : "", (v >> (j * f->width)) & ((INT64_C(1) << f->width) - 1));
        return;
    }
    if (f->fmt == 4) { /* a vector command: magnitude@heading (width = the heading's bits) */
        printf("%" PRId64 "@%" PRId64, v >> f->width, v & ((INT64_C(1) << f->width) - 1));
        return;
    }
    if (f->fmt == 1 && v >= 0) {
        int i, w = f->width;
        while (w < 64 && (v >> w) != 0) w++;
        for (i = w - 1; i >= 0; i--) putchar(((v >> i) & 1) ? '1' : '0');
        return;
    }
    printf("%" PRId64, v);
}

static int trace = 0;

static void emit_row(uint64_t t, const @X@_state *s, const @X@_outputs *out)
{
    printf("%" PRIu64, t);
    if (trace) {
        @TRACE_ROW@
    } else {
        @OUT_ROW@
    }
    putchar('\n');
}

int main(int argc, char **argv)
{
    static char line[MAX_LINE];
    @X@_state s;
    @X@_inputs in;
    @X@_outputs out;
    int col_of[N_FIELDS_MAX + 1]; /* header column -> sensor field (-1: tick) */
    int n_cols = 0, i, have_row = 0;
    long lineno = 0;
    int64_t last_tick = -1, limit = -1;
    uint64_t t = 0;

    @X@_reset(&s);
    memset(&in, 0, sizeof in);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--trace")) trace = 1;
        else if (!strcmp(a, "--ticks") && i + 1 < argc) {
            if (!parse_int(argv[++i], 0, &limit) || limit < 0) fail(2, 0, "--ticks needs a non-negative integer", argv[i]);
        } else if ((!strcmp(a, "--kill") || !strcmp(a, "--disable-level")) && i + 1 < argc) {
            if (!set_enable(&s.params, argv[++i], a[2] == 'k')) fail(2, 0, a[2] == 'k' ? "no such module" : "no such level", argv[i]);
        } else if (!strcmp(a, "-P") && i + 1 < argc) {
            char *eq = strchr(argv[++i], '=');
            int64_t v;
            if (!eq || !parse_int(eq + 1, 0, &v)) fail(2, 0, "-P needs NAME=INTEGER", argv[i]);
            *eq = 0;
            if (!set_param(&s.params, argv[i], v)) fail(2, 0, "no such parameter", argv[i]);
        } else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(USAGE, stdout);
            return 0;
        } else fail(2, 0, "unknown argument (try --help)", a);
    }
    while (fgets(line, sizeof line, stdin)) {
        char *cell, *rest;
        int64_t tick = 0;
        int k = 0;
        lineno++;
        if (!strchr(line, '\n') && !feof(stdin)) fail(1, lineno, "line too long", NULL);
        if (strchr(line, '"')) fail(1, lineno, "quoted CSV cells are not supported", NULL);
        if (lineno == 1) {
            for (rest = line; rest; k++) {
                cell = rest;
                rest = strchr(rest, ',');
                if (rest) *rest++ = 0;
                cell = trim(cell);
                if (k == 0) {
                    if (strcmp(cell, "tick")) fail(1, lineno, "the first column must be 'tick'", cell);
                    col_of[0] = -1;
                    continue;
                }
                if (k > N_FIELDS_MAX) fail(1, lineno, "too many columns", NULL);
                col_of[k] = field_index(cell);
                if (col_of[k] < 0) fail(1, lineno, NOT_A_FIELD, cell);
                for (i = 1; i < k; i++)
                    if (col_of[i] == col_of[k]) fail(1, lineno, "column appears twice", cell);
            }
            n_cols = k;
            if (!trace) fputs(OUT_HEADER, stdout);
            else for (const char *const *hp = TRACE_HEADER; *hp; hp++) fputs(*hp, stdout);
            continue;
        }
        if (!strlen(trim(line)) || strspn(line, ", \t\r\n") == strlen(line)) continue;
        for (rest = line; rest; k++) {
            cell = rest;
            rest = strchr(rest, ',');
            if (rest) *rest++ = 0;
            cell = trim(cell);
            if (k >= n_cols) fail(1, lineno, "row has more cells than the header", NULL);
            if (k == 0) {
                if (!parse_int(cell, 0, &tick)) fail(1, lineno, "tick is not an integer", cell);
                if (tick <= last_tick) fail(1, lineno, "tick is not after the previous row's tick", cell);
                for (; (int64_t)t < tick && (limit < 0 || (int64_t)t < limit); t++) {
                    @X@_step(&s, &in, &out);
                    emit_row(t, &s, &out);
                }
                last_tick = tick;
                have_row = 1;
                continue;
            }
            if (*cell) {
                const fmt_t *f = &FIELDS[col_of[k]];
                int64_t v;
                if (!parse_int(cell, f->fmt == 1, &v)) fail(1, lineno, "not an integer (write 5, -3, 0x1f or 0b0101)", cell);
                if (v < f->lo || v > f->hi) fail(1, lineno, "value out of range", cell);
                set_input(&in, col_of[k], v);
            }
        }
        if (k < n_cols) fail(1, lineno, "row has fewer cells than the header", NULL);
    }
    if (ferror(stdin)) fail(1, 0, "cannot read stdin", strerror(errno));
    if (n_cols == 0) fail(1, 1, "empty CSV stimulus (the first row is a header: tick,SENSOR,...)", NULL);
    if (!have_row) fail(1, lineno, "the stimulus has a header but no rows", NULL);
    if (limit < 0) limit = have_row ? last_tick + 1 : 0;
    for (; (int64_t)t < limit; t++) {
        @X@_step(&s, &in, &out);
        emit_row(t, &s, &out);
    }
    return fflush(stdout) == 0 ? 0 : 1;
}
"""


def _fmt(t: Type) -> tuple[int, int, int, int, list[str]]:
    """(format, width, lo, hi, labels) of a value as runtime/trace formats it (types.fmt_value)."""
    if isinstance(t, EnumT):
        return 2, t.width, 0, (1 << t.width) - 1, list(t.labels)
    if isinstance(t, TwoWireT):
        hi, lo = t.wires
        return 2, 2, 0, 3, ["none", lo, hi, "stay"]
    if isinstance(t, BitsT):
        return 1, t.width, 0, (1 << t.width) - 1, []
    if isinstance(t, GradedT) and t.wires:  # printed L:R; read as the raw counts (interface_of)
        return 3, t.frac + 1, 0, (1 << t.width) - 1, []
    if isinstance(t, ThetaT):  # printed cell/cell/...; read as the raw packed cells
        return 5, t.cell_bits, 0, (1 << t.width) - 1, []
    if isinstance(t, VectorT):  # printed magnitude@heading; read as the raw value m << 16 | k
        return 4, 16, 0, (1 << 32) - 1, []
    if isinstance(t, IntT) and t.signed:
        return 0, t.width, -(1 << (t.width - 1)), (1 << (t.width - 1)) - 1, []
    return 0, t.width, 0, (1 << t.width) - 1, []


def _table(name: str, entries: list[tuple[str, Type]]) -> list[str]:
    o = []
    for k, (n, t) in enumerate(entries):
        _, _, _, _, labels = _fmt(t)
        if labels:
            o.append(f"static const char *const {name}_labels{k}[] = {{{', '.join(c_string(l) for l in labels)}}};")
    rows = []
    for k, (n, t) in enumerate(entries):
        f, w, lo, hi, labels = _fmt(t)
        lab = f"{name}_labels{k}" if labels else "NULL"
        count = t.heads if isinstance(t, ThetaT) else len(labels)  # a pattern's cells
        rows.append(f"    {{{c_string(n)}, {f}, {w}, INT64_C({lo}), INT64_C({hi}), {lab}, {count}}},")
    o.append(f"static const fmt_t {name}[] = {{\n" + "\n".join(rows or ['    {"", 0, 0, 0, 0, NULL, 0},']) + "\n};")
    return o


def main_c(prog: Program, L: Layout) -> str:
    X = L.prefix
    fields = [(f, t) for f, _, t in prog.inputs]
    acts = [(a, t) for a, _, t in prog.outputs]
    cols = [(c.name, c.type) for c in prog.columns]
    t: list[str] = []
    t.append(f"#define N_FIELDS_MAX {max(len(fields), 1)}")
    t += _table("FIELDS", fields) + _table("ACTS", acts) + _table("COLS", cols)
    t.append(f"static const char OUT_HEADER[] = {c_string('tick,' + ','.join(a for a, _ in acts) + chr(10))};")
    header = 'tick,' + ','.join(n for n, _ in cols) + chr(10)  # in pieces: C99 promises 4095 characters a literal
    pieces = ", ".join(c_string(header[i:i + 2000]) for i in range(0, len(header), 2000))
    t.append(f"static const char *const TRACE_HEADER[] = {{{pieces}, NULL}};")
    usage = (f"usage: {prog.name} [--trace] [--ticks N] [--kill MODULE]... [--disable-level LEVEL]... [-P NAME=VALUE]... < stimulus.csv\n"
             "stdin: tick,SENSOR,... rows (as simulate --stimulus FILE.csv); stdout: tick,ACTUATOR,... rows "
             "(every wire with --trace)\n")
    t.append(f"static const char NOT_A_FIELD[] = {c_string(f'not a sensor field of {prog.name}')};")
    t.append(f"static const char USAGE[] = {c_string(usage)};")
    t.append("static int field_index(const char *name)\n{")
    for k, (f, _) in enumerate(fields):
        t.append(f"    if (!strcmp(name, {c_string(f)})) return {k};")
    t.append("    (void)name;\n    return -1;\n}")
    t.append(f"static void set_input({X}_inputs *in, int k, int64_t v)\n{{\n    switch (k) {{")
    for k, (_, m) in enumerate(L.inputs):
        t.append(f"    case {k}: in->{m} = v; break;")
    t.append("    default: (void)in; (void)v; break;\n    }\n}")
    t.append(f"static int set_param({X}_params *p, const char *name, int64_t v)\n{{")
    for n, m, _ in L.params:
        t.append(f"    if (!strcmp(name, {c_string(n)})) {{ p->{m} = v; return 1; }}")
    t.append("    (void)p; (void)name; (void)v;\n    return 0;\n}")
    t.append(f"static int set_enable({X}_params *p, const char *name, int module)\n{{\n    int found = 0;")
    for mod, m, level in L.enables:
        cond = f"(module && !strcmp(name, {c_string(mod)}))"
        if level:
            cond += f" || (!module && !strcmp(name, {c_string(level)}))"
        t.append(f"    if ({cond}) {{ p->{m} = false; found = 1; }}")
    t.append("    (void)p; (void)name; (void)module;\n    return found;\n}")
    trace_row = []
    present = dict(L.wire_present)
    for i, m in enumerate(L.wire_values):
        if i in present:
            trace_row.append(f"putchar(','); if (s->wires.{present[i]}) print_value(s->wires.{m}, &COLS[{i}]);")
        else:
            trace_row.append(f"putchar(','); print_value(s->wires.{m}, &COLS[{i}]);")
    out_row = [f"putchar(','); print_value(out->{m}, &ACTS[{k}]);" for k, (_, m) in enumerate(L.outputs)]
    text = _MAIN.replace("@TABLES@", "\n".join(t))
    text = text.replace("@TRACE_ROW@", "\n        ".join(trace_row) or "(void)s;")
    text = text.replace("@OUT_ROW@", "\n        ".join(out_row) or "(void)out;")
    return text.replace("@X@", X)
