#!/usr/bin/env bash
# \brief DEM snapshot demo: writes a small snapshot series (three grains in contact, a
#        wall) through the snapshot test, keeps the files, and, when ParaView's pvbatch is
#        installed (Debian: paraview python3-paraview), loads the series index with the
#        Xdmf3 reader and prints every block per time step.
# Usage: examples/dem_snapshot_demo.sh [BUILD_DIR]   (default: build)
set -euo pipefail
build="${1:-build}"
test_bin="$build/tests/test_Dem_serial"  # the DEM test files' executable (tests/CMakeLists.txt)
[ -x "$test_bin" ] || { echo "build the DEM tests first: cmake --build $build --target test_Dem_serial"; exit 1; }
filter="*.dem_snapshot_*"  # the tests of tests/tstDemSnapshot.hpp
tmp="$(mktemp -d)"
TEST_TMPDIR="$tmp/" GRAINLAB_KEEP_TEST_FILES=1 OMP_NUM_THREADS=1 "$test_bin" --gtest_filter="$filter" --gtest_brief=1 >/dev/null
dir="$(ls -d "$tmp"/grainlab_snapshot_* | head -1)"
echo "snapshots in $dir:"
ls "$dir"
echo "open $dir/series.xdmf in ParaView (Xdmf3 reader): blocks grains, surface_nodes, contacts (force chains), contact_points, walls"
command -v pvbatch >/dev/null || { echo "(pvbatch not found: skipping the ParaView read check)"; exit 0; }
cat > "$tmp/check.py" <<'PY'
import sys
from paraview.simple import Xdmf3ReaderT
from paraview import servermanager as sm
r = Xdmf3ReaderT(FileName=[sys.argv[1]])
for t in r.TimestepValues:
    r.UpdatePipeline(time=t)
    d = sm.Fetch(r)
    it = d.NewIterator(); it.InitTraversal(); blocks = []
    while not it.IsDoneWithTraversal():
        b = it.GetCurrentDataObject()
        blocks.append("%s (%d points, %d cells)" % (it.GetCurrentMetaData().Get(d.NAME()), b.GetNumberOfPoints(), b.GetNumberOfCells()))
        it.GoToNextItem()
    print("t = %.6g s:" % t, ", ".join(blocks))
PY
PYTHONPATH="${PYTHONPATH:-}:/usr/lib/python3/dist-packages" pvbatch "$tmp/check.py" "$dir/series.xdmf" 2>/dev/null | grep "^t = "
