#!/usr/bin/env python3
"""Docs that stay true (issue 16): the command lines and the links of README.md and docs/*.md.

Commands. Every line of a code block (fenced, or indented four spaces) that starts with
`mode13 ` (after an optional `$ ` prompt) is taken:
  - A synopsis, a line showing a form rather than a command (it holds `[`, `]`, `|`, `...`,
    `…`, `..` or an UPPERCASE placeholder such as FILE.obj, N, X,Y,Z), is not run: its
    subcommand must exist and each --option in it must be one its `--help` lists.
  - Any other line is run with bash, `mode13` being the built executable, in a scratch
    folder holding copies of assets/ and tests/data/ and empty docs/ and out/; the lines of
    one code block share one folder and run in order, so a block can make a file and use it.
    It must exit 0, or N where its comment says `# exits N`; `# not run` skips it.
  - `mode13 demo` lines run without a display (DISPLAY and WAYLAND_DISPLAY unset): shown
    succeeding, they must load everything and then stop at the window, exit 1 with "no
    display" on stderr.
  - Cap: `mode13 bench` without --quick runs with --quick (the full table takes minutes;
    --quick checks the same options in seconds).
Links. Every [text](target) and ![alt](target) outside code, relative, must name an
existing file or folder, and a #anchor must name a heading of the target (GitHub's slugs).

Failures name FILE:LINE. Exit 0 when all hold, 1 otherwise.
usage: check_docs.py MODE13_EXE SOURCE_DIR
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

TIMEOUT_S = 120  # per command; each shown one takes seconds
SYNOPSIS_MARK = re.compile(r"\[|\]|\||\.\.\.|…|\w\.\.\w|(?<![A-Za-z])[A-Z]+(?![a-z])")
LINK = re.compile(r"!?\[((?:[^\[\]]|\[[^\]]*\])*)\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REF_LINK = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
FENCE = re.compile(r"^\s{0,3}(`{3,}|~{3,})(.*)$")


def doc_files(source):
    files = [os.path.join(source, "README.md")]
    docs = os.path.join(source, "docs")
    files += sorted(os.path.join(docs, f) for f in os.listdir(docs) if f.endswith(".md"))
    return files


def parse(path):
    """(code blocks as lists of (line number, text), prose lines as (line number, text))."""
    lines = open(path, encoding="utf-8").read().split("\n")
    blocks, prose = [], []
    fence, block, prev_blank = None, None, True
    for number, line in enumerate(lines, 1):
        if fence:
            m = FENCE.match(line)
            if m and m.group(1)[0] == fence[0] and len(m.group(1)) >= len(fence) and not m.group(2).strip():
                blocks.append(block)
                fence, block = None, None
            else:
                block.append((number, line))
            continue
        m = FENCE.match(line)
        if m:
            if block:
                blocks.append(block)
            fence, block = m.group(1), []
            continue
        indented = line.startswith("    ") and line.strip()
        if indented and (block is not None or prev_blank):
            if block is None:
                block = []
            block.append((number, line[4:]))
        elif block is not None and not line.strip():
            block.append((number, ""))  # a blank line may continue an indented block
        else:
            if block is not None:
                blocks.append(block)
                block = None
            prose.append((number, line))
        prev_blank = not line.strip()
    if block:
        blocks.append(block)
    return blocks, prose


def split_comment(line):
    """(command, comment): the comment is what follows the first `#` after a space."""
    m = re.search(r"\s#\s?", line)
    return (line[:m.start()].rstrip(), line[m.end():]) if m else (line.rstrip(), "")


def commands(path):
    """[(line number, block index, command, comment)] of every mode13 line in code."""
    blocks, _ = parse(path)
    out = []
    for index, block in enumerate(blocks):
        for number, text in block:
            text = text.strip()
            if text.startswith("$ "):
                text = text[2:].lstrip()
            if re.match(r"mode13 +(-|[a-z])", text):
                command, comment = split_comment(text)
                out.append((number, index, command, comment))
    return out


def options_of(exe, words):
    """The --options `mode13 WORDS --help` lists, or None for an unknown subcommand."""
    r = subprocess.run([exe, *words, "--help"], capture_output=True, text=True, timeout=30)
    if r.returncode != 0:
        return None
    return set(re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*)", r.stdout))


def check_synopsis(exe, command, help_cache):
    """An empty string when the synopsis's subcommand and options exist, else why not."""
    words = command.split()[1:]
    path = []
    if "" not in help_cache:
        help_cache[""] = options_of(exe, [])
    while words and re.fullmatch(r"[a-z][a-z-]*", words[0]):
        trial = path + [words[0]]
        key = " ".join(trial)
        if key not in help_cache:
            help_cache[key] = options_of(exe, trial)
        if help_cache[key] is None:
            break
        path = trial
        words = words[1:]
    if not path and words and not words[0].startswith("-"):
        return "no such subcommand"
    known = help_cache[" ".join(path)]
    unknown = [o for o in re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*)", command) if o not in known]
    return f"mode13 {' '.join(path)} --help lists no {', '.join(unknown)}" if unknown else ""


