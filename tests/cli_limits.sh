#!/usr/bin/env bash
# \brief cli_limits.sh CASE GRAINLAB WORK [BENCH]: one bad input of issue #24
#        (items 3, 4, 5, 7, 9) given to the CLI. A refusal case passes when the command
#        exits 1 (bad input), its output matches the case's regex (the key, the value and
#        the range, or the estimate and the memory available) and it names no "internal
#        error" and no signal; a warning case passes when it exits 0 with the warning.
#        Every case is fast: the refusals happen before anything large is built.
set -u
case_name="$1"; grainlab="$2"; work="$3/$1"; bench="${4:-}"
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1

# expect_refusal REGEX COMMAND...: exit 1, REGEX in the output, no internal error.
expect_refusal() {
  local regex="$1"; shift
  local out rc
  out="$("$@" 2>&1)"; rc=$?
  echo "$out"
  [ "$rc" -eq 1 ] || { echo "cli_limits $case_name: exit $rc, expected 1 (bad input)"; exit 1; }
  if echo "$out" | grep -Eq "internal error|Segmentation fault|Aborted|terminate called|core dumped"; then
    echo "cli_limits $case_name: an internal error or a crash"; exit 1
  fi
  echo "$out" | grep -Eq -- "$regex" || { echo "cli_limits $case_name: output does not match '$regex'"; exit 1; }
  echo "cli_limits $case_name: exit 1 with the expected message"
}
# expect_warning REGEX COMMAND...: exit 0 and REGEX in the output.
expect_warning() {
  local regex="$1"; shift
  local out rc
  out="$("$@" 2>&1)"; rc=$?
  echo "$out"
  [ "$rc" -eq 0 ] || { echo "cli_limits $case_name: exit $rc, expected 0"; exit 1; }
  echo "$out" | grep -Eq -- "$regex" || { echo "cli_limits $case_name: output does not match '$regex'"; exit 1; }
}

# A small lab recipe; lab_recipe KEY_LINES_OF_STAGE_1 [EXTRA_TABLES] [MORPHOLOGY_TABLE].
lab_recipe() {
  local stage1="$1" extra="${2:-}" morph="${3:-kind = \"sphere\"
count = 1
diameter = 1e-3
cells_per_diameter = 10
nodes = 50}"
  cat > r.toml <<TOML
version = 1
[run]
name = "limits"
[morphology]
$morph
$extra
[[stage]]
type = "insert"
$stage1
[[stage]]
type = "consolidate"
name = "iso"
pressure = 5e4
TOML
}
small_library() { "$grainlab" grains generate --kind sphere --count 1 --cells-per-diameter 8 --nodes 30 -o lib.h5 >/dev/null; }
small_checkpoint() {
  small_library
  "$grainlab" dem pack lib.h5 --grains 8 --settle-steps 10 --out pack >/dev/null || exit 1
}
# A raw label volume (docs/formats/label-volume.md) of 12^3 uint8 voxels (x fastest):
# label_volume 'AWK_EXPRESSION' where the expression of i, j, k is the voxel's label (0-9).
label_volume() {
  { printf 'GRAINLAB-LABELS 1\ndims 12 12 12\nvoxel_size 1e-05 1e-05 1e-05\norigin 0 0 0\ndtype uint8\nendian little\nend\n'
    awk "function box(i, j, k, lo, hi) { return i >= lo && i < hi && j >= lo && j < hi && k >= lo && k < hi }
         BEGIN { for (k = 0; k < 12; ++k) for (j = 0; j < 12; ++j) for (i = 0; i < 12; ++i) printf \"%d\", $1 }" |
      tr '0123456789' '\000\001\002\003\004\005\006\007\010\011'; } > vol.raw
}
dd_recipe() {  # dd_recipe MESH_TABLE: a Cauchy recipe on data.h5
  cat > d.toml <<TOML
version = 1
[mesh]
$1
[[dirichlet]]
boundary = "xmin"
component = "x"
value = 0.0
[data]
file = "data.h5"
[metric]
young = 100e6
poisson = 0.3
TOML
}
gmsh_square() {  # gmsh_square NODE_COUNT EXTRA_ELEMENT: two quads on the unit square
  local n="$1" extra="${2:-}" count=2
  [ -n "$extra" ] && count=3
  cat > m.msh <<MSH
\$MeshFormat
4.1 0 8
\$EndMeshFormat
\$Entities
0 0 1 0
1 0 0 0 1 1 0 0 0
\$EndEntities
\$Nodes
1 6 1 6
2 1 0 $n
1
2
3
4
5
6
0 0 0
0.5 0 0
1 0 0
0 1 0
0.5 1 0
1 1 0
\$EndNodes
\$Elements
1 $count 1 $count
2 1 3 $count
1 1 2 5 4
2 2 3 6 5
$extra
\$EndElements
MSH
}

case "$case_name" in
# Item 4: integers wrap silently.
lab_grains_wrap)
  lab_recipe "grains = 4294967316"
  expect_refusal "\[\[stage\]\] #1 key 'grains' = 4294967316 is out of range \[1, 2147483647\]" "$grainlab" run r.toml --check ;;
