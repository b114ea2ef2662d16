"""README.md and docs/*.md stay honest where a test can tell.

- Every command that runs one of the project's entry points (``python train.py``, ``python
  evaluate.py``, ``python -m scorpion_mjx.X``, the ``scorpion-*`` console scripts of
  pyproject.toml), in a fenced ``bash`` block or as an inline code span (tables show commands
  so), uses only options that entry point accepts, and a value it accepts wherever the option
  has a fixed set of choices.
- Every relative link and image in those pages points at a file that exists.

The pages are what a user copies from, so a renamed flag or a moved plot must fail CI, not the
user. Each entry point's options are read once, from its own ``--help`` run in a subprocess
(0.4 to 3.7 s each on the 2-core VM, the slowest being the two that import the URDF
converter), several at a time. The benchmark's two entry points import JAX, MJX and Brax at
import time (``--help`` took 14 to 22 s there), so their argparse parsers are built in this
process by their ``build_parser()`` without running ``main``; in the whole suite those modules
are already imported by tests/test_bench*.py.
"""

from __future__ import annotations

import importlib
import os
import re
import shlex
import subprocess
import sys
import tomllib
import urllib.parse
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHELL_LANGS = {"bash", "sh", "shell", "console"}
SCRIPTS = ("train.py", "evaluate.py")
#: Entry points whose module is too slow to import for a ``--help`` subprocess (measured above):
#: module -> the function that builds its argparse parser.
PARSER_BUILDERS = {
    "scorpion_mjx.bench.__main__": "build_parser",
    "scorpion_mjx.bench.stages": "build_parser",
}
HELP_TIMEOUT_S = 120


def doc_pages() -> list[Path]:
    return [REPO / "README.md", *sorted((REPO / "docs").rglob("*.md"))]


