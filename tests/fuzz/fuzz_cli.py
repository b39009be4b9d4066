#!/usr/bin/env python3
"""\\brief Fuzz corpus of the grainlab CLI: malformed recipes, material data sets, Gmsh
meshes, DEM checkpoints, morphology libraries and label volumes, each run through the
command that reads it. Every case must end in a clean exit: no signal, no "internal
error", no exit code 2, a message on stderr for every non-zero exit, and the time limit
kept. Cases marked "must fail" (syntax and type errors, cuts inside a token, garbage,
non-finite or absurd values, cut binary files) must exit non-zero; a number that lies
inside its key's documented range (WIDE_RANGES) need not be refused; a byte flipped in a
binary file must be either detected (a clean non-zero exit) or harmless (the command's
output equals the one of the intact file).

usage: fuzz_cli.py --grainlab BIN --data DIR --work DIR [--seed S] [--per-base N]
                   [--timeout SEC] [--report FILE]

The corpus is generated from --seed (same seed, same cases); CI runs the default seed
(tests/CMakeLists.txt, `cli_fuzz_corpus`), a longer run uses more cases per base and
other seeds (docs/testing.md). Exit status: 0 when every case ends cleanly, 1 otherwise
(the failing cases are listed, each with the command to reproduce it).
"""
import argparse
import json
import os
import random
import re
import shutil
import signal
import struct
import subprocess
import sys
import time

ap = argparse.ArgumentParser()
ap.add_argument('--grainlab', required=True)
ap.add_argument('--data', required=True, help='tests/data')
ap.add_argument('--work', required=True)
ap.add_argument('--seed', type=int, default=1)
ap.add_argument('--per-base', type=int, default=24, help='mutations per base input and mutator family')
ap.add_argument('--timeout', type=float, default=60.0)
ap.add_argument('--report', default='')
a = ap.parse_args()

BIN = os.path.abspath(a.grainlab)
WORK = os.path.abspath(a.work)
DATA = os.path.abspath(a.data)
rng = random.Random(a.seed)
if os.path.isdir(WORK):
    shutil.rmtree(WORK)
os.makedirs(WORK)
ENV = dict(os.environ, OMP_NUM_THREADS='1', OMP_PROC_BIND='false')


def run(args, cwd=WORK, timeout=None):
    t0 = time.time()
    try:
        p = subprocess.run([BIN] + args, cwd=cwd, env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           timeout=timeout or a.timeout)
        return p.returncode, p.stdout.decode('utf-8', 'replace'), p.stderr.decode('utf-8', 'replace'), \
            time.time() - t0
    except subprocess.TimeoutExpired as e:
        return None, '', 'timeout', time.time() - t0


def setup(args, what):
    rc, out, err, _ = run(args, timeout=600)
    if rc != 0:
        sys.exit('fuzz_cli: setting up %s failed (exit %s): grainlab %s\n%s%s' % (what, rc, ' '.join(args), out, err))
    return out


# ---------------------------------------------------------------------------- bases
base = os.path.join(WORK, 'base')
os.makedirs(base)
B = lambda name: os.path.join(base, name)
setup(['grains', 'generate', '--kind', 'sphere', '--count', '2', '--cells-per-diameter', '8', '--nodes', '30',
       '-o', B('lib.h5')], 'a morphology library')
setup(['dem', 'pack', B('lib.h5'), '--grains', '4', '--settle-steps', '20', '--out', B('pack')], 'a DEM checkpoint')
setup(['dd', 'generate', 'elastic', '-o', B('data.h5'), '--young', '100e6', '--poisson', '0.3', '--components',
       '0', '1', '2', '--lo', '-1e-3', '-1e-3', '-1e-3', '--hi', '1e-3', '1e-3', '1e-3', '--points', '5'],
      'a material data set')

