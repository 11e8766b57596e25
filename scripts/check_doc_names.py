#!/usr/bin/python3
"""Check that every backticked name in README.md and docs/*.md exists (and every boomsph command
line in their code blocks).

    /usr/bin/python3 scripts/check_doc_names.py BOOMSPH [--root DIR] [--docs DIR]
    /usr/bin/python3 scripts/check_doc_names.py --self-test BOOMSPH [--root DIR]

BOOMSPH is the boomsph binary (its --help texts are the truth for commands and options).
--root is the source tree (default: this script's ../); --docs the folder holding README.md and
docs/ (default: the root). Every `span` outside fenced code blocks is sorted by its form, and
each form has one rule (the rules, in the order they are tried, are in classify() below):

  commands   `boomsph SUB ...`: SUB is a subcommand (its `boomsph SUB --help` succeeds), every
             --opt appears in that help; the key after --set/--vary/--param is a case key (below);
             an argument under a folder of the tree (cases/..., scripts/...) exists. An option
             the command hides from --help (CLI11 group("") in app/, e.g. --stop-after-steps)
             counts as declared.
             `--opt ...` alone: --opt appears in some subcommand's help.
  case keys  `section.key`, `section[N].key`, `[section]`, `[[section.sub]]`, `key = value`:
             each name is a string literal in src/io/ (the case loader: it reads keys by name),
             or the whole dotted name is a string literal in src/ or app/ (a key the code
             writes, e.g. a sweep column). A quoted value ("verlet") is a string literal there.
  paths      anything with a '/' or a file extension: it exists in the tree (globs must match;
             `core/x.hpp` is looked up under src/, `paper/` under cases/, a bare file name
             anywhere in the tree). Otherwise it is a file a run writes: strip a leading run
             folder (DIR/, RUN_DIR/), split on '/', on placeholders (NNNNN, NAME, key_value, *)
             and on numbers; every piece must occur inside a string literal of src/, app/ or
             scripts/*.py (the plots) (or be a case key, for sweep folders: boom.speed_0.55).
             Under a folder of the tree (src/, cases/, docs/...) a path must exist.
             `build/release/X`: X is a CMake target (add_executable/add_library).
  code names `name()`, `ns::name(args)`, snake_case, CamelCase, `Suite.Test`, plain words:
             each identifier occurs as a whole word in src/, app/, tests/, bench/, fuzz/ or a
             CMake file (so written JSON/CSV keys such as `oil_escaped` count: they are in the
             code as literals). `Vec<D>`: the template's name. `#RRGGBB`: the colour is in
             the code (hex or an {R, G, B} triple). `%.6g`: the format is in a literal (or its
             fmt spelling {:.6g}).
  not names  (never reported) program output quoted in the docs (`boomsph: ...`), formulas
             and phrases (spans with spaces that are no command or assignment, or with
             non-ASCII letters or a '|'), numbers, TOML/JSON literals (true, false, nan, inf, null),
             ALL-CAPS placeholders (DIR, CASE, T), single-dash flags of other tools
             (-march=...), the notations in NOTATIONS and the outside
             tools in EXTERNAL (their own names are not ours to check; a tree path among their
             arguments still is).
In code blocks (fenced, or indented by four spaces) only command lines are checked: each
`boomsph ...` (also as ./build/release/boomsph, after &&, under mpirun or perf) by the command
rule, an outside tool's tree-path arguments (bash scripts/install-deps.sh) by the path rule.
A missing name is printed as FILE:LINE: NAME: why, and the exit status is then 1.
"""
import glob
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

# Notations used in the docs that are not names (each says what it stands for).
NOTATIONS = {
    "file:N", "file:N:C",   # a position in a file, as the error messages print it
    "lo:hi:step",           # the range form of --vary
    "n/c",                  # "not computed" in a table cell
    "section.key",          # the general form of a case key
    "section.key=value", "key=value", "key=v1,v2,...",
    "...", "…",
}
# Outside tools and packages the docs name: not ours to check (their tree-path arguments are).
EXTERNAL = {
    "ctest", "cmake", "perf", "farm-bench", "cp", "mpirun", "ffmpeg", "git", "bash",
    "python3-numpy", "python3-matplotlib", "libopenmpi-dev", "openmpi-bin", "chromium",
    "ParaView", "DualSPHysics",
}
LITERAL_WORDS = {"true", "false", "nan", "inf", "null", "[]"}
EXTENSIONS = ("toml", "md", "cpp", "hpp", "h", "py", "sh", "json", "csv", "png", "vtu", "pvd",
              "html", "bin", "log", "mp4", "txt", "cmake")