# ------------------------------------------------------------------------------------------
# fenced blocks and the commands in them
# ------------------------------------------------------------------------------------------
FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})\s*([^`\s]*)")


@dataclass
class Block:
    lang: str
    line: int  # 1-based line of the first line inside the fence
    lines: list[str] = field(default_factory=list)


def fenced_blocks(text: str) -> list[Block]:
    """The fenced code blocks of a markdown text (an unclosed fence runs to the end)."""
    blocks: list[Block] = []
    fence, current = "", None
    for no, line in enumerate(text.splitlines(), 1):
        m = FENCE.match(line)
        if current is None:
            if m:
                fence, current = m.group(1), Block(m.group(2).lower(), no + 1)
        elif m and m.group(1)[0] == fence[0] and len(m.group(1)) >= len(fence) and not m.group(2):
            blocks.append(current)
            current = None
        else:
            current.lines.append(line)
    if current is not None:
        blocks.append(current)
    return blocks


@dataclass(frozen=True)
class Command:
    where: str  # page:line
    text: str
    argv: tuple[str, ...]


def shell_commands(block: Block, page: str) -> tuple[list[Command], list[str]]:
    """Simple commands of a shell block: continuation lines joined, comments dropped, split at
    ``&&``, ``||``, ``;`` and ``|``, leading ``VAR=value`` assignments dropped."""
    commands, errors = [], []
    logical: list[tuple[int, str]] = []
    pending, start = "", 0
    for i, raw in enumerate(block.lines):
        line = raw
        if block.lang == "console":
            if not line.lstrip().startswith("$ "):
                continue
            line = line.lstrip()[2:]
        if not pending:
            start = block.line + i
        if line.rstrip().endswith("\\"):
            pending += line.rstrip()[:-1] + " "
            continue
        logical.append((start, pending + line))
        pending = ""
    if pending:
        logical.append((start, pending))
    for no, line in logical:
        where = f"{page}:{no}"
        lexer = shlex.shlex(line, posix=True, punctuation_chars="&;|")
        lexer.whitespace_split = True
        try:
            tokens = list(lexer)
        except ValueError as exc:
            errors.append(f"{where}: cannot split `{line.strip()}`: {exc}")
            continue
        segment: list[str] = []
        for tok in [*tokens, ";"]:
            if tok and set(tok) <= set("&;|"):
                while segment and re.match(r"^[A-Za-z_][A-Za-z0-9_]*=", segment[0]):
                    segment.pop(0)
                if segment:
                    commands.append(Command(where, " ".join(segment), tuple(segment)))
                segment = []
            else:
                segment.append(tok)
    return commands, errors


# ------------------------------------------------------------------------------------------
# entry points and the options they accept
# ------------------------------------------------------------------------------------------
@cache
def console_scripts() -> dict[str, str]:
    with open(REPO / "pyproject.toml", "rb") as f:
        return tomllib.load(f)["project"]["scripts"]


@dataclass(frozen=True)
class Entry:
    """How to ask one entry point for its options."""

    name: str  # as a reader sees it, e.g. "python train.py"
    module: str | None  # the module whose code runs (None for a script file)
    help_argv: tuple[str, ...]  # a subprocess printing its --help


def names_a_pattern(name: str) -> bool:
    """``scorpion_mjx.X``, ``scorpion_mjx...``, ``scorpion-*``: a kind of command, not one."""
    return any(c in name for c in "*<>") or "..." in name or bool(re.search(r"[.-][A-Z]+$", name))


def entry_point(argv: tuple[str, ...]) -> tuple[Entry | None, list[str], str | None]:
    """(entry, its arguments, error) for a command; (None, [], None) for any other program."""
    prog = argv[0]
    if prog.endswith(":"):
        return None, [], None  # a program's printed message ("scorpion-x: error: ..."), not a call
    named = argv[2] if len(argv) > 2 and argv[1] == "-m" else prog
    if names_a_pattern(named):
        return None, [], None
    if re.fullmatch(r"(.*/)?python3?(\.\d+)?", prog) and len(argv) > 1:
        if argv[1] == "-m" and len(argv) > 2 and argv[2].split(".")[0] == "scorpion_mjx":
            module = argv[2]
            runs = runnable_module(module)
            if runs is None:
                return None, [], f"no module {module} that python -m can run"
            entry = Entry(f"python -m {module}", runs, (sys.executable, "-m", module, "--help"))
            return entry, list(argv[3:]), None
        name = Path(argv[1]).name
        if name in SCRIPTS:
            entry = Entry(f"python {name}", None, (sys.executable, str(REPO / name), "--help"))
            return entry, list(argv[2:]), None
        return None, [], None
    if prog.startswith("scorpion-"):
        target = console_scripts().get(prog)
        if target is None:
            return None, [], f"no console script {prog} in pyproject.toml"
        module, func = target.split(":")
        lines = ("import sys", f"from {module} import {func} as main", f"sys.argv[0] = {prog!r}")
        code = "\n".join((*lines, "sys.exit(main())"))
        return Entry(prog, module, (sys.executable, "-c", code, "--help")), list(argv[1:]), None
    return None, [], None


def module_path(module: str) -> Path | None:
    """The source file of a module of this checkout (found without importing anything)."""
    base = REPO.joinpath(*module.split("."))
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


def runnable_module(module: str) -> str | None:
    """The module ``python -m module`` runs (a package runs its ``__main__``), if any."""
    path = module_path(module)
    if path is None:
        return None
    if path.name == "__init__.py":
        return f"{module}.__main__" if module_path(f"{module}.__main__") else None
    return module


def help_env() -> dict[str, str]:
    # One line per option (no wrapping) and the worktree's package, as this process imports it.
    path = os.pathsep.join(p for p in (str(REPO), os.environ.get("PYTHONPATH", "")) if p)
    return {**os.environ, "COLUMNS": "1000", "PYTHONPATH": path, "NPROC": "1"}


@cache
def help_text(entry: Entry) -> str:
    if entry.module in PARSER_BUILDERS:
        build = getattr(importlib.import_module(entry.module), PARSER_BUILDERS[entry.module])
        old = os.environ.get("COLUMNS")
        os.environ["COLUMNS"] = "1000"
        try:
            return build().format_help()
        finally:
            if old is None:
                os.environ.pop("COLUMNS")
            else:
                os.environ["COLUMNS"] = old
    res = subprocess.run(
        entry.help_argv,
        capture_output=True,
        text=True,
        env=help_env(),
        cwd=REPO,
        timeout=HELP_TIMEOUT_S,
        check=False,
    )
    assert res.returncode == 0, f"{entry.name} --help exited {res.returncode}:\n{res.stderr}"
    return res.stdout


OPTION_LINE = re.compile(r"^ {1,8}(-[^ ].*?)(?: {2,}|$)")


def parse_options(help_out: str) -> dict[str, tuple[str, ...] | None]:
    """Option -> its choices (None when free) from argparse's ``--help`` output."""
    options: dict[str, tuple[str, ...] | None] = {}
    for line in help_out.splitlines():
        m = OPTION_LINE.match(line)
        if not m:
            continue
        for part in m.group(1).split(", "):
            flag, _, metavar = part.partition(" ")
            if not re.fullmatch(r"--?[A-Za-z0-9][\w-]*", flag):
                continue
            choices = re.fullmatch(r"\{([^}]*)\}", metavar.strip())
            options[flag] = tuple(choices.group(1).split(",")) if choices else None
    return options


def options_of(entry: Entry) -> dict[str, tuple[str, ...] | None]:
    return parse_options(help_text(entry))


def is_placeholder(value: str) -> bool:
    """``P``, ``RUN_DIR``, ``<name>``, ``$OUT/x``, ``runs/.../policy.npz``: not a literal."""
    return (
        bool(re.fullmatch(r"[A-Z][A-Z0-9_]*", value))
        or any(c in value for c in "<>$…")
        or ("..." in value)
    )


def check_arguments(cmd: Command, entry: Entry, args: list[str]) -> list[str]:
    options = options_of(entry)
    errors = []
    tokens = [t[1:] if t.startswith("[") else t for t in args]
    tokens = [t[:-1] if t.endswith("]") else t for t in tokens]
    for i, tok in enumerate(tokens):
        if tok == "--":
            break
        if not re.match(r"^--?[A-Za-z]", tok):
            continue
        flag, eq, inline = tok.partition("=")
        if flag not in options:
            errors.append(f"{cmd.where}: `{cmd.text}`: {entry.name} has no option {flag}")
            continue
        choices = options[flag]
        value = inline if eq else (tokens[i + 1] if i + 1 < len(tokens) else "")
        if choices and value and not value.startswith("-") and not is_placeholder(value):
            if value not in choices:
                errors.append(
                    f"{cmd.where}: `{cmd.text}`: {entry.name} {flag} takes one of "
                    f"{', '.join(choices)}, not {value!r}"
                )
    return errors


def outside_fences(text: str) -> str:
    """The text with every fenced block (fences included) blanked; line numbers kept."""
    lines = text.splitlines()
    for block in fenced_blocks(text):
        for i in range(block.line - 2, min(block.line + len(block.lines), len(lines))):
            lines[i] = ""
    return "\n".join(lines)


CODE_SPAN = re.compile(r"(`+)((?:(?!\1).)+?)\1", re.S)
#: An inline code span that is a command of one of the entry points (tables show commands so).
INLINE_COMMAND = re.compile(r"\s*(python3? (train\.py|evaluate\.py|-m scorpion_mjx)|scorpion-)")


def prose(text: str) -> str:
    """The text outside fenced blocks and code spans (links there are not links)."""
    return CODE_SPAN.sub(lambda m: "\n" * m.group(0).count("\n"), outside_fences(text))


def inline_command_blocks(text: str) -> list[Block]:
    """Each inline code span of the prose that runs an entry point, as a one-line block."""
    body = outside_fences(text)
    return [
        Block("bash", body.count("\n", 0, m.start()) + 1, [" ".join(m.group(2).split())])
        for m in CODE_SPAN.finditer(body)
        if INLINE_COMMAND.match(m.group(2))
    ]


def page_commands(page: Path) -> tuple[list[Command], list[str]]:
    """The commands of a page's shell blocks and of its inline code spans that run an entry
    point (a table's command column, a command in a sentence)."""
    commands, errors = [], []
    rel = page.relative_to(REPO).as_posix() if page.is_relative_to(REPO) else page.name
    text = page.read_text()
    blocks = [b for b in fenced_blocks(text) if b.lang in SHELL_LANGS]
    for block in blocks + inline_command_blocks(text):
        found, bad = shell_commands(block, rel)
        commands += found
        errors += bad
    return commands, errors


def check_pages(pages: list[Path]) -> tuple[list[str], int]:
    """Errors of every entry-point command on the pages, and how many were checked."""
    todo: list[tuple[Command, Entry, list[str]]] = []
    errors: list[str] = []
    for page in pages:
        commands, bad = page_commands(page)
        errors += bad
        for cmd in commands:
            entry, args, err = entry_point(cmd.argv)
            if err:
                errors.append(f"{cmd.where}: `{cmd.text}`: {err}")
            elif entry is not None:
                todo.append((cmd, entry, args))
    subprocess_entries = {e for _, e, _ in todo if e.module not in PARSER_BUILDERS}
    with ThreadPoolExecutor(max_workers=max(2, os.cpu_count() or 2)) as pool:
        list(pool.map(help_text, subprocess_entries))  # fill the cache, several at a time
    for cmd, entry, args in todo:
        errors += check_arguments(cmd, entry, args)
    return errors, len(todo)


# ------------------------------------------------------------------------------------------
# links and images
# ------------------------------------------------------------------------------------------
INLINE_LINK = re.compile(
    r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]"  # [text] or ![alt], one level of nested brackets
    r"\(\s*<?([^)\s>]+)>?(?:\s+[\"'][^\"']*[\"'])?\s*\)"  # (target "optional title")
)
REFERENCE_LINK = re.compile(r" {0,3}\[[^\]]+\]:\s*<?([^\s>]+)>?")
HTML_SRC = re.compile(r"<(?:img|a)\s[^>]*(?:src|href)=[\"']([^\"']+)[\"']", re.I)