# A labelled volume in the raw form (docs/formats/label-volume.md): two boxes, labels 1 and 2.
nx, ny, nz = 12, 10, 10
vox = bytearray(nx * ny * nz)
for z in range(2, 8):
    for y in range(2, 8):
        for x in range(1, 5):
            vox[(z * ny + y) * nx + x] = 1
        for x in range(7, 11):
            vox[(z * ny + y) * nx + x] = 2
hdr = 'GRAINLAB-LABELS 1\ndims %d %d %d\nvoxel_size 1e-4 1e-4 1e-4\norigin 0 0 0\ndtype uint8\nendian little\nend\n' % (
    nx, ny, nz)
with open(B('labels.raw'), 'wb') as f:
    f.write(hdr.encode() + bytes(vox))

# A Gmsh 4.1 mesh: the unit square in 2x2 quads, curves "left" and "right", surface "domain".
MSH = """$MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
3
1 1 "left"
1 2 "right"
2 3 "domain"
$EndPhysicalNames
$Entities
0 2 1 0
1 0 0 0 0 1 0 1 1 0
2 1 0 0 1 1 0 1 2 0
1 0 0 0 1 1 0 1 3 0
$EndEntities
$Nodes
3 9 1 9
1 1 0 3
1
2
3
0 0 0
0 0.5 0
0 1 0
1 2 0 3
4
5
6
1 0 0
1 0.5 0
1 1 0
2 1 0 3
7
8
9
0.5 0 0
0.5 0.5 0
0.5 1 0
$EndNodes
$Elements
3 8 1 8
1 1 1 2
1 1 2
2 2 3
1 2 1 2
3 4 5
4 5 6
2 1 3 4
5 1 7 8 2
6 7 4 5 8
7 2 8 9 3
8 8 5 6 9
$EndElements
"""
with open(B('mesh.msh'), 'w') as f:
    f.write(MSH)
DD_GMSH = """version = 1
[mesh]
type = "gmsh"
file = "mesh.msh"
[load]
steps = 1
[[dirichlet]]
boundary = "left"
component = "x"
value = 0.0
[[dirichlet]]
boundary = "left"
component = "y"
value = 0.0
[[neumann]]
boundary = "right"
traction = [1.0e4, 0.0]
[data]
file = "data.h5"
[metric]
type = "isotropic"
young = 100.0e6
poisson = 0.3
[search]
index = "flat"
[solver]
max_iterations = 50
[output]
directory = "out"
"""
with open(B('dd_gmsh.toml'), 'w') as f:
    f.write(DD_GMSH)

# Every base must be accepted by the command that reads it: the oracle needs a good start.
BASE_CMDS = {
    'lab_recipe': lambda p: ['run', '--check', p],
    'dd_recipe': lambda p: ['dd', 'solve', p, '-o', os.path.join(os.path.dirname(p), 'out')],
    'checkpoint': lambda p: ['dem', 'info', p],
    'checkpoint_continue': lambda p: ['dem', 'continue', p, '--steps', '2', '--out',
                                      os.path.join(os.path.dirname(p), 'cont')],
    'library': lambda p: ['grains', 'info', p],
    'dataset': lambda p: ['dd', 'info', p],
    'labels': lambda p: ['grains', 'import', p, '-o', os.path.join(os.path.dirname(p), 'imported.h5'),
                         '--cells-per-diameter', '8', '--nodes', '30', '--min-voxels', '8'],
}
lab_recipes = [os.path.join(DATA, f) for f in ('lab_small.toml', 'lab_periodic.toml', 'lab_periodic_micropolar.toml')]
bases = [('lab_recipe', p) for p in lab_recipes] + [
    ('dd_recipe', B('dd_gmsh.toml')),
    ('checkpoint', B('pack/checkpoint.h5')),
    ('library', B('lib.h5')),
    ('dataset', B('data.h5')),
    ('labels', B('labels.raw')),
]
baseline = {}
for kind, p in bases + [('checkpoint_continue', B('pack/checkpoint.h5'))]:
    rc, out, err, _ = run(BASE_CMDS[kind](p))
    if rc != 0:
        sys.exit('fuzz_cli: the intact %s %s is refused (exit %s):\n%s%s' % (kind, p, rc, out, err))
    baseline[(kind, p)] = out