lab_negative_seed)
  lab_recipe "grains = 20" "" "kind = \"sphere\"
count = 1
seed = -3"
  expect_refusal "\[morphology\] key 'seed' = -3 is out of range \[0, 9223372036854775807\]" "$grainlab" run r.toml --check ;;
sample_regions_wrap)
  small_checkpoint
  expect_refusal "--regions 'boxes:4294967298x1x1': count x = 4294967298 is out of range \[1, 64\]" \
    "$grainlab" sample pack/checkpoint.h5 --regions boxes:4294967298x1x1 -o s.h5 ;;
dd_cells_not_integer)
  "$grainlab" dd generate elastic -o data.h5 >/dev/null || exit 1
  dd_recipe 'type = "rectangle"
size = [1.0, 1.0]
cells = [4.5, 2]'
  expect_refusal "\[mesh\] key 'cells' entry 1 = 4.5 is not an integer" "$grainlab" dd solve d.toml --check ;;
# Item 5: huge finite values.
lab_hold_huge)
  lab_recipe "grains = 20"
  printf '[[stage]]\ntype = "hold"\nname = "wait"\ntime = 1e300\n' >> r.toml
  expect_refusal "lab stage 'wait' \(hold\): time = 1e\+300 is out of range; allowed: \(0, 1000\] s" "$grainlab" run r.toml --check ;;
lab_density_huge)
  lab_recipe "grains = 20" "[material]
density = 1e300"
  expect_refusal "\[material\] key 'density' = 1e\+300 is out of range \[1, 100000\] kg/m\^3" "$grainlab" run r.toml --check ;;
lab_kn_huge)
  lab_recipe "grains = 20" "[material]
kn = 1e300"
  expect_refusal "\[material\] key 'kn' = 1e\+300 is out of range \[1e-06, 1e\+12\] N/m" "$grainlab" run r.toml --check ;;
lab_pressure_huge)
  lab_recipe "grains = 20"
  sed -i 's/pressure = 5e4/pressure = 1e300/' r.toml
  expect_refusal "lab stage 'iso' \(consolidate\): pressure = 1e\+300 is out of range; allowed: > 0 Pa and <= 1e10 Pa" "$grainlab" run r.toml --check ;;
lab_friction_huge)
  lab_recipe "grains = 20"
  sed -i 's/pressure = 5e4/pressure = 5e4\nfriction = 1e300/' r.toml
  expect_refusal "friction = 1e\+300 is out of range; allowed: \[0, 10\]" "$grainlab" run r.toml --check ;;
lab_dt_tiny)
  lab_recipe "grains = 20" "[engine]
dt = 1e-300"
  expect_refusal "\[engine\] key 'dt' = 1e-300 is out of range: 0 \(automatic\) or \[1e-12, 1\] s" "$grainlab" run r.toml --check ;;
dd_dirichlet_huge)
  # Issue #24: a displacement of -2^63 m was accepted (the dd recipe had no ranges).
  "$grainlab" dd generate elastic -o data.h5 >/dev/null || exit 1
  dd_recipe 'type = "rectangle"
size = [1.0, 1.0]
cells = [2, 2]'
  sed -i 's/^value = 0.0$/value = -9223372036854775808/' d.toml
  expect_refusal "\[\[dirichlet\]\] #1 key 'value' = -9.223372037e\+18 is out of range \[-1000000000, 1000000000\] m" \
    "$grainlab" dd solve d.toml --check ;;
dem_pack_mu_huge)
  small_library
  expect_refusal "dem pack: --mu = 1e\+300 is out of range \[0, 10\]" "$grainlab" dem pack lib.h5 --grains 8 --mu 1e300 --out p ;;
# Item 3: sizes refused up front with the estimate and the memory available.
lab_grains_memory)
  lab_recipe "grains = 2000000000
max_attempts = 2000000000"
  expect_refusal "key 'grains' = 2000000000 grains needs about .* of memory; this machine has .* available" "$grainlab" run r.toml --check ;;
grains_count_memory)
  expect_refusal "--count = 1000000 morphologies of 400 cells per diameter needs about .* of memory; this machine has .* available" \
    "$grainlab" grains generate --count 1000000 --cells-per-diameter 400 -o x.h5 ;;
