#!/usr/bin/env bash
# test_install.sh BUILD CC EXAMPLE: `cmake --install BUILD --prefix P` into a
# scratch prefix gives what a user needs, and it works from there:
# - the header, libsquama.a, libsquama.so.0 (SONAME) exporting exactly the
#   functions squama.h declares (no internal sq__ symbol), bin/squama, its
#   man pages, the bash completion, squama.pc, the CMake package, and the
#   Python package;
# - examples/c/pillar.c and the README's C example compile through
#   pkg-config (shared and static) and through find_package(squama), and
#   print what the build tree's example prints (EXAMPLE);
# - the prefix moved elsewhere still works (pkg-config and CMake files are
#   relocatable; the Python package finds its library relative to itself).
set -u
BUILD=$1 CC=$2 EXAMPLE=$3
SRC=$(cd "$(dirname "$0")/.." && pwd)
. "$(dirname "$0")/lib.sh"
P=$T/prefix
cmake --install "$BUILD" --prefix "$P" >"$T/install.log" 2>&1 || { bad "cmake --install: $(tail -5 "$T/install.log")"; exit 1; }
libdir=$(cd "$P" && ls -d lib*/pkgconfig | head -1); libdir=${libdir%/pkgconfig}
for f in include/squama/squama.h "$libdir/libsquama.a" "$libdir/libsquama.so.0" "$libdir/libsquama.so" \
         "$libdir/pkgconfig/squama.pc" "$libdir/cmake/squama/squamaConfig.cmake" \
         "$libdir/cmake/squama/squamaConfigVersion.cmake" bin/squama share/man/man1/squama.1 \
         share/man/man1/squama-run.1 share/bash-completion/completions/squama; do
  [ -e "$P/$f" ] && ok || bad "not installed: $f"
done
# the SONAME carries the ABI number, and the real file the full version
readelf -d "$P/$libdir/libsquama.so.0" | grep -q 'SONAME.*\[libsquama\.so\.0\]' && ok || bad "SONAME is not libsquama.so.0"
ls "$P/$libdir"/libsquama.so.0.*.* >/dev/null 2>&1 && ok || bad "no versioned libsquama.so.0.x.y"
# exported: exactly the SQ_API functions of the header
nm -D --defined-only "$P/$libdir/libsquama.so.0" | awk '$2 == "T" || $2 == "D" || $2 == "B" || $2 == "R" {print $3}' | sort >"$T/exported"
grep -oE '^SQ_API [^(]*\bsq_[a-z0-9_]+\(' "$P/include/squama/squama.h" | grep -oE 'sq_[a-z0-9_]+\($' | tr -d '(' | sort >"$T/declared"
grep -q '^sq__' "$T/exported" && bad "internal symbols exported: $(grep '^sq__' "$T/exported" | head -5 | tr '\n' ' ')" || ok
[ "$(wc -l <"$T/declared")" -gt 100 ] && cmp -s "$T/exported" "$T/declared" && ok ||
  bad "exported symbols differ from squama.h's SQ_API functions: $(diff "$T/exported" "$T/declared" | head -8 | tr '\n' ' ')"
# the CLI, its man pages, its completion
"$P/bin/squama" --version | grep -q "^squama 0\." && ok || bad "installed squama --version"
MANWIDTH=80 man -l "$P/share/man/man1/squama-sweep.1" 2>/dev/null | grep -q -- "--threads" && ok || bad "man page squama-sweep(1) lacks --threads"
grep -q "fBsquama-run" "$P/share/man/man1/squama.1" && ok || bad "squama(1) does not point to squama-run(1)"
out=$(PATH="$P/bin:$PATH" bash -c '. "$1"; COMP_WORDS=(squama run x.ini --set scale.k_b); COMP_CWORD=4; _squama; echo "${COMPREPLY[*]}"' _ \
      "$P/share/bash-completion/completions/squama")
[ "$out" = "scale.k_base_Nmm_per_rad=" ] && ok || bad "completion of --set scale.k_b: '$out'"
out=$(PATH="$P/bin:$PATH" bash -c '. "$1"; COMP_WORDS=(squama sweep --th); COMP_CWORD=2; _squama; echo "${COMPREPLY[*]}"' _ \
      "$P/share/bash-completion/completions/squama")
[ "$out" = "--threads" ] && ok || bad "completion of sweep --th: '$out'"

want=$("$EXAMPLE")
# the README's C example is a whole program: the first ```c block
awk '/^```c$/ {on = 1; next} on && /^```$/ {exit} on {print}' "$SRC/README.md" >"$T/readme.c"
[ -s "$T/readme.c" ] && ok || bad "README.md has no C example"