# ---------------------------------------------------------------------------- mutators
BAD_VALUES = ['nan', 'inf', '-inf', '1e300', '-1e300', '"text"', '[1, 2]', 'true', '9223372036854775807',
              '-9223372036854775808', '4294967297', '{ a = 1 }', '1979-05-27']


# The keys of the base recipes whose documented range holds one of the numbers of
# BAD_VALUES (docs/formats/lab-recipe.md and docs/formats/dd-recipe.md, "Ranges"):
# (base kind, key) -> (integers only, lo, hi), bounds inclusive (no number of BAD_VALUES
# lies on an open bound). Such a number in such a key is a valid value, not one that must
# be refused; the range of every other key holds none of them, so every value of
# BAD_VALUES given to it must be refused.
WIDE_RANGES = {
    ('lab_recipe', 'seed'): (True, 0, 2**63 - 1),          # [run] seed, [morphology] seed
    ('lab_recipe', 'snapshot_every'): (True, 0, 10**10),   # [output] steps
    ('lab_recipe', 'sample_every'): (True, 0, 10**10),
    ('lab_recipe', 'pressure'): (False, 0, 1e10),          # (0, 1e10] Pa
    ('lab_recipe', 'lateral_pressure'): (False, 0, 1e10),
    ('lab_recipe', 'normal_pressure'): (False, 0, 1e10),
    ('dd_recipe', 'seed'): (True, 0, 2**63 - 1),           # [solver] seed
    ('dd_recipe', 'young'): (False, 1e-6, 1e13),           # [metric], [reference] young [Pa]
}


def in_documented_range(kind, key, v):
    """Whether the TOML literal v (one of BAD_VALUES) is a value the key accepts: a number
    inside the key's range of WIDE_RANGES (an integer key takes integer literals only)."""
    r = WIDE_RANGES.get((kind, key))
    if r is None:
        return False
    integers_only, lo, hi = r
    try:
        x = int(v)
    except ValueError:
        if integers_only:
            return False
        try:
            x = float(v)
        except ValueError:
            return False
    return lo <= x <= hi  # False for nan and +-inf


def toml_lines(text):
    return text.split('\n')


def mut_value(text, kind):
    """A value replaced by one of BAD_VALUES: a string key gets a non-string, a number key
    a non-finite or absurd number or a string. The third item says whether the value must
    be refused: always, unless it is a number inside the key's documented range
    (WIDE_RANGES: a pressure of 4294967297 Pa, a seed of 2^63 - 1)."""
    lines = toml_lines(text)
    idx = [i for i, l in enumerate(lines) if re.match(r'^\s*\w+\s*=\s*[-0-9."]', l)]
    i = rng.choice(idx)
    key, val = [t.strip() for t in lines[i].split('=', 1)]
    choices = [v for v in BAD_VALUES if not (val.startswith('"') and v.startswith('"'))]
    v = rng.choice(choices)
    lines[i] = '%s = %s' % (key, v)
    valid = in_documented_range(kind, key, v)
    return '\n'.join(lines), 'value of %s -> %s%s' % (key, v, ' (in its range)' if valid else ''), not valid


def mut_unknown_key(text):
    lines = toml_lines(text)
    idx = [i for i, l in enumerate(lines) if re.match(r'^\s*\w+\s*=', l)]
    i = rng.choice(idx)
    key = lines[i].split('=')[0].strip()
    lines[i] = lines[i].replace(key, key + 'x', 1)
    return '\n'.join(lines), 'key %s misspelt' % key