dd_generate_points_memory)
  # Issue #24: dd generate --points had no memory estimate before the data set was built.
  export GRAINLAB_MEMORY_LIMIT=100000000
  expect_refusal "dd generate elastic: --points 200 \(8000000 rows of 14 values\) needs about .* of memory; this machine has 95.4 MiB available" \
    "$grainlab" dd generate elastic --noise 0.01 --points 200 -o x.h5
  expect_refusal "dd generate micropolar: --points 1000 \(1e\+18 rows of 12 values\) needs about .* of memory; this machine has .* available" \
    "$grainlab" dd generate micropolar --points 1000 -o x.h5
  expect_refusal "dd generate micropolar_plastic: --points 2000000000 .* needs about .* of memory" \
    "$grainlab" dd generate micropolar_plastic --points 2000000000 --lo -1e-2 --hi 1e-2 -o x.h5
  expect_refusal "dd generate micropolar_plastic: --lo / --step = 1e\+300 strain steps is out of range \[-1e9, 1e9\]" \
    "$grainlab" dd generate micropolar_plastic --lo 1 --hi 1 --step 1e-300 -o x.h5
  [ ! -e x.h5 ] || { echo "cli_limits $case_name: x.h5 written"; exit 1; } ;;
dd_path_steps_wrap)
  # Issue #24: a step of 2^-32 of the peak gave 2^32 steps, wrapped to 1 by an int cast.
  expect_refusal "J2 cycle: steps peak / step = 4294967296 exceeds 1000000 \(the most steps of one cycle\)" \
    "$grainlab" dd generate j2 -o j.h5 --peaks 1 --step 2.3283064365386963e-10
  "$grainlab" dd generate elastic -o data.h5 --points 3 >/dev/null || exit 1
  expect_refusal "material-point path: steps \|peak\| / step = 4294967296 exceeds 1000000" \
    "$grainlab" dd drive data.h5 --young 1e8 --peak 1 --step 2.3283064365386963e-10 -o drive ;;
grains_vertices_huge)
  expect_refusal "--vertices = 2000000000 is out of range \[4, 100000\]" \
    "$grainlab" grains generate --kind polyhedron --vertices 2000000000 -o x.h5 ;;
dem_pack_grains_memory)
  small_library
  expect_refusal "dem pack: --grains = 2000000000 grains needs about .* available" "$grainlab" dem pack lib.h5 --grains 2000000000 --out p ;;
dem_clone_copies)
  small_checkpoint
  expect_refusal "clone_specimen: copies = 1000000000 x 8 grains = 8000000000 grains is out of range" \
    "$grainlab" dem clone pack/checkpoint.h5 --copies 1000000000 -o c.h5 ;;
dem_clone_memory)
  small_checkpoint
  expect_refusal "clone_specimen: copies = 200000000 x 8 = 1600000000 grains needs about .* available" \
    "$grainlab" dem clone pack/checkpoint.h5 --copies 200000000 -o c.h5 ;;
gmsh_negative_nodes)
  "$grainlab" dd generate elastic -o data.h5 >/dev/null || exit 1
  gmsh_square -1
  dd_recipe 'type = "gmsh"
file = "m.msh"'
  expect_refusal "\[mesh\]: key 'file': Gmsh mesh '.*m.msh': node block 1 has -1 nodes \(out of range \[0, 2000000000\]\)" \
    "$grainlab" dd solve d.toml --check ;;
oom_is_bad_input)
  # An allocation that fails past the estimates (a virtual memory limit below what the
  # grid needs): "out of memory", exit 1, never "internal error".
  if "$grainlab" --version | grep -q 'Cuda'; then echo "skipped: a CUDA build reserves more address space"; exit 0; fi
  # AddressSanitizer maps terabytes of shadow memory (impossible under ulimit -v) and aborts
  # on a failed allocation instead of throwing std::bad_alloc: skipped (CTest code 77).
  if [ -n "${GRAINLAB_SANITIZED:-}" ]; then echo "skipped: a sanitizer build cannot run under ulimit -v"; exit 77; fi
  ( ulimit -v 400000
    expect_refusal "grainlab: error: out of memory: an allocation failed .*available" \
      "$grainlab" grains generate --kind sphere --count 1 --cells-per-diameter 400 --nodes 100 -o x.h5 ) || exit 1 ;;
# Item 7: checks the docs promise.
lab_library_dt)
  small_library
  lab_recipe "grains = 20" "[engine]
dt = 1e-3" 'library = "lib.h5"'
  expect_refusal "\[engine\] key 'dt' = 0.001 s is above the stability limit" "$grainlab" run r.toml --check ;;
lab_check_missing_library)
  lab_recipe "grains = 20" "" 'library = "no-such-lib.h5"'
  expect_refusal "recipe 'r.toml': \[morphology\] key 'library': cannot open '.*no-such-lib.h5'" "$grainlab" run r.toml --check ;;
lab_check_missing_start)
  cat > r.toml <<TOML
