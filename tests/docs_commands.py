"""Every command line in README.md and docs/*.md still runs as written (issue 32).

    docs_commands.py SOURCE_DIR BUILD_DIR [--list]

A command line is a line of a code block (indented by four spaces, or fenced with no language
or a shell's) whose program is one of the project's: grt-kokkos (bare, or under build/*/bin/),
another build/*/bin/ or build/*/tests/ binary, scripts/... (also as ./scripts/..., or after
python3), cmake, ctest; after any VAR=value settings, a "$ " prompt, a launcher (mpirun, time,
taskset, ...) or sbatch --wrap. Lines ending in a backslash are joined, "a && b" are two
commands, "# ..." comments are dropped, and a "..." argument ("a.h5 b.h5 ...": more of the same)
is left out. Section names play no part: a command anywhere in those files is found. The
extractor is first checked on a sample of these forms (EXTRACTOR_SAMPLE).

Each command either runs or, where running it is too expensive, has its syntax checked:

- runs: in a working directory of its file's own (scripts/ and scenes/ of the source tree,
  build/release standing for BUILD_DIR, the tree's other folders empty), in the file's order, so
  that a command finds what the ones above it made; the same command again in a file runs once.
  A run or ensemble of grt-kokkos runs to at most SHORT_END_S of simulated time (an added --set
  time.end_s), unless its documented output is an error ("$ " transcripts), which it then must
  give (the error's words up to its first number). A Google Benchmark binary lists its
  benchmarks (--benchmark_list_tests, at least one) instead of timing them. A script's input
  run file that no command above made is a synthetic run (scripts/synthetic_run.py). It must
  exit 0.
- syntax checked: a command of the allow-list EXPENSIVE (below, each with its reason), a usage
  synopsis ("[--option X]", "<placeholder>"), or one whose input only an allow-listed command
  makes. Its program's --help (of the same subcommand) must name every option it uses, its
  input scene files must exist (globs matching at least one), and a CMake or CTest preset it
  names must exist.

Prints one line per command (file:line, runs/checked, why); exits 1 naming the file and line of
every command that failed, with its output. --list only prints the lines.
"""

import glob
import os
import re
import shlex
import subprocess
import sys
import tempfile
import time

SHORT_END_S = 0.004  # simulated seconds a documented run or ensemble runs for at most
TIMEOUT_S = 300

# Commands too expensive to run here, recognised by a pattern of their text, and why.
EXPENSIVE = [
    (r"scenes/prl2007", "the paper scene: settling its ~1e5 grains alone takes minutes on two cores"),
    (r"scenes/scale-series", "the paper's scale series: hours on two cores"),
    (r"GRT_BENCH_PAPER_PACKING", "needs the paper scene's packing (its settling takes minutes)"),
    (r"--contact-depth", "the depth benchmark settles piles of up to 51 200 grains: an hour on two cores"),
    (r"scripts/(scale_series|convergence)\.py", "a study of many runs: minutes to hours"),
    (r"scripts/setup\.sh", "installs Debian packages and builds Kokkos: it changes the machine"),
    (r"scripts/gpu-check\.sh", "builds a CUDA Kokkos and the project, and needs a GPU"),
    (r"scripts/fuzz-(campaign|triage)\.sh", "needs the fuzz preset's build (clang 14); a campaign takes an hour"),
    (r"^(cmake|ctest)\b", "builds the project or runs the whole suite, which this test is part of"),
    (r"build/[^/ ]+/tests/", "a test binary of the suite, which runs it"),
]

PYTHON = re.compile(r"^(/usr/bin/)?python3?$")
LAUNCHERS = {"mpirun", "mpiexec", "srun", "time", "nice", "taskset", "numactl", "env"}
SHELL_FENCES = {"", "sh", "bash", "shell", "console"}
ASSIGNMENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*=")
SYNOPSIS = re.compile(r"\[[^\]]*\]|<[^>]+>")  # "[--option X]", "<placeholder>"
MORE_OF_THE_SAME = ("...", "…")  # "a.h5 b.h5 ...": dropped, the command runs with the files named


class Command:
    def __init__(self, path, line, text, documented_output):
        self.path, self.line, self.text = path, line, text
        self.documented_output = documented_output  # lines a "$ " transcript shows after it
        self.env, self.argv = {}, []

    def where(self):
        return f"{self.path}:{self.line}"