def mut_syntax(text):
    lines = toml_lines(text)
    idx = [i for i, l in enumerate(lines) if re.match(r'^\s*\w+\s*=', l)]
    i = rng.choice(idx)
    choice = rng.randrange(5)
    if choice == 0:
        lines[i] = lines[i].replace('=', '', 1)
        what = 'missing ='
    elif choice == 1:
        lines[i] = lines[i].split('=')[0] + '='
        what = 'missing value'
    elif choice == 2:
        lines.insert(i + 1, lines[i])
        what = 'duplicated key'
    elif choice == 3:
        lines[i] = '[' + lines[i]
        what = 'broken table header'
    else:
        lines[i] = lines[i] + ' "'
        what = 'unterminated string'
    return '\n'.join(lines), what + ' at line %d' % (i + 1)


def mut_cut_token(text):
    """The file cut in the middle of a value (a TOML syntax error or a missing key)."""
    lines = toml_lines(text)
    idx = [i for i, l in enumerate(lines) if re.match(r'^\s*\w+\s*=\s*\S', l)]
    i = rng.choice(idx)
    cut = lines[i].index('=') + 1
    return '\n'.join(lines[:i] + [lines[i][:cut]]), 'cut inside line %d' % (i + 1)


def mut_garbage(text):
    """Bytes no TOML value or key may hold, inserted into the key or the value (outside
    strings and comments) of a key = value line."""
    lines = toml_lines(text)
    idx = [i for i, l in enumerate(lines) if re.match(r'^\s*\w+\s*=\s*[-0-9.tf\[]', l)]
    i = rng.choice(idx)
    code = lines[i].split('#')[0].rstrip()
    pos = rng.randrange(1, len(code) + 1)
    junk = ''.join(rng.choice(['\x00', '\xff', '\x80', '\x1b', '=', '"', '[', '}']) for _ in range(rng.randint(1, 3)))
    lines[i] = code[:pos] + junk + code[pos:]
    data = '\n'.join(lines).encode('utf-8', 'surrogateescape')
    data = data.replace('\xff'.encode(), b'\xff').replace('\x80'.encode(), b'\x80')
    return data, 'garbage %r at column %d of line %d' % (junk, pos, i + 1)


REQUIRED_TABLES = ['[[stage]]', '[mesh]', '[data]']


def mut_drop_table(text):
    """Every table of one required kind ([[stage]] of a lab recipe, [mesh] or [data] of a dd
    recipe) removed with its keys."""
    lines = toml_lines(text)
    heads = [i for i, l in enumerate(lines) if re.match(r'^\s*\[', l)]
    present = sorted({lines[i].strip() for i in heads if lines[i].strip() in REQUIRED_TABLES})
    name = rng.choice(present)
    keep, skip = [], False
    for i, l in enumerate(lines):
        if i in heads:
            skip = l.strip() == name
        if not skip:
            keep.append(l)
    return '\n'.join(keep), 'every %s removed' % name


def mut_cut_binary(data):
    pos = rng.randrange(1, len(data) - 1)
    return data[:pos], 'cut at byte %d of %d' % (pos, len(data))


def mut_flip_binary(data):
    b = bytearray(data)
    n = rng.randint(1, 3)
    where = []
    for _ in range(n):
        pos = rng.randrange(len(b))
        bit = rng.randrange(8)
        b[pos] ^= 1 << bit
        where.append('%d.%d' % (pos, bit))
    return bytes(b), 'bits flipped at ' + ','.join(where)


def mut_zero_block(data):
    b = bytearray(data)
    pos = rng.randrange(len(b))
    n = rng.choice([8, 64, 512])
    b[pos:pos + n] = bytes(min(n, len(b) - pos))
    return bytes(b), 'zeroed %d bytes at %d' % (n, pos)


