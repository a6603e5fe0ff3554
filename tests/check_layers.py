#!/usr/bin/env python3
"""The library's layers include one way only (docs/design.md, "Layers and data flow").

    python3 tests/check_layers.py INCLUDE_DIR          checks include/netsketch
    python3 tests/check_layers.py --self-test INCLUDE_DIR
                                                       also shows that a wrong-way include,
                                                       added on purpose to a copy, is caught

The layers, lowest first: the base headers (config, status, errors), core, deformation, model,
pipeline, the umbrella netsketch.hpp (everything but io: readers stay out of it), io. A header
may include its own layer and those below it, always as <netsketch/...> (never a relative
path); detail/ holds helpers any layer may use, and may itself use only the base, core and
detail. Reading and writing files is io's job: <fstream> and <filesystem> appear only in io/
and in detail headers only io includes (text_io.hpp, io's shared reader, and the detail headers
that include it). The umbrella includes every header of base, core, deformation, model and
pipeline, so that "the whole API but io" stays true as headers are added. Each finding names
the file, the line and the rule, and the exit status is 1 when there is any.
"""
import pathlib
import re
import shutil
import sys
import tempfile

RANKS = {"base": 0, "core": 1, "deformation": 2, "model": 3, "pipeline": 4, "umbrella": 5, "io": 6}
BASE = {"config.hpp", "status.hpp", "errors.hpp"}
DETAIL_MAY_USE = {"base", "core", "detail"}
FILE_ACCESS = re.compile(r"^\s*#\s*include\s*<(fstream|filesystem)>")
OURS = re.compile(r"^\s*#\s*include\s*[<\"]netsketch/([^>\"]+)[>\"]")
RELATIVE = re.compile(r"^\s*#\s*include\s*\"([^\"]+)\"")


def io_details(root):
    """The detail headers that open files, or include one that does: io's own helpers, which only
    io (and they) may include."""
    includes, opens = {}, set()
    for path in sorted((root / "detail").glob("*.hpp")):
        relative = path.relative_to(root).as_posix()
        lines = path.read_text(encoding="utf-8").splitlines()
        includes[relative] = {m.group(1) for m in map(OURS.search, lines) if m}
        if any(FILE_ACCESS.search(line) for line in lines):
            opens.add(relative)
    grown = True
    while grown:
        grown = False
        for header, targets in includes.items():
            if header not in opens and targets & opens:
                opens.add(header)
                grown = True
    return opens


def layer_of(relative):
    """The layer of a header named relative to include/netsketch (e.g. "core/shape.hpp")."""
    parts = relative.split("/")
    if len(parts) == 1:
        if parts[0] in BASE:
            return "base"
        if parts[0] == "netsketch.hpp":
            return "umbrella"
        return None
    return parts[0] if parts[0] in RANKS or parts[0] == "detail" else None


def problems(root):
    """Every wrong-way include and misplaced file access under root (include/netsketch)."""
    found = []
    io_detail = io_details(root)
    headers = sorted(p for p in root.rglob("*") if p.suffix in (".hpp", ".h"))
    if not headers:
        return [f"{root}: no header found (expected include/netsketch)"]
    for path in headers:
        relative = path.relative_to(root).as_posix()
        own = layer_of(relative)
        if own is None:
            found.append(f"{path}: not in a known layer (expected one of {sorted(RANKS)} or detail)")
            continue
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
            where = f"{path}:{number}"
            if FILE_ACCESS.search(line) and own != "io" and relative not in io_detail:
                found.append(f"{where}: {own} opens files ({line.strip()}): only io/ reads and writes them")
            match = OURS.search(line)
            if not match:
                quoted = RELATIVE.search(line)
                if quoted:
                    found.append(f"{where}: a relative include (\"{quoted.group(1)}\"): "
                                 "include the library's headers as <netsketch/...>")
                continue
            target = match.group(1)
            theirs = layer_of(target)
            if theirs is None or not (root / target).is_file():
                found.append(f"{where}: includes netsketch/{target}, which is not a header of a known layer")
            elif target in io_detail and own != "io" and relative not in io_detail:
                found.append(f"{where}: {own} includes netsketch/{target}, which opens files: "
                             "only io/ may include it")
            elif own == "detail":
                if theirs not in DETAIL_MAY_USE:
                    found.append(f"{where}: detail/ includes {theirs} (netsketch/{target}): "
                                 f"detail may use only {sorted(DETAIL_MAY_USE)}")
            elif theirs != "detail" and RANKS[theirs] > RANKS[own]:
                found.append(f"{where}: {own} includes {theirs} (netsketch/{target}), a higher layer: "
                             f"includes go from {own} down only")
    umbrella = root / "netsketch.hpp"
    if umbrella.is_file():
        text = umbrella.read_text(encoding="utf-8")
        for path in headers:
            relative = path.relative_to(root).as_posix()
            if layer_of(relative) in ("base", "core", "deformation", "model", "pipeline") and \
                    f"<netsketch/{relative}>" not in text:
                found.append(f"{umbrella}:1: the umbrella does not include netsketch/{relative} "
                             "(it is to hold every header but io/ and detail/)")
    return found