def code_lines(path):
    """(block, line number, text) of every line in a code block of a markdown file: fenced blocks
    with a shell's or no language, and indented blocks (four spaces after a blank line); `block`
    counts the blocks and the blank-separated parts of indented ones."""
    lines = open(path, encoding="utf-8").read().split("\n")
    fence, in_indented, previous_blank, block = None, False, True, 0
    for number, line in enumerate(lines, start=1):
        opening = re.match(r"^\s*(```+|~~~+)\s*([\w+-]*)", line)
        if fence is not None:
            if opening and opening.group(1)[0] == fence[0][0] and not opening.group(2):
                fence = None
            elif fence[1] in SHELL_FENCES:
                yield block, number, line.strip()
            continue
        if opening:
            fence, block = (opening.group(1), opening.group(2).lower()), block + 1
            continue
        indented = line.startswith("    ") or line.startswith("\t")
        if indented and (previous_blank or in_indented):
            if previous_blank:  # a blank line parts commands and a transcript's output
                block += 1
            in_indented = True
            yield block, number, line.strip()
        elif line.strip():
            in_indented = False
        previous_blank = not line.strip()


def program_start(words):
    """The index of the project's program in `words` (after settings and launchers), or None."""
    i = 0
    while i < len(words) and ASSIGNMENT.match(words[i]):
        i += 1
    if i < len(words) and words[i] in LAUNCHERS:
        for j in range(i + 1, len(words)):
            if is_program(words, j):
                return j
        return None
    return i if is_program(words, i) else None


def is_program(words, i):
    if i >= len(words):
        return False
    word = words[i]
    if PYTHON.match(word):
        return i + 1 < len(words) and words[i + 1].lstrip("./").startswith("scripts/")
    return (word == "grt-kokkos" or re.match(r"^(\./)?build/[^/]+/(bin|tests)/", word) is not None or
            word.lstrip("./").startswith("scripts/") or word in ("cmake", "ctest"))


def split_words(text):
    try:
        return shlex.split(text, comments=True)
    except ValueError:
        return None


def commands_of(path, shown_as):
    """The project's command lines in the code blocks of `path`, in order."""
    found, pending, pending_line, current_block = [], "", 0, None
    transcript = None  # the last "$ " command, which collects the output lines shown below it
    for block, number, line in code_lines(path):
        if block != current_block:
            current_block, pending, transcript = block, "", None
        if pending:
            line = pending + " " + line
        else:
            pending_line = number
        if line.endswith("\\"):
            pending = line[:-1].rstrip()
            continue
        pending = ""
        prompted = line.startswith("$ ")
        if prompted:
            line = line[2:]
        elif transcript is not None and line:
            transcript.documented_output.append(line)
            continue
        transcript = None
        for part in re.split(r"\s&&\s", line):
            command = command_of(shown_as, pending_line, part.strip())
            if command is not None:
                found.append(command)
                if prompted:
                    transcript = command
            elif prompted:
                transcript = Command(shown_as, pending_line, part, [])  # another program's output
    return found


def command_of(path, line, text):
    words = split_words(text)
    if not words or text.startswith("#"):
        return None
    start = program_start(words)
    if start is None:
        if "sbatch" in words and "--wrap" in words:  # the wrapped command
            wrapped = words[words.index("--wrap") + 1] if words.index("--wrap") + 1 < len(words) else ""
            return command_of(path, line, wrapped)
        return None
    command = Command(path, line, text, [])
    for word in words[:start]:
        if ASSIGNMENT.match(word):
            name, value = word.split("=", 1)
            command.env[name] = value
    command.argv = [word for word in words[start:] if word not in MORE_OF_THE_SAME]
    return command


def program_kind(argv):
    first = argv[0]
    if first == "grt-kokkos" or first.endswith("/bin/grt-kokkos"):
        return "grt-kokkos"
    if PYTHON.match(first) or first.lstrip("./").startswith("scripts/"):
        return "script"
    if re.match(r"^(\./)?build/[^/]+/bin/grt-bench-", first):
        return "benchmark"
    return first if first in ("cmake", "ctest") else "binary"


def script_argv(argv):
    """A script's command from its file on: [python, script, args...] or [script, args...]."""
    return argv[1:] if PYTHON.match(argv[0]) else argv


