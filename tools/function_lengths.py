#!/usr/bin/env python3
"""Lists C++ function bodies longer than a limit (style.md §3, issue 14 item 6).

Usage: tools/function_lengths.py [--limit N] PATH...
A function is a definition whose body starts at `{` ending a signature line
at namespace or class level and ends at the matching `}`. Brace counting skips
strings, characters and comments. Prints `LINES FILE:LINE NAME`, longest
first; exits 1 when any exceeds the limit, unless the function is preceded by
a comment containing `long-function-ok:` (procedural tables, with the reason).
"""
import argparse
import re
import sys
from pathlib import Path

# The return type is optional: constructors have none.
SIG = re.compile(r'^\s{0,2}(?:[A-Za-z_~][\w:<>,\s\*&~\[\]]*?\b)?([A-Za-z_~][\w:~]*)\s*\(.*')


def strip(text):
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith('//', i):
            j = text.find('\n', i)
            j = n if j < 0 else j
            out.append(' ' * (j - i)); i = j
        elif text.startswith('/*', i):
            j = text.find('*/', i + 2); j = n if j < 0 else j + 2
            out.append(re.sub(r'[^\n]', ' ', text[i:j])); i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(')' + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r'[^\n]', ' ', text[i:j])); i = j
        elif c in '"\'':
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == '\\' else 1
            out.append(c + ' ' * (j - i - 1) + c); i = j + 1
        else:
            out.append(c); i += 1
    return ''.join(out)


def functions(path):
    raw = path.read_text(errors='replace')
    lines = strip(raw).split('\n')
    raw_lines = raw.split('\n')
    depth, i, found = 0, 0, []
    scope = []  # 'ns' or 'fn' or 'other' per open brace
    while i < len(lines):
        line = lines[i]
        in_fn = 'fn' in scope
        for k, ch in enumerate(line):
            if ch == '{':
                kind = 'other'
                if not in_fn:
                    head = ' '.join(l.strip() for l in lines[max(0, i - 6):i + 1])
                    head = head[:head.rfind('{')] if '{' in head else head
                    # Only the statement this brace opens: earlier lines' `==`
                    # or ternaries must not read as a lambda or a signature.
                    head = re.split(r'[;}]', head)[-1]
                    if re.search(r'\b(namespace|class|struct|enum|union)\b[^;()]*$', head) or head.rstrip().endswith('extern "C"'):
                        kind = 'ns'
                    elif re.search(r'\)\s*(const)?\s*(override)?\s*(noexcept)?\s*(->\s*[\w:<>]+)?\s*(:.*)?$', head) and not re.search(r'=\s*\[[^\]]*\]\s*(\([^)]*\))?\s*(mutable\s*)?(->\s*[\w:<>]+\s*)?$', head):
                        kind = 'fn'
                        j = i
                        while j > 0 and not SIG.match(lines[j]):
                            j -= 1
                        m = SIG.match(lines[j])
                        found.append([m.group(1) if m else '?', j + 1, None])
                        in_fn = True
                scope.append(kind)
            elif ch == '}':
                if scope:
                    kind = scope.pop()
                    if kind == 'fn' and 'fn' not in scope:
                        found[-1][2] = i + 1
                        in_fn = False
        i += 1
    result = []
    for name, start, end in found:
        if end is None:
            continue
        ok = any('long-function-ok:' in raw_lines[k] for k in range(max(0, start - 4), start))
        result.append((end - start + 1, name, start, ok))
    return result


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--limit', type=int, default=80)
    ap.add_argument('--top', type=int, default=0, help='print the N longest (no failure)')
    ap.add_argument('paths', nargs='+')
    args = ap.parse_args()
    rows = []
    for p in args.paths:
        for f in sorted(Path(p).rglob('*.cc')) if Path(p).is_dir() else [Path(p)]:
            for n, name, start, ok in functions(f):
                rows.append((n, f'{f}:{start}', name, ok))
    rows.sort(reverse=True)
    if args.top:
        for n, where, name, ok in rows[:args.top]:
            print(f'{n:5d} {where} {name}{" (allowed)" if ok else ""}')
        return 0
    bad = [r for r in rows if r[0] > args.limit and not r[3]]
    for n, where, name, ok in bad:
        print(f'{n:5d} {where} {name}')
    print(f'function_lengths: {len(bad)} over {args.limit} lines, longest {rows[0][0] if rows else 0}', file=sys.stderr)
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
