#!/usr/bin/env python3
"""The roofline of generated functions: each one's arithmetic instructions, its critical path and
the time the machine's floating-point throughput allows, from the generated Rust alone.

    python3 benches/scripts/roofline.py FILE.rs [FUNCTION ...] [--ghz 3.5]

FILE.rs is the output of `denavit generate`; without FUNCTION names, every dynamics function the
CasADi comparison times (inverse_dynamics, mass_matrix, gravity, coriolis_vector,
__inverse_dynamics_derivatives, __mass_matrix_and_bias) that the file has. Per function it prints:

- instructions: arithmetic ones as emitted, a fused multiply-add, a multiplication, an addition
  or subtraction, and a 4-lane vector operation (`Self::__l*`) each counting one;
- fma pipes: of those, the multiplications and multiply-adds (scalar or vector), plus the 23 of
  each `__sin_cos`/`__sin_cos4` (or `_in`) call's kernel: the work of the two FMA pipes (Zen 3
  to 5 add on two pipes of their own), what binds a long straight-line function;
- path: the longest chain of dependent operations through the `let` statements, in cycles, with
  the latencies of a Zen 5 core as `benches/scripts/clock.sh` measures them (multiply-add 4,
  multiplication 3, addition 2, negation 1, a lane packed or read 3 to 4, a sine and cosine of
  one angle 37 (the critical path of the generated `__sin_cos`), of four 40);
- floor: the largest of the path, the FMA pipes' work over 2 per cycle and the instructions
  over 4 (four floating-point pipes), in cycles and in ns at --ghz (default 3.5: this VM's
  clock as `clock.sh` measures it with a chain of dependent integer additions, 1 cycle each,
  between 3.4 and 4.2 GHz from one hour to the next on 2026-12-24; until stop 39 the default
  was 3.17, from a chain of floating-point additions taken to be 3 cycles each, which on Zen 5
  are 2).

The measured time goes beside it (`ab_runtime.sh`, `../shared/bench/speed_all.sh`): the distance
between the two is what spills, stores, constant loads and the front end cost. A static model:
it assumes an unbounded out-of-order window, so a long function's path is a lower bound.
"""
import re
import sys

LATENCY = {'fma': 4, 'mul': 3, 'add': 2, 'neg': 1, 'pack': 4, 'lane': 3, 'sin_cos': 37, 'sin_cos4': 40,
           'check': 0}
# The kernel's multiplications and multiply-adds (reduction 3, powers of r 3, the two
# polynomials 14, r·z, sin and cos 3): the same vector instructions for one lane or four.
SIN_COS_FMA_PIPES = 23
CALLS = {
    '__fma': ('fma', False), '__lfma': ('fma', True), '__lvfma': ('fma', True), '__lvfnma': ('fma', True),
    '__lmul': ('mul', True), '__lvmul': ('mul', True), '__ladd': ('add', True), '__lsub': ('add', True),
    '__lneg': ('neg', True), '__lanes': ('pack', True), '__lane': ('lane', True), '__lsplat': ('lane', True),
    '__sin_cos': ('sin_cos', False), '__sin_cos4': ('sin_cos4', False),
    '__sin_cos_in': ('sin_cos', False), '__sin_cos4_in': ('sin_cos4', False),
    '__trig_within': ('check', False),  # the range check of all angles: a branch, not arithmetic
}
TOKEN = re.compile(r'\s*(::|[A-Za-z_][A-Za-z0-9_]*|\d+\.\d+(?:e-?\d+)?|\d+|[-+*/(),;=\[\]<>{}:.&!|^#?@$%~\'"])')
DEFAULT = ['inverse_dynamics', 'mass_matrix', 'gravity', 'coriolis_vector',
           '__inverse_dynamics_derivatives', '__mass_matrix_and_bias']


def body_of(src, name):
    """The tokens of function `name`'s body, or None."""
    m = re.search(r'\bfn ' + re.escape(name) + r'\s*[(<]', src)
    if not m:
        return None
    start = src.index('{', src.index(')', m.end()))
    depth = 0
    for k in range(start, len(src)):
        if src[k] == '{':
            depth += 1
        elif src[k] == '}':
            depth -= 1
            if depth == 0:
                return TOKEN.findall(src[start + 1:k])
    return None