CODE_DIRS = ("src", "app", "tests", "bench", "fuzz")
CODE_EXT = (".cpp", ".hpp", ".h", ".py", ".sh")
SKIP_DIRS = {".git", "build", "runs", "__pycache__"}

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
PLACEHOLDER = re.compile(r"^[A-Z][A-Z0-9_]*$")           # DIR, CASE, T, RUN_DIR, NNNNN
STRING_LIT = re.compile(r'"((?:[^"\\\n]|\\.)*)"')
PY_STRING_LIT = re.compile(r"""(["'])((?:(?!\1)[^\\\n]|\\.)*)\1""")


class Tree:
    """What the source tree holds: files, words of the code, string literals."""

    def __init__(self, root):
        self.root = root
        self.files = set()      # relative paths
        self.dirs = set()
        self.basenames = set()
        for d, dns, fns in os.walk(root):
            dns[:] = [x for x in dns if x not in SKIP_DIRS]
            rel = os.path.relpath(d, root)
            if rel != ".":
                self.dirs.add(rel)
            for f in fns:
                p = os.path.normpath(os.path.join(rel, f))
                self.files.add(p)
                self.basenames.add(f)
        self.top_dirs = {d for d in self.dirs if os.sep not in d}
        self.words = set()      # identifiers in code and CMake files
        self.code_text = []     # for substring search
        lits_code, lits_io = [], []
        for p in sorted(self.files):
            top = p.split(os.sep)[0]
            is_cmake = p.endswith(".cmake") or os.path.basename(p) == "CMakeLists.txt"
            if not (is_cmake or (top in CODE_DIRS and p.endswith(CODE_EXT))):
                continue  # the code only: not the bad-input corpus or the fuzzer's seeds
            try:
                with open(os.path.join(root, p), encoding="utf-8") as fh:
                    text = fh.read()
            except (UnicodeDecodeError, OSError):
                continue
            self.words.update(re.findall(IDENT, text))
            self.code_text.append(text)
            if top in ("src", "app"):
                lits = STRING_LIT.findall(text)
                lits_code.extend(lits)
                if p.startswith("src/io/"):
                    lits_io.extend(lits)
        for p in sorted(self.files):  # files the scripts write (the plots): their string literals
            if p.startswith("scripts" + os.sep) and p.endswith(".py") and \
                    os.path.basename(p) != os.path.basename(__file__):  # not this script's own
                with open(os.path.join(root, p), encoding="utf-8") as fh:
                    text = fh.read()
                lits_code.extend(m.group(2) for m in PY_STRING_LIT.finditer(text))
        self.code_text = "\n".join(self.code_text)
        self.literals = set(lits_code)
        self.literal_text = "\0".join(lits_code)
        self.io_literals = set(lits_io)
        cm = ""
        for p in self.files:
            if p.endswith(".cmake") or os.path.basename(p) == "CMakeLists.txt":
                with open(os.path.join(root, p), encoding="utf-8") as fh:
                    cm += fh.read()
        # options the command hides from --help (CLI11's group(""): testing options such as
        # --stop-after-steps), as app/ declares them
        self.hidden_options = set(re.findall(r'add_(?:option|flag)\("(--[\w-]+)"[^;]*?->group\(""\)',
                                             self.code_text))
        self.targets = set(re.findall(r"add_(?:executable|library)\(\s*([\w${}]+)", cm))
        self.targets |= {"boomsph_" + n for n in ("core", "flume", "io", "post")}

    def has_path(self, name):
        n = name.rstrip("/")
        if any(c in n for c in "*?["):
            return bool(glob.glob(os.path.join(self.root, n)))
        n = os.path.normpath(n)
        return n in self.files or n in self.dirs


