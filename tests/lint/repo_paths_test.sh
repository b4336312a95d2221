#!/usr/bin/env bash
# The repository stands alone, and what it names exists. Arguments: the source tree, the octosim
# binary (for the --help of every subcommand). Three checks:
#  (a) no committed file, and no --help text, names a document kept outside the repository (the
#      names are listed below in pieces, so that this file does not name them itself);
#  (b) every repository path named in the Markdown documents (README.md, docs/, any other *.md),
#      the --help texts and the code's comments (server/ web/ tests/ scripts/ deploy/,
#      CMakeLists.txt, Dockerfile) is committed: a file, or a folder holding one (web/vendor/ is
#      third-party and left out);
#  (c) every equation number, "(47)", that those comments or the documentation cite appears in
#      docs/model.md (a range there, "(56)–(87)", gives every number in it).
# A path is a token that starts with a top-level folder (server/ web/ docs/ tests/ scripts/ api/
# db/ deploy/), not preceded by a letter, digit, '.', '/', '-', '$', '~', '@' or ':' (so URLs,
# build/tests/… and /api/… routes are not paths), and made of letters, digits and . _ - / + @.
# {a,b} is expanded, each alternative checked. A path that is not committed as written passes
# when it holds a placeholder and some committed path matches it: <name>, … and * stand for any
# text within one segment, and so does a word of capitals (N in db/00N_….sql, SPEC in SPEC.json).
# An equation number is a parenthesised integer 1..199 at the start of a comment or after a space
# or one of , ; : ( [ – — - / (so f(1), χ²(15), 15(2) and HTTP statuses are not equations).
# Each failure names the file, the line and what is missing.
set -u
root=${1:?usage: repo_paths_test.sh SOURCE_TREE OCTOSIM_BINARY}
bin=${2:?usage: repo_paths_test.sh SOURCE_TREE OCTOSIM_BINARY}
case $bin in /*) ;; *) bin=$PWD/$bin ;; esac
cd "$root" || exit 1
command -v python3 >/dev/null || { echo "FAIL: python3 not found: scripts/install-deps.sh test"; exit 1; }
[ -x "$bin" ] || { echo "FAIL: $bin is not an executable octosim"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Every subcommand's --help, recursively (octosim, octosim run, octosim sweep, octosim sweep run, …),
# one file each, named after the command line.
help_fail=0
collect_help() {
  local out name
  name="octosim${*:+ $*}"
  if ! out=$("$bin" "$@" --help 2>&1); then
    echo "FAIL $name --help exits non-zero"
    help_fail=1
    return
  fi
  printf '%s\n' "$out" >"$tmp/$name --help"
  local sub
  # CLI11 lists a subcommand as "  name   description", or, under a command whose subcommands
  # print their own options, as "name" alone on its line.
  for sub in $(awk '/^Subcommands:/ { on = 1; next }
                    on && (/^  [a-z][a-z0-9_-]*   *[^ ]/ || /^[a-z][a-z0-9_-]*$/) { print $1 }' <<<"$out"); do
    collect_help "$@" "$sub"
  done
}
collect_help
[ -s "$tmp/octosim --help" ] || { echo "FAIL: no --help text from $bin"; exit 1; }

python3 - "$tmp" <<'PY'
import os, re, subprocess, sys

help_dir = sys.argv[1]
try:
    files = subprocess.run(['git', 'ls-files', '-z'], capture_output=True, check=True).stdout.decode().split('\0')
    files = [f for f in files if f]
except (OSError, subprocess.CalledProcessError):  # a source tree without git: what is on disk
    files = []
    for d, dirs, names in os.walk('.'):
        dirs[:] = [x for x in dirs if not x.startswith('.') and x != 'node_modules' and not x.startswith('build')]
        files += [os.path.relpath(os.path.join(d, n), '.') for n in names]
if len(files) < 100:
    print(f"FAIL: only {len(files)} files in the repository")
    sys.exit(1)
committed = set(files)
folders = {f.rsplit('/', i)[0] for f in files for i in range(1, f.count('/') + 1)}
known = committed | folders

def read_text(path):
    try:
        with open(path, 'rb') as fh:
            data = fh.read()
    except OSError:
        return None
    if b'\0' in data:
        return None
    try:
        return data.decode('utf-8')
    except UnicodeDecodeError:
        return None

texts = {f: read_text(f) for f in files}
helps = {}
for name in sorted(os.listdir(help_dir)):
    with open(os.path.join(help_dir, name), encoding='utf-8', errors='replace') as fh:
        helps[name] = fh.read()

failures = []
def fail(where, line, what):
    failures.append(f"FAIL {where}:{line}: {what}")

# (a) Documents kept outside the repository.
outside = [n + '.md' for n in ('MODEL_AND_' + 'CONTROL', 'PROD' + 'UCT', 'STY' + 'LE')] + ['..' + '/shared/']
def check_outside(where, text):
    for n, line in enumerate(text.split('\n'), 1):
        for name in outside:
            if name in line:
                fail(where, n, f"names {name}, which is not in the repository")
for f, t in texts.items():
    if t is not None:
        check_outside(f, t)
for name, t in helps.items():
    check_outside(name, t)

# Comments of the code, line by line.
C_LIKE = ('.cpp', '.hpp', '.h', '.c', '.js', '.mjs', '.css')
HASH = ('.sh', '.py', '.cmake', '.yaml', '.yml', '.sbatch', '.toml', '.conf')
def comments(path, text):
    out = []
    lines = text.split('\n')
    if path.endswith(C_LIKE):
        in_block = False
        for n, line in enumerate(lines, 1):
            rest = line
            while True:
                if in_block:
                    end = rest.find('*/')
                    if end < 0:
                        out.append((n, rest))
                        break
                    out.append((n, rest[:end]))
                    rest, in_block = rest[end + 2:], False
                    continue
                m = re.search(r'(?:^|(?<=\s))(//|/\*)', rest)
                if not m:
                    break
                if m.group(1) == '//':
                    out.append((n, rest[m.end():]))
                    break
                rest, in_block = rest[m.end():], True
    elif path.endswith('.html'):
        for m in re.finditer(r'<!--(.*?)-->', text, re.S):
            first = text.count('\n', 0, m.start()) + 1
            for i, piece in enumerate(m.group(1).split('\n')):
                out.append((first + i, piece))
    elif path.endswith('.sql'):
        for n, line in enumerate(lines, 1):
            m = re.search(r'--(.*)', line)
            if m:
                out.append((n, m.group(1)))
    elif path.endswith(HASH) or os.path.basename(path) in ('CMakeLists.txt', 'Dockerfile') or \
            (lines and lines[0].startswith('#!')):
        for n, line in enumerate(lines, 1):
            if n == 1 and line.startswith('#!'):
                continue
            m = re.search(r'(?:^|(?<=\s))#(.*)', line)
            if m:
                out.append((n, m.group(1)))
    return out

