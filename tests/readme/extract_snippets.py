#!/usr/bin/env python3
"""Copies the README's C and C++ snippets out, exactly as printed, for tests/readme to compile.

    python3 extract_snippets.py README.md OUT_DIR

Every ```cpp and ```c block of the README must be one of the snippets below, found by a line
it contains; each is written to OUT_DIR/NAME.inc (rewritten only when it changed, so a build
recompiles only after the README does). A block that is none of them, or a snippet the README
no longer has, is an error naming the README's line: a snippet no test compiles would go stale.
"""
import pathlib
import re
import sys

# name -> (fence language, a line fragment only that snippet has)
SNIPPETS = {
    "net": ("cpp", "netsketch::NET<netsketch::Offset<float>> net("),
    "hierarchy": ("cpp", "HierarchicalTransfer<DisplacementLevel<float>, ComponentRefinementLevel"),
    "qp": ("cpp", "netsketch::SimplexQP<double> qp(k);"),
    "c_api": ("c", "netsketch_performer_step(p, frames_xy"),
}
FENCE = re.compile(r"^```(\w*)\s*$")


def blocks(text):
    """(language, first line number of the code, code) for every fenced block."""
    found, language, start, lines = [], None, 0, []
    for number, line in enumerate(text.splitlines(), start=1):
        match = FENCE.match(line)
        if language is None and match and match.group(1):
            language, start, lines = match.group(1), number + 1, []
        elif language is not None and line.strip() == "```":
            found.append((language, start, "\n".join(lines) + "\n"))
            language = None
        elif language is not None:
            lines.append(line)
    return found


def main(argv):
    if len(argv) != 3:
        print("usage: extract_snippets.py README.md OUT_DIR", file=sys.stderr)
        return 2
    readme, out = pathlib.Path(argv[1]), pathlib.Path(argv[2])
    text = readme.read_text(encoding="utf-8")
    out.mkdir(parents=True, exist_ok=True)
    seen, errors = {}, []
    for language, line, code in blocks(text):
        if language not in ("cpp", "c"):
            continue
        names = [n for n, (lang, mark) in SNIPPETS.items() if lang == language and mark in code]
        if len(names) != 1:
            errors.append(f"{readme}:{line}: a ```{language} block that tests/readme does not know "
                          f"(expected exactly one of the marks in extract_snippets.py, matched {names})")
            continue
        if names[0] in seen:
            errors.append(f"{readme}:{line}: a second '{names[0]}' snippet (the first at line {seen[names[0]]})")
            continue
        seen[names[0]] = line
        target = out / f"{names[0]}.inc"
        body = f'#line {line} "{readme.as_posix()}"\n' + code
        if not target.is_file() or target.read_text(encoding="utf-8") != body:
            target.write_text(body, encoding="utf-8")
    for name, (language, mark) in SNIPPETS.items():
        if name not in seen:
            errors.append(f"{readme}: no ```{language} block with '{mark}' (the '{name}' snippet): "
                          "update tests/readme when a snippet goes")
    for e in errors:
        print(e, file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
