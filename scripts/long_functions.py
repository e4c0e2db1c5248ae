#!/usr/bin/env python3
"""Lists the C++ functions longer than a limit (default 100 lines), longest first.

Usage: scripts/long_functions.py [--limit N] [--check] [DIR...]   (default: core/src plugins cli capi)
--check: exit 1 when it lists any (ctest lint.function_length runs it so).

A function is a brace block opened at namespace or class scope after a ')' (its lambdas and
local classes count as its lines); its length runs from the line of its name to its closing
brace. Reads text only: comments, strings and character literals are blanked first.
"""
import argparse
import os
import re
import sys

SCOPE_WORDS = ("namespace", "class", "struct", "union", "enum", "extern")


def blank(text):
    # Comments, string and character literals -> spaces (newlines kept, so line numbers hold).
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == 'R' and text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    text = blank(open(path, encoding="utf-8", errors="replace").read())
    # Preprocessor lines (macro bodies) are not functions.
    text = re.sub(r"^[ \t]*#.*(?:\\\n.*)*", lambda m: re.sub(r"[^\n]", " ", m.group(0)), text, flags=re.M)
    stack = []  # per open brace: 'scope', 'function' or 'block'
    found = []
    head_start = 0  # where the text before the current brace starts (after the last ; { })
    for i, c in enumerate(text):
        if c == "{":
            head = text[head_start:i]
            words = head.split()
            in_scope = all(s[0] == "scope" for s in stack)
            if in_scope and any(w in SCOPE_WORDS or w.startswith(SCOPE_WORDS) for w in words[:3]) and ")" not in head:
                stack.append(("scope", 0, ""))
            elif in_scope and re.search(r"\)\s*(const|noexcept|override|final|mutable|->[^{]*|__attribute__\S*|\s)*$", head) \
                    and not re.search(r"=\s*$", head):
                bare = re.sub(r"__attribute__\s*\(\(.*?\)\)", " ", head)
                name = re.search(r"([~\w:<>]+)\s*\(", bare)
                first = head_start + len(head) - len(head.lstrip())
                stack.append(("function", text.count("\n", 0, first) + 1, name.group(1) if name else "?"))
            else:
                stack.append(("block", 0, ""))
            head_start = i + 1
        elif c == "}":
            if stack:
                kind, line, name = stack.pop()
                if kind == "function":
                    found.append((text.count("\n", 0, i) + 1 - line + 1, line, name))
            head_start = i + 1
        elif c == ";":
            head_start = i + 1
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limit", type=int, default=100)
    ap.add_argument("--check", action="store_true", help="exit 1 when any function is longer")
    ap.add_argument("dirs", nargs="*", default=["core/src", "plugins", "cli", "capi"])
    args = ap.parse_args()
    rows = []
    for d in args.dirs:
        for root, _, files in os.walk(d):
            for f in files:
                if f.endswith((".cpp", ".h", ".hpp", ".cc")):
                    p = os.path.join(root, f)
                    rows += [(n, p, line, name) for n, line, name in functions(p) if n > args.limit]
    for n, p, line, name in sorted(rows, reverse=True):
        print(f"{n:5d}  {p}:{line}  {name}")
    if args.check and rows:
        print(f"long_functions.py: {len(rows)} function(s) over {args.limit} lines: split them along their phases")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
