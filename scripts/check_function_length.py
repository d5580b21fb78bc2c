#!/usr/bin/env python3
"""Check that no function of dem/ or calibration/ is longer than MAX lines.

Issue 19 item 4: no function in dem/ or calibration/ exceeds ~150 lines
(signature to closing brace, comments and blank lines included). Lambdas and
local classes count as part of the function that holds them. The C++ is read
as text: comments, string and character literals (also raw strings) are
blanked out, then a `{` whose preceding text ends like a function head
(`...) const`, `...) -> T`, a constructor's `...) : a_(x)`) opens a function
when it stands at namespace or class scope.

Usage: scripts/check_function_length.py [--max N] [SOURCE_ROOT]
Prints one line per function over the limit, longest first; exit 0: none,
1: some.
"""
import pathlib
import re
import sys

FOLDERS = ("dem", "calibration")
SUFFIXES = (".cpp", ".hpp", ".h", ".cc")


def blank_literals(src):
    """Comments and literals as spaces, newlines kept (line numbers hold)."""
    out, i, n = [], 0, len(src)
    blank = lambda s: re.sub(r"[^\n]", " ", s)
    while i < n:
        if src.startswith("//", i):
            j = src.find("\n", i)
            j = n if j < 0 else j
        elif src.startswith("/*", i):
            j = src.find("*/", i + 2)
            j = n if j < 0 else j + 2
        elif src.startswith('R"', i) and (i == 0 or not (src[i - 1].isalnum() or src[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', src[i:])
            if not m:
                out.append(src[i])
                i += 1
                continue
            end = ")" + m.group(1) + '"'
            j = src.find(end, i)
            j = n if j < 0 else j + len(end)
        elif src[i] in "\"'" and not (src[i] == "'" and i > 0 and src[i - 1].isalnum()):
            # (a ' after a digit or letter is a digit separator: 1'000)
            j = i + 1
            while j < n and src[j] != src[i] and src[j] != "\n":
                j += 2 if src[j] == "\\" else 1
            j += 1
        else:
            out.append(src[i])
            i += 1
            continue
        out.append(blank(src[i:j]))
        i = j
    return "".join(out)


HEAD_OF_FUNCTION = re.compile(r"\)\s*(const|noexcept|override|final|mutable|&|->[^{;]*|:[^{;]*|\s)*$")


def long_functions(path, limit):
    s = blank_literals(path.read_text(errors="replace"))
    stack, last, found = [], 0, []  # stack of (kind, first line, name)
    for i, c in enumerate(s):
        if c == "{":
            head = " ".join(s[last:i].split())
            kind = "block"
            if all(k in ("namespace", "class") for k, _, _ in stack):
                if "(" not in head and re.search(r"\bnamespace\b", head):
                    kind = "namespace"
                elif "(" not in head and re.search(r"\b(class|struct|union|enum)\b", head):
                    kind = "class"
                elif HEAD_OF_FUNCTION.search(head) and not head.endswith("="):
                    kind = "function"
            if kind == "function":
                start = last + len(s[last:i]) - len(s[last:i].lstrip())
                names = re.findall(r"([~\w:]+)\s*\(", head)
                stack.append((kind, s.count("\n", 0, start) + 1, names[0] if names else "?"))
            else:
                stack.append((kind, 0, ""))
            last = i + 1
        elif c == "}":
            if stack:
                kind, first, name = stack.pop()
                if kind == "function":
                    end = s.count("\n", 0, i) + 1
                    if end - first + 1 > limit:
                        found.append((end - first + 1, first, end, name))
            last = i + 1
        elif c == ";":
            last = i + 1
    return found


def main(argv):
    limit = 150
    if len(argv) >= 2 and argv[0] == "--max":
        limit = int(argv[1])
        argv = argv[2:]
    root = pathlib.Path(argv[0] if argv else pathlib.Path(__file__).resolve().parent.parent)
    rows = []
    for folder in FOLDERS:
        for p in sorted((root / folder).rglob("*")):
            rel = p.relative_to(root)
            if p.suffix in SUFFIXES and p.is_file() and not any(q.startswith("build") for q in rel.parts):
                for n, first, end, name in long_functions(p, limit):
                    rows.append((n, f"{rel}:{first}-{end}", name))
    for n, where, name in sorted(rows, reverse=True):
        print(f"{where}: {name} is {n} lines (at most {limit})")
    print(f"check_function_length: {len(rows)} function(s) over {limit} lines")
    return 1 if rows else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