def self_test(root):
    """A copy with one wrong-way include per rule must fail, naming the file and line."""
    cases = [("core/shape.hpp", "#include <netsketch/pipeline/performer.hpp>", "core includes pipeline"),
             ("model/net.hpp", "#include <netsketch/io/pts.hpp>", "model includes io"),
             ("netsketch.hpp", "#include <netsketch/io/track.hpp>", "umbrella includes io"),
             ("detail/report.hpp", "#include <netsketch/model/net.hpp>", "detail/ includes model"),
             ("core/layout.hpp", "#include <fstream>", "core opens files"),
             ("model/net.hpp", "#include <filesystem>", "model opens files"),
             ("pipeline/performer.hpp", "#include <netsketch/detail/text_io.hpp>", "which opens files"),
             ("core/shape.hpp", "#include \"netsketch/pipeline/performer.hpp\"", "core includes pipeline"),
             ("core/shape.hpp", "#include \"../io/pts.hpp\"", "a relative include"),
             ("core/shape.hpp", "#include <netsketch/core/no_such.hpp>", "not a header of a known layer")]
    failures = []
    for file, injected, expected in cases:
        with tempfile.TemporaryDirectory() as scratch:
            copy = pathlib.Path(scratch) / "netsketch"
            shutil.copytree(root, copy)
            target = copy / file
            if not target.is_file():
                failures.append(f"self-test: {root / file} is missing; the case '{expected}' cannot run")
                continue
            lines = target.read_text(encoding="utf-8").splitlines()
            lines.insert(1, injected)  # line 2, after the first line
            target.write_text("\n".join(lines) + "\n", encoding="utf-8")
            found = problems(copy)
            named = [p for p in found if p.startswith(f"{target}:2:") and expected in p]
            if len(found) != 1 or not named:
                failures.append(f"self-test: '{injected}' added to {file}: expected one finding "
                                f"'{expected}' at line 2, got {found}")
    # A new core header the umbrella does not include.
    with tempfile.TemporaryDirectory() as scratch:
        copy = pathlib.Path(scratch) / "netsketch"
        shutil.copytree(root, copy)
        (copy / "core" / "added_header.hpp").write_text("#pragma once\n", encoding="utf-8")
        found = problems(copy)
        if len(found) != 1 or "does not include netsketch/core/added_header.hpp" not in found[0]:
            failures.append(f"self-test: a new core header left out of the umbrella: expected one finding, got {found}")
    return failures


def main(argv):
    args = argv[1:]
    selftest = "--self-test" in args
    args = [a for a in args if a != "--self-test"]
    if len(args) != 1:
        print("usage: check_layers.py [--self-test] INCLUDE_DIR (the folder holding netsketch/)",
              file=sys.stderr)
        return 2
    root = pathlib.Path(args[0]) / "netsketch"
    if not root.is_dir():
        print(f"check_layers.py: {root}: no such folder (expected INCLUDE_DIR/netsketch)", file=sys.stderr)
        return 2
    found = problems(root)
    if selftest and not found:
        found = self_test(root)
    for p in found:
        print(p, file=sys.stderr)
    if found:
        return 1
    print(f"check_layers.py: {root}: every include goes one way"
          + (" (and each wrong-way include added on purpose was caught)" if selftest else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