class Workspace:
    """A command's working directory, laid out as the source tree for a command run from its top:
    its scripts/ and scenes/, build/release as the build under test, and the tree's other folders,
    empty (docs/figures, say, for a figure written there)."""

    LINKED = ("scripts", "scenes")

    def __init__(self, root, source_dir, build_dir):
        self.root, self.source_dir, self.build_dir = root, source_dir, build_dir
        for name in self.LINKED:
            os.symlink(os.path.join(source_dir, name), os.path.join(root, name))
        os.makedirs(os.path.join(root, "build"))
        os.symlink(build_dir, os.path.join(root, "build", "release"))
        for top in os.listdir(source_dir):
            if top.startswith(".") or top in self.LINKED or top == "build":
                continue
            for folder, subfolders, _ in os.walk(os.path.join(source_dir, top)):
                subfolders[:] = [d for d in subfolders if not d.startswith(".")]
                os.makedirs(os.path.join(root, os.path.relpath(folder, source_dir)), exist_ok=True)

    def resolve(self, argv):
        """argv with the program as a path that exists here: grt-kokkos and build/<any>/ binaries
        from the build under test."""
        argv = list(argv)
        first = argv[0]
        if first == "grt-kokkos":
            argv[0] = os.path.join(self.build_dir, "bin", "grt-kokkos")
        elif re.match(r"^(\./)?build/[^/]+/", first):
            argv[0] = os.path.join(self.build_dir, first.lstrip("./").split("/", 2)[2])
        return argv

    def run(self, argv, env=None):
        """(exit status, output, seconds); 126 as a shell gives it for a program that cannot run."""
        started = time.monotonic()
        try:
            done = subprocess.run(argv, cwd=self.root, capture_output=True, text=True, timeout=TIMEOUT_S,
                                  env=dict(os.environ, **(env or {})))
        except OSError as error:
            return 126, f"{argv[0]}: {error.strerror}", time.monotonic() - started
        return done.returncode, done.stdout + done.stderr, time.monotonic() - started


def expensive_reason(command):
    for pattern, reason in EXPENSIVE:
        if re.search(pattern, " ".join(command.argv)) or re.search(pattern, command.text):
            return reason
    return None


def options_of(argv):
    """The options a command uses ("--set", "-o"), without their values."""
    return sorted({word.split("=", 1)[0] for word in argv[1:] if re.match(r"^--?[A-Za-z]", word)})


def help_argv(command, workspace):
    """The --help command of a command's program (and subcommand)."""
    kind = program_kind(command.argv)
    argv = workspace.resolve(command.argv)
    if kind == "grt-kokkos":
        subcommand = next((w for w in command.argv[1:] if not w.startswith("-")), None)
        return argv[:1] + ([subcommand] if subcommand else []) + ["--help"]
    if kind == "script":
        head = argv[:2] if PYTHON.match(argv[0]) else argv[:1]
        if head[-1].endswith(".sh"):
            head = ["bash"] + head[-1:]
        return head + ["--help"]
    return argv[:1] + ["--help"]


HELP = {}  # the --help command of a program: its exit status and output, asked once


def check_syntax(command, workspace):
    """None if the command's options and inputs are as its program accepts them; else why not."""
    kind = program_kind(command.argv)
    if kind in ("cmake", "ctest"):
        return check_preset(command, workspace)
    argv = help_argv(command, workspace)
    if tuple(argv) not in HELP:
        HELP[tuple(argv)] = workspace.run(argv)[:2]
    status, output = HELP[tuple(argv)]
    if status != 0:
        return f"its --help failed (exit status {status}):\n{output}"
    unknown = [o for o in options_of(command.argv) if not re.search(r"(?<![\w-])" + re.escape(o) + r"(?![\w-])", output)]
    if unknown:
        return f"its program's --help names no {', '.join(unknown)}"
    for word in command.argv[1:]:
        if re.match(r"^scenes/.*\.toml$", word) and not glob.glob(os.path.join(workspace.root, word)):
            return f"no scene file {word}"
    return None


def check_preset(command, workspace):
    argv = command.argv
    if "--preset" not in argv or argv.index("--preset") + 1 >= len(argv):
        return None
    preset = argv[argv.index("--preset") + 1]
    kind = [w for w in ("--workflow", "--build") if w in argv]
    listing = [argv[0]] + kind + ["--list-presets"]
    done = subprocess.run(listing, cwd=workspace.source_dir, capture_output=True, text=True, timeout=60)
    if f'"{preset}"' not in done.stdout:
        return f"{' '.join(listing)} lists no preset {preset!r}:\n{done.stdout}{done.stderr}"
    return None