CODE_ROOTS = ('server/', 'web/', 'tests/', 'scripts/', 'deploy/')
code = [f for f in files if (f.startswith(CODE_ROOTS) and not f.startswith('web/vendor/')
                             or f in ('CMakeLists.txt', 'Dockerfile')) and texts.get(f) is not None]
docs = [f for f in files if f.endswith('.md') and not f.startswith('web/vendor/') and texts.get(f) is not None]
code_comments = {f: comments(f, texts[f]) for f in code}

# (b) Repository paths.
TOPS = 'server|web|docs|tests|scripts|api|db|deploy'
PATH = re.compile(r'(?<![\w./~$@:-])(?:' + TOPS + r')/(?:[\w.\-/<>…*+@]|\{[^}\s]*\})*')
def expansions(token):
    m = re.search(r'\{([^}]*)\}', token)
    if not m:
        return [token]
    return [x for alt in m.group(1).split(',') for x in expansions(token[:m.start()] + alt + token[m.end():])]
PLACEHOLDER = re.compile(r'<[^<>/]*>|…|\*|(?<![A-Za-z])[A-Z]+(?![a-z])')
def pattern(path):
    out, last = '', 0
    for m in PLACEHOLDER.finditer(path):
        wild = '[^/]*' if m.group(0) in ('…', '*') else '[^/]+'
        out += re.escape(path[last:m.start()]) + wild
        last = m.end()
    return None if last == 0 else re.compile(out + re.escape(path[last:]))
def exists(path):
    path = path.rstrip('/')
    if path in known:
        return True
    p = pattern(path)
    return p is not None and any(p.fullmatch(k) for k in known)
checked_paths = 0
def check_paths(where, numbered_lines):
    global checked_paths
    for n, text in numbered_lines:
        for m in PATH.finditer(text):
            token = m.group(0).rstrip('.,:;-')
            for path in expansions(token):
                checked_paths += 1
                if not exists(path):
                    fail(where, n, f"names {path}, which is not in the repository")
for f in docs:
    check_paths(f, enumerate(texts[f].split('\n'), 1))
for name, t in helps.items():
    check_paths(name, enumerate(t.split('\n'), 1))
for f, cs in code_comments.items():
    check_paths(f, cs)

# (c) Equation numbers.
model = texts.get('docs/model.md')
if model is None:  # one failure, not one per citation
    fail('docs/model.md', 0, "missing: the model document that the code's equation numbers refer to")
EQ = re.compile(r'(?:^|(?<=[\s,;:(\[–—/-]))\((\d{1,3})\)')
given = set()
for m in [] if model is None else re.finditer(r'\((\d{1,3})\)\s*(?:–|—|--|-)\s*\((\d{1,3})\)', model):
    given.update(range(int(m.group(1)), int(m.group(2)) + 1))
given.update(int(m.group(1)) for m in EQ.finditer(model or ''))
cited = 0
def check_equations(where, numbered_lines):
    global cited
    for n, text in numbered_lines:
        for m in EQ.finditer(text):
            k = int(m.group(1))
            if not 1 <= k <= 199:
                continue
            cited += 1
            if model is not None and k not in given:
                fail(where, n, f"cites ({k}), which docs/model.md does not give")
for f, cs in code_comments.items():
    check_equations(f, cs)
for f in docs:
    if f != 'docs/model.md':
        check_equations(f, enumerate(texts[f].split('\n'), 1))

for line in failures:
    print(line)
print(f"{'FAIL' if failures else 'ok  '} {len(files)} files, {len(helps)} --help texts: {checked_paths} paths, "
      f"{cited} equation citations checked; {len(failures)} failures")
sys.exit(1 if failures else 0)
PY
status=$?
[ $help_fail -eq 0 ] || status=1
exit $status