def reference_definitions(body: str) -> list[tuple[int, str]]:
    """``[name]: target`` lines. A definition cannot continue a paragraph, so it follows a blank
    line, the page's start or another definition ("[-1, 1]: the ..." inside a paragraph is text).
    """
    found, starts_block = [], True
    for no, line in enumerate(body.splitlines(), 1):
        m = REFERENCE_LINK.match(line)
        if m and starts_block:
            found.append((no, m.group(1)))
            continue
        starts_block = not line.strip()
    return found


def link_targets(text: str) -> list[tuple[int, str]]:
    body = prose(text)
    found = reference_definitions(body)
    for pattern in (INLINE_LINK, HTML_SRC):
        for m in pattern.finditer(body):
            found.append((body.count("\n", 0, m.start()) + 1, m.group(1)))
    return sorted(found)


def check_links(pages: list[Path]) -> tuple[list[str], int]:
    """Errors for relative links that point nowhere, and how many relative links there are."""
    errors, checked = [], 0
    for page in pages:
        rel = page.relative_to(REPO).as_posix() if page.is_relative_to(REPO) else page.name
        for line, target in link_targets(page.read_text()):
            if re.match(r"^[A-Za-z][A-Za-z0-9+.-]*:", target) or target.startswith("#"):
                continue  # a web address, mailto:, or an anchor on the same page
            path = urllib.parse.unquote(re.split(r"[#?]", target, maxsplit=1)[0])
            base = REPO if path.startswith("/") else page.parent
            checked += 1
            if not (base / path.lstrip("/")).exists():
                errors.append(f"{rel}:{line}: link to {target}: no such file")
    return errors, checked