def documented_error(command):
    """The stable start of the error a transcript shows for the command (its words up to the first
    number), or None if it shows none."""
    for line in command.documented_output:
        if line.startswith("error:"):
            return re.split(r"\d", line, maxsplit=1)[0]
    return None


def shortened(argv):
    """A grt-kokkos run or ensemble to at most SHORT_END_S of simulated time."""
    end_s = SHORT_END_S
    for i, word in enumerate(argv):
        value = word.split("=", 1)[1] if word.startswith("--set=") else argv[i + 1] if word == "--set" else ""
        if value.startswith("time.end_s="):
            try:
                end_s = min(end_s, float(value.split("=", 1)[1]))
            except ValueError:
                pass
    return argv + ["--set", f"time.end_s={end_s!r}"]


def stand_in_inputs(command, workspace):
    """Makes a synthetic run for every run file a script reads that is not there; returns the
    inputs that cannot be stood in for (an ensemble summary, a benchmark's JSON: this test
    lists benchmarks, it never times them)."""
    missing = []
    for word in script_argv(command.argv)[1:]:
        if not word.endswith((".h5", ".json")) or os.path.exists(os.path.join(workspace.root, word)):
            continue
        if word.endswith(".json"):
            missing.append(word)
            continue
        if os.path.basename(word) == "summary.h5":
            missing.append(word)
            continue
        os.makedirs(os.path.dirname(os.path.join(workspace.root, word)) or workspace.root, exist_ok=True)
        size = re.search(r"(\d{2,3})(um|-|\.h5|$)", os.path.basename(word))
        diameter = ["--diameter-um", str(int(size.group(1)))] if size else []
        status, output, _ = workspace.run([sys.executable, "scripts/synthetic_run.py", word, "--frames", "12"] +
                                          diameter)
        if status != 0:
            raise RuntimeError(f"scripts/synthetic_run.py {word} failed:\n{output}")
    return missing


def missing_program_inputs(command, workspace):
    """grt-kokkos inputs (output files, checkpoints, packings) that are not there."""
    inputs = []
    for i, word in enumerate(command.argv[1:], start=1):
        previous = command.argv[i - 1]
        if previous in ("-o", "--output", "--output-dir", "--save-packing", "--csv", "--set"):
            continue
        if re.search(r"\.(h5|ckpt)$", word) and not os.path.exists(os.path.join(workspace.root, word)):
            inputs.append(word)
    return inputs


BENCHMARK_LISTS = {}  # a benchmark binary's listing (it needs no workspace), made once


def run_cheap(command, workspace):
    """Runs a cheap command; returns (None or why it failed, what was run)."""
    kind = program_kind(command.argv)
    argv = workspace.resolve(command.argv)
    expected_error = documented_error(command)
    if kind == "grt-kokkos" and len(argv) > 1 and argv[1] in ("run", "ensemble") and expected_error is None:
        argv = shortened(argv)
    if kind == "benchmark":
        argv = argv + ["--benchmark_list_tests=true"]
    key = (tuple(sorted(command.env.items())), tuple(argv))
    shown = " ".join(shlex.quote(w) for w in argv)
    if kind == "benchmark" and key in BENCHMARK_LISTS:
        status, output, listed_at = BENCHMARK_LISTS[key]  # as another file's same command listed them
        timing = f"as listed for {listed_at}"
    else:
        status, output, seconds = workspace.run(argv, command.env)
        timing = f"{seconds:.1f} s"
        if kind == "benchmark":
            BENCHMARK_LISTS[key] = status, output, command.where()
    if expected_error is not None:
        if status == 0 or expected_error not in output:
            return f"expected to fail with {expected_error!r}, got exit status {status}:\n{output}", shown
    elif status != 0:
        return f"exit status {status}:\n{output}", shown
    if kind == "benchmark" and not re.search(r"^\w", output.split("\n", 1)[-1], re.M):
        return f"lists no benchmark:\n{output}", shown
    return None, f"{shown} ({timing})"