def mut_raw_header(data):
    """A header line of the raw label volume changed."""
    head, sep, rest = data.partition(b'end\n')
    lines = head.decode().split('\n')
    i = rng.randrange(len(lines) - 1)
    parts = lines[i].split()
    choice = rng.randrange(4)
    if choice == 0 and len(parts) > 1:
        # values no line accepts (an origin may be any finite number)
        bad = ['nan', 'x', '1e400', '-inf'] if parts[0] == 'origin' else \
            ['-1', '0', 'nan', '4294967297', '1e300', 'x', '99999999', '2.5']
        parts[rng.randrange(1, len(parts))] = rng.choice(bad)
        what = 'value in line %r' % lines[i]
    elif choice == 1:
        parts = parts[:1]
        what = 'values of %r removed' % lines[i]
    elif choice == 2:
        parts[0] = parts[0] + 'x'
        what = 'key of %r misspelt' % lines[i]
    else:
        lines.pop(i)
        return ('\n'.join(lines)).encode() + sep + rest, 'line %r removed' % parts[0]
    lines[i] = ' '.join(parts)
    return ('\n'.join(lines)).encode() + sep + rest, what


def mut_msh(text):
    """A line of the Gmsh mesh changed: a count, a tag, a coordinate or a node of an element."""
    lines = text.split('\n')
    body = [i for i, l in enumerate(lines) if l and not l.startswith('$') and not l.startswith('4.1')]
    i = rng.choice(body)
    parts = lines[i].split()
    choice = rng.randrange(4)
    if choice == 0:
        j = rng.randrange(len(parts))
        parts[j] = rng.choice(['-1', '0', '99', '2147483648', 'nan', 'x', '1e300'])
        what = 'token %d of line %d -> %s' % (j, i + 1, parts[j])
        lines[i] = ' '.join(parts)
    elif choice == 1:
        lines.pop(i)
        what = 'line %d removed' % (i + 1)
    elif choice == 2:
        lines = lines[:i]
        what = 'cut before line %d' % (i + 1)
    else:
        parts = parts[:-1]
        what = 'last token of line %d removed' % (i + 1)
        lines[i] = ' '.join(parts)
    return '\n'.join(lines), what


# (family, mutator, "must fail": exit 0 is a failure; else exit 0 must give the intact output;
# mut_value decides per case, see WIDE_RANGES)
TEXT_MUTATORS = [('value', mut_value, True), ('unknown_key', mut_unknown_key, True), ('syntax', mut_syntax, True),
                 ('cut', mut_cut_token, True), ('garbage', mut_garbage, True), ('drop_table', mut_drop_table, True)]
BIN_MUTATORS = [('cut', mut_cut_binary, True), ('flip', mut_flip_binary, False), ('zero', mut_zero_block, False)]

cases = []  # (name, kind, file, must_fail, what)
for kind, p in bases:
    stem = '%s_%s' % (kind, os.path.splitext(os.path.basename(p))[0])
    raw = open(p, 'rb').read()
    if kind in ('lab_recipe', 'dd_recipe'):
        muts = TEXT_MUTATORS
    elif kind == 'labels':  # the voxels carry no checksum: any label values are a valid volume
        muts = [('cut', mut_cut_binary, True), ('header', mut_raw_header, True)]
    else:
        muts = BIN_MUTATORS
    for fam, fn, must_fail in muts:
        for n in range(a.per_base):
            d = os.path.join(WORK, 'cases', '%s_%s_%03d' % (stem, fam, n))
            os.makedirs(d)
            case_must_fail = must_fail
            if kind in ('lab_recipe', 'dd_recipe'):
                if fn is mut_value:  # the key's range decides whether the value must be refused
                    text, what, case_must_fail = fn(raw.decode(), kind)
                else:
                    text, what = fn(raw.decode())
                data = text if isinstance(text, bytes) else text.encode()
            else:
                data, what = fn(raw)
            target = os.path.join(d, os.path.basename(p))
            with open(target, 'wb') as f:
                f.write(data)
            if kind == 'dd_recipe':  # the recipe's neighbours, intact
                for extra in ('mesh.msh', 'data.h5'):
                    shutil.copy(B(extra), d)
            cases.append((os.path.basename(d), kind, target, p, case_must_fail, what))