# ------------------------------------------------------------------------------------------
# the tests
# ------------------------------------------------------------------------------------------
def test_every_command_shown_uses_options_its_entry_point_accepts():
    errors, checked = check_pages(doc_pages())
    assert not errors, "\n".join(errors)
    assert checked >= 20, f"only {checked} entry-point commands found: is the parser broken?"


def test_every_relative_link_and_image_points_at_a_file():
    errors, checked = check_links(doc_pages())
    assert not errors, "\n".join(errors)
    assert checked >= 10, f"only {checked} relative links found: is the parser broken?"


def test_a_made_up_option_a_bad_choice_and_an_unknown_module_fail(tmp_path):
    page = tmp_path / "page.md"
    page.write_text(
        "```bash\n"
        "python train.py --preset fast \\\n"
        "    --no-such-flag 3   # a comment --ignored\n"
        "python train.py --preset fastest && python evaluate.py --engine=bullet\n"
        "NPROC=1 python -m scorpion_mjx.no_such_module --x\n"
        "scorpion-no-such-tool --y\n"
        "python train.py --preset PRESET --export runs/.../ckpt [--print-config]\n"
        "```\n"
        "```python\n"
        "python train.py --not-a-shell-block\n"
        "```\n"
        "| run | `python evaluate.py --seeds 3` |\n"
        "Any `python -m scorpion_mjx.X` or `scorpion-*` command; `train.py --not-a-command`.\n"
        "It prints `scorpion-no-such-tool: error: bad --flag` and exits 2.\n"
    )
    errors, checked = check_pages([page])
    text = "\n".join(errors)
    assert "page.md:2: `python train.py --preset fast --no-such-flag 3`" in text
    assert "python train.py has no option --no-such-flag" in text
    assert "--preset takes one of" in text and "'fastest'" in text
    assert "python evaluate.py --engine takes one of" in text and "'bullet'" in text
    assert "no module scorpion_mjx.no_such_module" in text
    assert "no console script scorpion-no-such-tool" in text
    assert "page.md:12: `python evaluate.py --seeds 3`: python evaluate.py has no option" in text
    assert "--ignored" not in text and "--not-a-shell-block" not in text
    assert "--not-a-command" not in text and "scorpion_mjx.X" not in text
    assert len(errors) == 6, text  # the placeholder line is fine
    assert checked == 5