def check_file(path, shown_as, source_dir, build_dir, root):
    """Runs or checks every command of one markdown file; returns the failures."""
    failures, done = [], {}
    workspace = Workspace(root, source_dir, build_dir)
    for command in commands_of(path, shown_as):
        key = (tuple(sorted(command.env.items())), tuple(command.argv))
        if key in done:  # the same command again (a quick start and a reference section, say)
            print(f"{command.where()}: as at line {done[key]}", flush=True)
            continue
        done[key] = command.line
        reason = expensive_reason(command)
        if reason is None and SYNOPSIS.search(" ".join(command.argv)):
            reason = "a usage synopsis"
        if reason is None and program_kind(command.argv) == "grt-kokkos":
            missing = missing_program_inputs(command, workspace)
            if missing:
                reason = f"its input {', '.join(missing)} comes from an allow-listed command"
        if reason is None and program_kind(command.argv) == "script":
            missing = stand_in_inputs(command, workspace)
            if missing:
                reason = f"its input {', '.join(missing)} comes from an allow-listed command"
        if reason is not None:
            problem, what = check_syntax(command, workspace), f"checked ({reason})"
        else:
            problem, what = run_cheap(command, workspace)
            what = f"runs: {what}"
        print(f"{command.where()}: {what}", flush=True)
        if problem is not None:
            failures.append(f"{command.where()}: {command.text}\n  {problem}")
    return failures


EXTRACTOR_SAMPLE = """# Any title, any section

Prose naming `grt-kokkos run` inline is no command.

    build/release/bin/grt-kokkos run --set time.end_s=0.1   # a comment
    OMP_NUM_THREADS=1 build/release/bin/grt-bench-simulation \\
        --benchmark_filter=BM_X

- a list item

```bash
python3 scripts/figures.py a.h5 b.h5 ... && ./scripts/setup.sh --cuda
```

```python
grt-kokkos run  # in a Python block: no command
```

    $ grt-kokkos run -o a.h5
    error: the simulation failed at step 3, t = 0.1 s: overlap
    $ echo $?
    3

    sbatch --wrap "grt-kokkos ensemble --seeds 1 -o s --summary-only"
    time mpirun -np 2 -x OMP_NUM_THREADS build/release/bin/grt-kokkos ensemble --seeds 1,2 -o s
"""

EXTRACTOR_EXPECTED = [  # line, environment, command, documented error
    (5, {}, "build/release/bin/grt-kokkos run --set time.end_s=0.1", None),
    (6, {"OMP_NUM_THREADS": "1"}, "build/release/bin/grt-bench-simulation --benchmark_filter=BM_X", None),
    (12, {}, "python3 scripts/figures.py a.h5 b.h5", None),
    (12, {}, "./scripts/setup.sh --cuda", None),
    (19, {}, "grt-kokkos run -o a.h5", "error: the simulation failed at step "),
    (24, {}, "grt-kokkos ensemble --seeds 1 -o s --summary-only", None),
    (25, {}, "build/release/bin/grt-kokkos ensemble --seeds 1,2 -o s", None),
]


def check_extractor(work):
    """The extractor finds exactly the commands of EXTRACTOR_SAMPLE, whatever its sections."""
    sample = os.path.join(work, "sample.md")
    open(sample, "w", encoding="utf-8").write(EXTRACTOR_SAMPLE)
    found = [(c.line, c.env, " ".join(c.argv), documented_error(c)) for c in commands_of(sample, "sample.md")]
    if found != EXTRACTOR_EXPECTED:
        sys.stderr.write("the extractor found in its sample:\n" + "\n".join(map(str, found)) + "\nexpected:\n" +
                         "\n".join(map(str, EXTRACTOR_EXPECTED)) + "\n")
        sys.exit(1)


def documents(source_dir):
    return [os.path.join(source_dir, "README.md")] + sorted(glob.glob(os.path.join(source_dir, "docs", "*.md")))


def main():
    source_dir, build_dir = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    if "--list" in sys.argv[3:]:
        for path in documents(source_dir):
            for command in commands_of(path, os.path.relpath(path, source_dir)):
                print(f"{command.where()}: {command.text}")
        return
    failures, started = [], time.monotonic()
    with tempfile.TemporaryDirectory(prefix="grt-docs-") as work:
        check_extractor(work)
        for k, path in enumerate(documents(source_dir)):
            root = os.path.join(work, str(k))
            os.mkdir(root)
            failures += check_file(path, os.path.relpath(path, source_dir), source_dir, build_dir, root)
    print(f"{time.monotonic() - started:.0f} s")
    if failures:
        sys.stderr.write("commands of the docs that do not run as written:\n" + "\n".join(failures) + "\n")
        sys.exit(1)


if __name__ == "__main__":
    main()
