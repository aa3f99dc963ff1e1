#!/usr/bin/env bash
# The thin client a vehicle runs links no renderer: `ldd dynamics_client` must show no
# Embree, OSMesa/LLVM, OpenCV, GDAL, CGAL (nor its MPFR), TBB, Coin or Assimp. The
# render service module it loads without --server must hold them instead (so this test
# fails if the check itself stops seeing libraries).
set -euo pipefail
client=$1
module=$2
# GMP is allowed since the client links PROJ (geographic poses, proto/geodesy.h), whose
# libcurl/GnuTLS bring it; CGAL is still caught by MPFR, which nothing else brings.
forbidden='embree|OSMesa|LLVM|opencv|gdal|CGAL|mpfr|tbb|Coin|assimp'
libs=$(ldd "$client")
echo "ldd $client: $(echo "$libs" | wc -l) libraries"
if bad=$(echo "$libs" | grep -Ei "$forbidden"); then
  echo "FAIL: the thin client links what only rendering needs:"
  echo "$bad"
  exit 1
fi
if echo "$libs" | grep -q 'not found'; then
  echo "FAIL: unresolved libraries:"; echo "$libs" | grep 'not found'; exit 1
fi
module_libs=$(ldd "$module")
for lib in embree OSMesa opencv; do
  echo "$module_libs" | grep -qi "$lib" || { echo "FAIL: the module $module does not link $lib (is ldd working?)"; exit 1; }
done
echo "ok: none of $forbidden in the thin client; the module links Embree, OSMesa and OpenCV"