def scratch_folder(source, exe):
    folder = tempfile.mkdtemp(prefix="mode13-docs-")
    shutil.copytree(os.path.join(source, "assets"), os.path.join(folder, "assets"))
    shutil.copytree(os.path.join(source, "tests", "data"), os.path.join(folder, "tests", "data"))
    for name in ("docs", "out", ".bin"):
        os.makedirs(os.path.join(folder, name))
    os.symlink(os.path.abspath(exe), os.path.join(folder, ".bin", "mode13"))
    return folder


def run_command(folder, command, comment):
    """An empty string when the command exits as shown, else what it did."""
    words = command.split()
    expected = 0
    m = re.search(r"\bexits (\d+)\b", comment)
    if m:
        expected = int(m.group(1))
    env = dict(os.environ)
    env["PATH"] = os.path.join(folder, ".bin") + os.pathsep + env.get("PATH", "")
    demo = len(words) > 1 and words[1] == "demo"
    if demo:
        env.pop("DISPLAY", None)
        env.pop("WAYLAND_DISPLAY", None)
    if len(words) > 1 and words[1] == "bench" and "--quick" not in words and "--help" not in words:
        command += " --quick"
    try:
        r = subprocess.run(["bash", "-c", command], cwd=folder, env=env, capture_output=True,
                           text=True, timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return f"still running after {TIMEOUT_S} s"
    tail = (r.stderr.strip().splitlines() or [""])[0]  # CLI11 and mode13 say what first
    if demo and expected == 0:
        if r.returncode == 1 and "no display" in r.stderr:
            return ""
        return f"exit {r.returncode}, not the demo's 'no display' (exit 1): {tail}"
    if r.returncode != expected:
        return f"exit {r.returncode}, expected {expected}: {tail}"
    return ""


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # links: their text
    text = re.sub(r"<[^>]+>", "", text).replace("`", "").strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path, cache):
    if path not in cache:
        _, prose = parse(path)
        seen, found = {}, set()
        for _, line in prose:
            m = re.match(r"^\s{0,3}#{1,6}\s+(.*?)\s*#*\s*$", line)
            if m:
                base = slug(m.group(1))
                n = seen.get(base, 0)
                seen[base] = n + 1
                found.add(base if n == 0 else f"{base}-{n}")
        cache[path] = found
    return cache[path]


def check_links(path, source, anchor_cache):
    """[(line number, message)] of the links of `path` that do not resolve."""
    _, prose = parse(path)
    bad = []
    for number, line in prose:
        text = re.sub(r"`[^`]*`", "", line)  # inline code is not a link
        targets = [m.group(2) for m in LINK.finditer(text)]
        m = REF_LINK.match(text)
        if m:
            targets.append(m.group(1))
        for target in targets:
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
                continue
            file_part, _, anchor = target.partition("#")
            resolved = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) if file_part else path
            if not resolved.startswith(os.path.abspath(source)):
                bad.append((number, f"link {target}: outside the repository"))
            elif not os.path.exists(resolved):
                bad.append((number, f"link {target}: no such file"))
            elif anchor and resolved.endswith(".md") and anchor not in anchors(resolved, anchor_cache):
                bad.append((number, f"link {target}: no heading '#{anchor}' in {os.path.relpath(resolved, source)}"))
    return bad


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    exe, source = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    start = time.monotonic()
    failures, ran, synopses, links, skipped = [], 0, 0, 0, 0
    help_cache, anchor_cache = {}, {}
    for path in doc_files(source):
        name = os.path.relpath(path, source)
        folders = {}
        try:
            for number, block, command, comment in commands(path):
                where = f"{name}:{number}"
                if re.search(r"\bnot run\b", comment):
                    skipped += 1
                    continue
                if SYNOPSIS_MARK.search(command[len("mode13"):]):
                    synopses += 1
                    why = check_synopsis(exe, command, help_cache)
                    if why:
                        failures.append(f"{where}: synopsis `{command}`: {why}")
                    continue
                if block not in folders:
                    folders[block] = scratch_folder(source, exe)
                ran += 1
                t = time.monotonic()
                why = run_command(folders[block], command, comment)
                print(f"{where}: {time.monotonic() - t:5.1f} s  {command}")
                if why:
                    failures.append(f"{where}: `{command}`: {why}")
        finally:
            for folder in folders.values():
                shutil.rmtree(folder, ignore_errors=True)
        for number, message in check_links(path, source, anchor_cache):
            failures.append(f"{name}:{number}: {message}")
        links += sum(1 for _, line in parse(path)[1] for _ in LINK.finditer(re.sub(r"`[^`]*`", "", line)))
    for f in failures:
        print(f, file=sys.stderr)
    print(f"check_docs: {ran} commands run, {synopses} synopses checked against --help, "
          f"{skipped} marked not run, {links} links; {len(failures)} failures "
          f"({time.monotonic() - start:.1f} s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