version = 1
[run]
start = "no-such-checkpoint.h5"
[[stage]]
type = "consolidate"
pressure = 5e4
TOML
  expect_refusal "\[run\] key 'start': cannot open '.*no-such-checkpoint.h5'" "$grainlab" run r.toml --check ;;
dd_check_missing_data)
  dd_recipe 'type = "rectangle"
size = [1.0, 1.0]
cells = [2, 2]'
  expect_refusal "\[data\] key 'file': cannot open '.*data.h5'" "$grainlab" dd solve d.toml --check ;;
bench_micropolar_out)
  # A folder that cannot be created is a failed write: exit 4 (docs/cli.md), before any work.
  : > a_file
  out="$("$bench" --min-n 2 --max-n 2 --out a_file/out 2>&1)"; rc=$?
  echo "$out"
  [ "$rc" -eq 4 ] || { echo "cli_limits $case_name: exit $rc, expected 4 (io failure)"; exit 1; }
  echo "$out" | grep -q "cannot create directory 'a_file/out'" || { echo "cli_limits $case_name: no message"; exit 1; } ;;
# Issue #24: the benchmark programs parse their option values whole and range-checked
# (bench/support/BenchArgs.hpp); they once used atoi/atof ("ten" -> 0, 2^32 + 1 -> 1).
bench_dem_args)
  expect_refusal "bench_dem: --steps = 'ten' is not an integer \(expected one in \[1, 2147483647\]\)" "$bench" --steps ten
  expect_refusal "bench_dem: --grains entry 2 = 4294967297 is out of range \[1, 2147483647\]" \
    "$bench" --grains 1000,4294967297 ;;
bench_homog_args)
  expect_refusal "bench_homog: --fraction = '0.6x' is not a number \(expected one in \[0, 1\]\)" "$bench" --fraction 0.6x ;;
bench_cells_args)
  expect_refusal "bench_cells: --batch = -3 is out of range \[1, 2147483647\]" "$bench" --batch -3 ;;
bench_grains_args)
  expect_refusal "bench_grains: --seed = -1 is out of range \[0, 9223372036854775807\]" "$bench" --seed -1 ;;
bench_dd_args)
  expect_refusal "bench_dd: --data-points = '1e5' is not an integer" "$bench" --data-points 1e5 ;;
bench_search_args)
  expect_refusal "bench_search: --data = '2.5' is not an integer" "$bench" --data 2.5
  expect_refusal "bench_search: --dims = 1e\+300 is out of range \[1, 4096\]" "$bench" --dims 1e300 ;;
bench_micropolar_args)
  expect_refusal "bench_micropolar: --ratio = 'abc' is not a number" "$bench" --ratio abc ;;
# Item 9: malformed geometry.
gmsh_duplicate_element)
  "$grainlab" dd generate elastic -o data.h5 >/dev/null || exit 1
  gmsh_square 6 "3 2 5 4 1"
  dd_recipe 'type = "gmsh"
file = "m.msh"'
  expect_refusal "Gmsh mesh '.*m.msh': element 3 duplicates element 1 \(the same nodes\)" "$grainlab" dd solve d.toml --check ;;
gmsh_repeated_node)
  "$grainlab" dd generate elastic -o data.h5 >/dev/null || exit 1
  gmsh_square 6
  sed -i 's/^2 2 3 6 5$/2 2 3 6 6/' m.msh
  dd_recipe 'type = "gmsh"
file = "m.msh"'
  expect_refusal "Gmsh mesh '.*m.msh': element 2 \(type 3\) repeats node 6" "$grainlab" dd solve d.toml --check ;;
voxel_two_blobs)
  label_volume '(box(i, j, k, 2, 5) || box(i, j, k, 7, 10)) ? 1 : 0'
  expect_refusal "voxel import, label 1: is made of 2 disconnected parts \(26-connected components of 27, 27 voxels\)" \
    "$grainlab" grains import vol.raw -o lib.h5 --cells-per-diameter 8 --nodes 30 ;;
label_version_wrap)
  # Issue #24: the raw header's version 2^32 + 1 was once wrapped to 1 and accepted.
  label_volume 'box(i, j, k, 2, 6) ? 1 : 0'
  sed -i '1s/.*/GRAINLAB-LABELS 4294967297/' vol.raw
  expect_refusal "label file '.*vol.raw' has header version 4294967297; this grainlab reads version 1 only" \
    "$grainlab" grains import vol.raw -o lib.h5 --cells-per-diameter 8 --nodes 30 ;;
voxel_border_warning)
  label_volume 'box(i, j, k, 0, 4) ? 2 : 0'
  expect_warning "grainlab: warning: voxel import: label 2 touches the image border \(-x, -y, -z\)" \
    "$grainlab" grains import vol.raw -o lib.h5 --cells-per-diameter 8 --nodes 30 ;;
*)
  echo "cli_limits: unknown case '$case_name'"; exit 1 ;;
esac