class Binary:
    """The boomsph binary's subcommands and options, from its --help texts."""

    def __init__(self, path):
        self.path = path
        self.cache = {}

    def help(self, sub):
        if sub not in self.cache:
            args = [self.path] + ([sub] if sub else []) + ["--help"]
            try:
                r = subprocess.run(args, capture_output=True, text=True, timeout=30)
                self.cache[sub] = r.stdout + r.stderr if r.returncode == 0 else None
            except OSError as e:
                sys.exit(f"check_doc_names: cannot run {self.path}: {e}")
        return self.cache[sub]

    def subcommands(self):
        top = self.help("") or ""
        # CLI11 lists them under "Subcommands:", one a line, indented
        listed = top.split("Subcommands:", 1)[1] if "Subcommands:" in top else ""
        subs = set(re.findall(r"^\s+([a-z][a-z-]*)\s", listed, re.M))
        return {s for s in subs if self.help(s) is not None}

    @staticmethod
    def has_option(text, opt):
        return text is not None and re.search(re.escape(opt) + r"(?![\w-])", text) is not None


class Checker:
    def __init__(self, tree, binary):
        self.t = tree
        self.b = binary
        self.subs = None
        self.problems = []  # (file, line, name, why)

    # -- the single checks; each returns None when fine, or (name, why) --
    def word(self, w):
        if w in self.t.words:
            return None
        return (w, "not found in src/, app/, tests/, bench/, fuzz/ or the CMake files")

    def case_key(self, key):
        """section.key, section[N].key, or a bare key."""
        if key in NOTATIONS or PLACEHOLDER.match(key):
            return None
        plain = re.sub(r"\[\d+\]|\.\d+(?=\.|$)", "", key)  # fluid[0].phase, --set fluid.0.phase
        if plain in self.t.literals:  # a key the code writes or reads as a whole
            return None
        for part in plain.split("."):
            if part not in self.t.io_literals:
                return (key, f"'{part}' is not a name the case loader (src/io/) reads")
        return None

    def value(self, v):
        if v in self.t.literals:
            return None
        return (f'"{v}"', "not a string literal in src/ or app/")

    def output_name(self, name):
        """A file a run writes (the name is not in the tree)."""
        parts = name.split("/")
        if parts and (PLACEHOLDER.match(parts[0]) and parts[0] != "NNNNN"):
            parts = parts[1:]  # DIR/, RUN_DIR/: a folder the user chose
        for comp in parts:
            pieces = re.split(r"NNNNN|NAME|key_value|\*|\d+(?:\.\d+)?", comp)
            for piece in pieces:
                if not re.search(r"[A-Za-z]", piece):
                    continue
                if piece in self.t.literal_text:
                    continue
                k = piece.strip("_")
                if "." in k and self.case_key(k) is None:
                    continue  # a sweep folder: key_value
                return (name, f"not in the tree, and '{piece}' is in no string literal of src/ or app/")
        return None

    def path(self, p):
        if p.startswith("/"):
            return None  # a system path (/usr/bin/python3): not ours
        if self.t.has_path(p):
            return None
        if p.startswith("build/"):
            tgt = p.rstrip("/").split("/")[-1]
            return None if tgt in self.t.targets else (p, "not a CMake target")
        for prefix in ("src/", "cases/"):  # `core/x.hpp` as included; `paper/` as a case set
            if self.t.has_path(prefix + p):
                return None
        if "/" not in p.rstrip("/") and os.path.basename(p) in self.t.basenames:
            return None  # a file named by its name alone (`heavy.toml`)
        if p.startswith("../") and p.strip("./").rstrip("/") in self.t.code_text:
            return None  # a path relative to the installed binary, as the code spells it
        if p.split("/")[0] in self.t.top_dirs:
            return (p, "not in the tree")  # under src/, cases/, docs/...: it must exist
        return self.output_name(p)

    def command(self, tokens):
        """tokens start at 'boomsph'."""
        if self.subs is None:
            self.subs = self.b.subcommands()
        out = []
        toks = [x.strip("[]") for x in tokens[1:]]
        toks = [x for x in toks if x and x != "|"]
        if not toks:
            return out
        if toks[0].startswith("-"):
            sub, rest = "", toks
        else:
            sub, rest = toks[0], toks[1:]
            if sub not in self.subs:
                return [(f"boomsph {sub}", "not a subcommand of boomsph")]
        helptext = self.b.help(sub)
        for i, tok in enumerate(rest):
            if tok.startswith("--"):
                opt = tok.split("=")[0]
                if not Binary.has_option(helptext, opt) and opt not in self.t.hidden_options:
                    out.append((f"boomsph {sub} {opt}".replace("  ", " "), f"not in `boomsph {sub} --help`"))
                if opt in ("--set", "--vary", "--param") and i + 1 < len(rest):
                    arg = rest[i + 1].strip("'\"")
                    key = arg.split("=")[0]
                    if "." in key:
                        r = self.case_key(key)
                        if r:
                            out.append(r)
            elif "/" in tok and tok.split("/")[0] in self.t.top_dirs:
                r = self.path(tok)
                if r:
                    out.append(r)
        return out

    def options(self, tokens):
        """`--opt [arg]` alone: the option of some subcommand."""
        if self.subs is None:
            self.subs = self.b.subcommands()
        opt = tokens[0].split("=")[0]
        if opt.startswith("--gtest_"):
            return []  # googletest's own options
        texts = [self.b.help(s) for s in sorted(self.subs)] + [self.b.help("")]
        if not any(Binary.has_option(x, opt) for x in texts) and opt not in self.t.hidden_options:
            return [(opt, "not an option of any boomsph subcommand")]
        rest = tokens[1:]
        if opt in ("--set", "--vary", "--param") and rest:
            key = rest[0].strip("'\"").split("=")[0]
            if "." in key:
                r = self.case_key(key)
                return [r] if r else []
        return []

    def assignment(self, lhs, rhs):
        out = []
        r = self.case_key(lhs) if "." in lhs else (None if lhs in self.t.io_literals or lhs in self.t.literals
                                                  else (lhs, "not a key the case loader (src/io/) reads"))
        if r:
            out.append(r)
        m = re.fullmatch(r'"([^"]*)"', rhs.strip())
        if m:
            r = self.value(m.group(1))
            if r:
                out.append(r)
        return out

    # -- the sorting of a span into its form --
    def classify(self, s):
        s = s.strip()
        if not s or s in NOTATIONS or not re.search(r"[A-Za-z0-9]", s):
            return []  # empty, a notation, or punctuation (`;`)
        # program output quoted in the docs
        if s.startswith("boomsph:"):
            return []
        # commands (also inside an outside tool's command line, as with mpirun)
        try:
            tokens = shlex.split(s)
        except ValueError:
            tokens = s.split()
        if tokens and tokens[0] == "boomsph":
            return self.command(tokens)
        if tokens and tokens[0] in EXTERNAL:
            if "boomsph" in tokens:
                return self.command(tokens[tokens.index("boomsph"):])
            return [r for tok in tokens[1:] if "/" in tok and not tok.startswith("-")
                    and tok.split("/")[0] in self.t.top_dirs
                    for r in [self.path(tok)] if r]
        if tokens and tokens[0].startswith("build/"):
            r = self.path(tokens[0])
            return [r] if r else []
        if tokens and tokens[0].startswith("/") and len(tokens) > 1:  # /usr/bin/python3 scripts/x.py
            return [r for tok in tokens[1:] if "/" in tok and not tok.startswith("/")
                    for r in [self.path(tok)] if r]
        if s.startswith("--"):
            return self.options(tokens)
        if re.match(r"-[A-Za-z]", s):
            return []  # a compiler's or another tool's flag (`-march=x86-64-v3`): not ours
        # a colour, #RRGGBB: the code has it in hex or as an {R, G, B} triple
        m = re.fullmatch(r"#([0-9A-Fa-f]{2})([0-9A-Fa-f]{2})([0-9A-Fa-f]{2})", s)
        if m:
            rgb = r"\{\s*%d\s*,\s*%d\s*,\s*%d\s*\}" % tuple(int(x, 16) for x in m.groups())
            if re.search(rgb, self.t.code_text) or s.lower() in self.t.code_text.lower():
                return []
            return [(s, "no such colour in the code")]
        # a printf or fmt format (`%.6g`): the code formats with it, or with its fmt spelling
        m = re.fullmatch(r"%([-+ #0-9.]*)([a-zA-Z])", s)
        if m:
            return [] if s in self.t.literal_text or "{:%s%s}" % m.groups() in self.t.literal_text \
                else [(s, "no such format in the code")]
        # formulas and prose: non-ASCII letters or symbols (the ellipsis aside)
        if re.search(r"[^\x00-\x7f]", s.replace("…", "")) or "|" in s:
            return []  # (and `2|a1|`: a name never holds a '|', a formula's absolute value does)
        # a quoted value
        m = re.fullmatch(r'"([^"]*)"', s)
        if m:
            if "/" in m.group(1):
                r = self.path(m.group(1))
            else:
                r = self.value(m.group(1))
            return [r] if r else []
        # [section], [[section.sub]]
        m = re.fullmatch(r"\[\[?([a-z_.]+)\]\]?", s)
        if m:
            for part in m.group(1).split("."):
                if part not in self.t.io_literals:
                    return [(s, f"'{part}' is not a section the case loader (src/io/) reads")]
            return []
        # key = value (TOML) or key: value (JSON), value a literal or a placeholder
        m = re.fullmatch(r"([A-Za-z_][\w.\[\]]*)\s*(?:=|:)\s*(.+)", s)
        if m and re.fullmatch(r'-?[\d.e+-]+|"[^"]*"|true|false|null|\[.*\]|[A-Z]+|[-\d.,]+', m.group(2).strip()):
            return self.assignment(m.group(1), m.group(2))
        if " " in s:
            return []  # a phrase
        # functions: name(), ns::name(args), ns::
        m = re.fullmatch(r"((?:%s)?(?:::%s)*(?:::)?)\s*(\(.*\))?" % (IDENT, IDENT), s)
        if m and (m.group(2) is not None or "::" in s):
            return [r for w in m.group(1).split("::") if w for r in [self.word(w)] if r]
        if s in LITERAL_WORDS or PLACEHOLDER.match(s) or re.fullmatch(r"-?[\d.e+:,-]+", s):
            return []
        # paths and file names
        if "/" in s or re.search(r"\.(%s)$" % "|".join(EXTENSIONS), s):
            r = self.path(s)
            return [r] if r else []
        # a template (`Vec<D>`): the template's name
        m = re.fullmatch(r"(%s)<[\w, ]*>" % IDENT, s)
        if m:
            r = self.word(m.group(1))
            return [r] if r else []
        # Suite.Test (a test name) or a member (`P.x`): both names are in the code
        m = re.fullmatch(r"([A-Z]\w*)\.(\w+)", s)
        if m:
            return [r for w in m.groups() for r in [self.word(w)] if r]
        # section.key, section[N].key, name[N]
        if re.fullmatch(r"[a-z_]+(\[\d+\])?(\.[a-z_][a-z0-9_]*)+", s):
            r = self.case_key(s)
            return [r] if r else []
        m = re.fullmatch(r"(%s)\[\d+\]" % IDENT, s)
        if m:
            r = self.word(m.group(1))
            return [r] if r else []
        # an elided name (`…Finer`, `DISABLED_`): the part shown occurs in the code
        if "…" in s or s.endswith("_"):
            frags = [f for f in s.split("…") if f]
            if all(f in self.t.code_text for f in frags):
                return []
            return [(s, "no such text in the code")]
        # hyphenated names: HTML attributes the code writes, tools the scripts install
        if re.fullmatch(r"[\w]+(-[\w]+)+", s):
            if s in EXTERNAL or s in self.t.code_text or s in self.t.literal_text:
                return []
            return [(s, "not in the code, and not a listed outside tool")]
        if re.fullmatch(IDENT, s):
            r = self.word(s)
            return [r] if r else []
        return [(s, "a form this script does not know: add a rule")]

    def check_file(self, fname, label):
        with open(fname, encoding="utf-8") as fh:
            lines = fh.read().split("\n")
        fence = False
        open_span, open_line = None, 0
        block, block_line = "", 0  # a command line of a code block, joined across '\\'
        for no, line in enumerate(lines, 1):
            if line.lstrip().startswith("```"):
                fence = not fence
                continue
            if fence or (line.startswith("    ") and open_span is None and not line.lstrip().startswith("|")):
                # a code block (fenced, or indented by four spaces): its command lines are checked
                # as commands; nothing else in it is (TOML examples and outside tools' lines)
                if not block:
                    block_line = no
                block += " " + line.strip()
                if block.endswith("\\"):
                    block = block[:-1]
                    continue
                self.report_commands(label, block_line, block)
                block = ""
                continue
            text = line
            if open_span is not None:  # a span that began on an earlier line
                j = text.find("`")
                if j < 0:
                    open_span += " " + text.strip()
                    continue
                self.report(label, open_line, open_span + " " + text[:j].strip())
                open_span = None
                text = text[j + 1:]
            parts = text.split("`")
            for k in range(1, len(parts), 2):
                if k == len(parts) - 1:  # no closing backtick on this line
                    open_span, open_line = parts[k], no
                else:
                    self.report(label, no, parts[k])

    def report_commands(self, label, no, text):
        for part in re.split(r"&&|;", text):
            try:
                tokens = shlex.split(part, comments=True)
            except ValueError:
                tokens = part.split()
            tokens = ["boomsph" if re.fullmatch(r"(\./)?build/[\w-]+/boomsph", t) else t for t in tokens]
            if "boomsph" in tokens:
                found = self.command(tokens[tokens.index("boomsph"):])
            elif tokens and tokens[0].startswith(("build/", "./build/")):
                r = self.path(tokens[0].lstrip("./"))
                found = [r] if r else []
            elif tokens and tokens[0] in EXTERNAL:
                found = self.classify(part)  # an outside tool: its tree-path arguments
            else:
                found = []  # not a command (a TOML example, an unlisted tool's line)
            for name, why in found:
                self.problems.append((label, no, name, why))

    def report(self, label, no, span):
        for name, why in self.classify(span):
            self.problems.append((label, no, name, why))