def test_a_missing_file_or_image_fails(tmp_path):
    (tmp_path / "there.md").write_text("x")
    page = tmp_path / "page.md"
    page.write_text(
        "[ok](there.md#part) and ![gone](images/gone.png) and [web](https://example.org)\n"
        "[`code` text](missing%20file.md) and `[not a link](nowhere.md)` and [top](#top)\n"
        "```\n[in a block](nowhere-either.md)\n```\n"
        '<img src="also/gone.png">\n'
        "\n[ref]: ref/gone.md\n"
        "a sentence that ends\n[-1, 1]: is a range, not a link definition\n"
    )
    errors, checked = check_links([page])
    assert errors == [
        "page.md:1: link to images/gone.png: no such file",
        "page.md:2: link to missing%20file.md: no such file",
        "page.md:6: link to also/gone.png: no such file",
        "page.md:8: link to ref/gone.md: no such file",
    ]
    assert checked == 5


def test_help_output_is_read_into_options_and_choices():
    out = (
        "usage: x [-h] [--preset {a,b}]\n\noptions:\n"
        "  -h, --help            show this help message and exit\n"
        "  --preset {a,b}\n"
        "                        a preset - --not-this\n"
        "  --evaluate, --no-evaluate\n"
        "  --out OUT             where\n"
    )
    assert parse_options(out) == {
        "-h": None,
        "--help": None,
        "--preset": ("a", "b"),
        "--evaluate": None,
        "--no-evaluate": None,
        "--out": None,
    }


@pytest.mark.parametrize("module", sorted(PARSER_BUILDERS))
def test_the_in_process_parsers_are_the_ones_the_entry_points_run(module):
    """A parser built in process stands for its entry point only while main() uses it."""
    source = module_path(module).read_text()
    main = source[source.index("\ndef main(") :]
    assert f"{PARSER_BUILDERS[module]}()" in main.split("\ndef ", 2)[1]