class Analysis:
    def __init__(self, toks):
        self.toks, self.pos = toks, 0
        self.ready = {}  # value name -> cycle its value is ready
        self.counts = {'scalar': 0, 'vector': 0, 'fma_pipes': 0}

    def peek(self):
        return self.toks[self.pos] if self.pos < len(self.toks) else None

    def take(self):
        t = self.toks[self.pos]
        self.pos += 1
        return t

    def op(self, kind, vector, *inputs):
        if kind not in ('sin_cos', 'sin_cos4', 'check'):
            self.counts['vector' if vector else 'scalar'] += 1
        self.counts['fma_pipes'] += {'fma': 1, 'mul': 1, 'sin_cos': SIN_COS_FMA_PIPES,
                                     'sin_cos4': SIN_COS_FMA_PIPES}.get(kind, 0)
        return max(inputs, default=0) + LATENCY[kind]

    def primary(self):
        t = self.take()
        if t == '(':
            vals = [self.expr()]
            while self.peek() == ',':
                self.take()
                if self.peek() != ')':
                    vals.append(self.expr())
            self.take()
            return max(vals)
        if t == '-':
            return self.primary()  # folded into the operation that reads it
        if t == '[':
            vals = []
            while self.peek() not in (']', None):
                vals.append(self.expr())
                if self.peek() == ',':
                    self.take()
            self.take()
            return max(vals, default=0)
        if t == 'Self' and self.peek() == '::':
            self.take()
            name = self.take()
            if self.peek() == '::':  # a turbofish
                while self.take() != '>':
                    pass
            self.take()  # (
            args = []
            while self.peek() not in (')', None):
                args.append(self.expr())
                if self.peek() == ',':
                    self.take()
            self.take()
            kind, vector = CALLS.get(name, ('add', False))
            return self.op(kind, vector, *args)
        if t == 'self':
            self.take()
            self.take()
            return 0
        if re.match(r'[A-Za-z_]', t):
            v = self.ready.get(t, 0)
            while self.peek() == '[':  # q[3], m[(1, 2)]
                while self.take() != ']':
                    pass
            return v
        return 0  # a literal

    def term(self):
        v = self.primary()
        while self.peek() in ('*', '/'):
            self.take()
            v = self.op('mul', False, v, self.primary())
        return v

    def expr(self):
        v = self.term()
        while self.peek() in ('+', '-'):
            self.take()
            v = self.op('add', False, v, self.term())
        return v

    def run(self):
        path = 0
        while self.peek() is not None:
            t = self.take()
            if t == 'let':
                names = []
                while self.peek() != '=':
                    n = self.take()
                    if re.match(r'[A-Za-z_]', n) and n not in ('mut', '_'):
                        names.append(n)
                self.take()
                try:
                    v = self.expr()
                except (IndexError, KeyError):
                    v = 0
                for n in names:
                    self.ready[n] = v
                path = max(path, v)
            elif t == '=' and self.peek() != '=':  # a store: m[(i, j)] = value
                try:
                    path = max(path, self.expr())
                except (IndexError, KeyError):
                    pass
        return path


def main(argv):
    ghz = 3.5
    if '--ghz' in argv:
        k = argv.index('--ghz')
        ghz = float(argv[k + 1])
        argv = argv[:k] + argv[k + 2:]
    if not argv:
        sys.exit(__doc__)
    src = open(argv[0]).read()
    names = argv[1:] or [n for n in DEFAULT if body_of(src, n) is not None]
    print(f"{'function':34} {'instructions':>12} {'fma pipes':>9} {'path':>6} {'floor':>7} {'floor ns':>9}")
    for name in names:
        toks = body_of(src, name)
        if toks is None:
            print(f"{name:34} (not in the file)")
            continue
        a = Analysis(toks)
        path = a.run()
        n = a.counts['scalar'] + a.counts['vector']
        pipes = a.counts['fma_pipes']
        floor = max(path, pipes / 2, n / 4)
        label = f"{n}" + (f" ({a.counts['vector']} vector)" if a.counts['vector'] else "")
        print(f"{name:34} {label:>12} {pipes:>9} {path:>6} {floor:>7.0f} {floor / ghz:>9.1f}")


if __name__ == '__main__':
    main(sys.argv[1:])