# pc_build PREFIX SOURCE EXE shared|static: compile and link through pkg-config
pc_build() {
  local pfx=$1 src=$2 exe=$3 mode=$4
  local pc="env PKG_CONFIG_PATH=$pfx/$libdir/pkgconfig pkg-config"
  if [ "$mode" = static ]; then
    # the archive itself, and the dependencies pkg-config lists for static use
    $CC -std=c11 -Wall -Wextra -Werror $($pc --cflags squama) "$src" -o "$exe" \
      "$pfx/$libdir/libsquama.a" $($pc --static --libs squama | sed 's/-lsquama//; s/-L[^ ]*//') 2>"$T/cc.err"
  else
    $CC -std=c11 -Wall -Wextra -Werror "$src" -o "$exe" $($pc --cflags --libs squama) 2>"$T/cc.err"
  fi
}
pc_build "$P" "$SRC/examples/c/pillar.c" "$T/pillar_shared" shared && ok || bad "pkg-config build (shared): $(cat "$T/cc.err")"
got=$(LD_LIBRARY_PATH="$P/$libdir" "$T/pillar_shared" 2>&1); [ "$got" = "$want" ] && ok || bad "pillar.c via pkg-config: '$got', want '$want'"
LD_LIBRARY_PATH="$P/$libdir" ldd "$T/pillar_shared" | grep -q "libsquama.so.0 => $P/$libdir/libsquama.so.0" && ok ||
  bad "pillar.c is not linked to the installed libsquama.so.0"
pc_build "$P" "$SRC/examples/c/pillar.c" "$T/pillar_static" static && ok || bad "pkg-config build (static): $(cat "$T/cc.err")"
got=$("$T/pillar_static" 2>&1); [ "$got" = "$want" ] && ok || bad "pillar.c static: '$got'"
ldd "$T/pillar_static" | grep -q libsquama && bad "the static build links libsquama.so" || ok
pc_build "$P" "$T/readme.c" "$T/readme" shared && ok || bad "the README's C example does not compile: $(cat "$T/cc.err")"
got=$(LD_LIBRARY_PATH="$P/$libdir" "$T/readme" 2>&1) && ok || bad "the README's C example fails: $got"

# find_package(squama) and squama::squama
mkdir -p "$T/consumer"
cat >"$T/consumer/CMakeLists.txt" <<EOF
cmake_minimum_required(VERSION 3.20)
project(consumer C)
find_package(squama 0.2 REQUIRED)
add_executable(pillar "$SRC/examples/c/pillar.c")
target_link_libraries(pillar PRIVATE squama::squama)
EOF
if cmake -S "$T/consumer" -B "$T/consumer/build" -DCMAKE_C_COMPILER="$CC" -DCMAKE_PREFIX_PATH="$P" >"$T/cm.log" 2>&1 &&
   cmake --build "$T/consumer/build" >>"$T/cm.log" 2>&1; then
  ok
  got=$("$T/consumer/build/pillar" 2>&1); [ "$got" = "$want" ] && ok || bad "pillar.c via find_package: '$got'"
else
  bad "find_package(squama): $(tail -15 "$T/cm.log")"
fi

# the Python package, found through pkg-config's pythondir, loads the
# installed library
pydir=$(PKG_CONFIG_PATH="$P/$libdir/pkgconfig" pkg-config --variable=pythondir squama)
PY=$(sed -n 's/^SQUAMA_PYTHON:FILEPATH=//p' "$BUILD/CMakeCache.txt")
pycheck() {
  PYTHONPATH="$1" "$PY" -c 'import squama, sys
lib = squama.library_path()
assert lib.startswith(sys.argv[1]), (lib, sys.argv[1])
print(squama.version())' "$2"
}
if [ -n "$PY" ]; then
  [ -d "$pydir/squama" ] && ok || bad "no Python package in $pydir"
  got=$(pycheck "$pydir" "$P/" 2>&1) && [ "$got" = "$("$P/bin/squama" --version | awk '{print $2}')" ] && ok ||
    bad "installed Python package: $got"
fi

# moved elsewhere, the prefix still works
mv "$P" "$T/moved"
pc_build "$T/moved" "$SRC/examples/c/pillar.c" "$T/pillar_moved" shared && ok || bad "pkg-config build from a moved prefix: $(cat "$T/cc.err")"
got=$(LD_LIBRARY_PATH="$T/moved/$libdir" "$T/pillar_moved" 2>&1); [ "$got" = "$want" ] && ok || bad "pillar.c from a moved prefix: '$got'"
if [ -n "$PY" ]; then
  got=$(pycheck "${pydir/$P/$T/moved}" "$T/moved/" 2>&1) && ok || bad "Python package from a moved prefix: $got"
fi
echo "install: $((n - fail)) passed, $fail failed"
[ "$fail" = 0 ]