# Mesh mutations go through the dd recipe that names the mesh.
for n in range(a.per_base * 2):
    d = os.path.join(WORK, 'cases', 'mesh_%03d' % n)
    os.makedirs(d)
    text, what = mut_msh(MSH)
    with open(os.path.join(d, 'mesh.msh'), 'w') as f:
        f.write(text)
    shutil.copy(B('dd_gmsh.toml'), d)
    shutil.copy(B('data.h5'), d)
    cases.append((os.path.basename(d), 'dd_recipe', os.path.join(d, 'dd_gmsh.toml'), B('dd_gmsh.toml'), False, what))
# Checkpoint flips also go through `dem continue` (reads every array, then steps).
for n in range(a.per_base):
    d = os.path.join(WORK, 'cases', 'checkpoint_continue_%03d' % n)
    os.makedirs(d)
    data, what = mut_flip_binary(open(B('pack/checkpoint.h5'), 'rb').read())
    with open(os.path.join(d, 'checkpoint.h5'), 'wb') as f:
        f.write(data)
    cases.append((os.path.basename(d), 'checkpoint_continue', os.path.join(d, 'checkpoint.h5'),
                  B('pack/checkpoint.h5'), False, what))

# ---------------------------------------------------------------------------- run
failures = []
t_start = time.time()
results = []
for i, (name, kind, target, origin, must_fail, what) in enumerate(cases):
    args = BASE_CMDS[kind](target)
    rc, out, err, dt = run(args, cwd=os.path.dirname(target))
    problem = None
    if rc is None:
        problem = 'did not end within %.0f s' % a.timeout
    elif rc < 0:
        problem = 'killed by signal %s' % signal.Signals(-rc).name
    elif 'internal error' in err or rc == 2:
        problem = 'internal error (exit %d)' % rc
    elif rc != 0 and not err.strip():
        problem = 'exit %d without a message' % rc
    elif rc == 0 and must_fail:
        problem = 'accepted (exit 0)'
    elif rc == 0 and kind not in ('dd_recipe', 'checkpoint_continue') and \
            out.replace(os.path.dirname(target), '@') != baseline[(kind, origin)].replace(os.path.dirname(origin), '@'):
        problem = 'accepted with an output that differs from the intact file\'s'
    results.append({'case': name, 'kind': kind, 'mutation': what, 'exit': rc, 'seconds': round(dt, 3),
                    'message': err.strip().split('\n')[-1][:300] if err else ''})
    if problem:
        failures.append((name, what, problem, 'cd %s && %s %s' % (os.path.dirname(target), BIN, ' '.join(args)),
                         (err or out).strip()[-400:]))
    if (i + 1) % 50 == 0 or i + 1 == len(cases):
        el = time.time() - t_start
        print('[fuzz] %d/%d cases, %.1f cases/s, ETA %.0f s, %d failing' % (
            i + 1, len(cases), (i + 1) / el, (len(cases) - i - 1) * el / (i + 1), len(failures)), flush=True)

exits = {}
for r in results:
    exits[str(r['exit'])] = exits.get(str(r['exit']), 0) + 1
summary = {'seed': a.seed, 'cases': len(cases), 'failing': len(failures), 'exit_codes': exits,
           'seconds': round(time.time() - t_start, 1)}
print(json.dumps(summary))
if a.report:
    with open(a.report, 'w') as f:
        json.dump({'summary': summary, 'cases': results}, f, indent=1)
for name, what, problem, cmd, msg in failures:
    print('FAIL %s (%s): %s\n  reproduce: %s\n  %s' % (name, what, problem, cmd, msg.replace('\n', '\n  ')))
sys.exit(1 if failures else 0)