def run_check(binary, root, docs):
    tree = Tree(root)
    c = Checker(tree, Binary(binary))
    files = [os.path.join(docs, "README.md")] + sorted(glob.glob(os.path.join(docs, "docs", "*.md")))
    for f in files:
        c.check_file(f, os.path.relpath(f, docs))
    return c.problems


def self_test(binary, root):
    """Rename a case key, a path and a function name in a copy of the docs: exactly those fail."""
    renames = [("boom.speed_ramp", "boom.speed_rampx"),
               ("src/core/passes.cpp", "src/core/passesx.cpp"),
               ("terms::smagorinsky", "terms::smagorinskyx")]
    expected = {"boom.speed_rampx", "src/core/passesx.cpp", "smagorinskyx"}
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copy(os.path.join(root, "README.md"), tmp)
        shutil.copytree(os.path.join(root, "docs"), os.path.join(tmp, "docs"))
        hits = {old: 0 for old, _ in renames}
        for f in [os.path.join(tmp, "README.md")] + glob.glob(os.path.join(tmp, "docs", "*.md")):
            with open(f, encoding="utf-8") as fh:
                text = fh.read()
            for old, new in renames:
                pat = re.compile(r"(?<=`)" + re.escape(old) + r"(?=[`(])")
                text, n = pat.subn(new, text)
                hits[old] += n
            with open(f, "w", encoding="utf-8") as fh:
                fh.write(text)
        for old, n in hits.items():
            if n == 0:
                print(f"self-test: the docs no longer hold `{old}`; pick another name to rename")
                return 1
        before = run_check(binary, root, root)
        after = run_check(binary, root, tmp)
    got = {name for _, _, name, _ in after} - {name for _, _, name, _ in before}
    for p in after:
        print("self-test: %s:%d: %s: %s" % p)
    if not after:
        print("self-test: FAILED: the check passed on docs with renamed names")
        return 1
    if got != expected:
        print(f"self-test: FAILED: expected the new failures {sorted(expected)}, got {sorted(got)}")
        return 1
    print(f"self-test: ok: the renamed names {sorted(expected)} were found missing, and nothing else")
    return 0


def main(argv):
    args = argv[1:]
    root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    docs = None
    mode_self = False
    pos = []
    i = 0
    while i < len(args):
        a = args[i]
        if a == "--self-test":
            mode_self = True
        elif a in ("--root", "--docs") and i + 1 < len(args):
            if a == "--root":
                root = args[i + 1]
            else:
                docs = args[i + 1]
            i += 1
        elif a in ("-h", "--help"):
            print(__doc__)
            return 0
        else:
            pos.append(a)
        i += 1
    if len(pos) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    binary = pos[0]
    if mode_self:
        return self_test(binary, root)
    problems = run_check(binary, root, docs or root)
    for p in problems:
        print("%s:%d: %s: %s" % p)
    if problems:
        print(f"check_doc_names: {len(problems)} name(s) in the docs do not exist")
        return 1
    print("check_doc_names: every backticked name in README.md and docs/*.md exists")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
