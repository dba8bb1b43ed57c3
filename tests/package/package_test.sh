#!/usr/bin/env bash
# package_test.sh STEP BUILD SOURCE WORK: the installed package, from the build tree
# that ctest runs in (nothing is built again but the small projects of the checks).
#   install    cmake --install into WORK/prefix; every file of the layout is there;
#              each public header compiles alone against the standard library and
#              the prefix (no third-party header reachable); find_package(animopt 0.2)
#              is refused; the installed tool runs `view` with the prefix's three.js;
#              no installed file names the source tree, and a lone copy of the tool
#              does not find three.js there
#   cmake      tests/consumer built with find_package(animopt 0.1) on the prefix, run
#   pkgconfig  the same program with pkg-config and one compiler command line, run
#   man        the man page holds every command of --help and every option of each;
#              animopt.1.gz is the same page, gzip -n -9 (no name, no time)
#   assets     animopt_optimize_assets() in a Ninja project: everything built once;
#              nothing to do after; a touched .bin rebuilds exactly its asset
#   deb        cpack's .deb: its name and Depends:, unpacked with dpkg-deb -x into
#              WORK (not installed), the unpacked tool optimizes and views a sample
#   shared     the library alone configured with BUILD_SHARED_LIBS=ON in WORK/shared,
#              built (target animopt_library only) and installed (component library);
#              its SONAME, its exported names (the API of include/animopt only, their
#              number), tests/consumer built with find_package and with pkg-config
#              against it and run
# Exits 77 (skipped) where ANIMOPT_PACKAGE_TESTS=skip (the sanitizer build).
set -u
step="$1"; build="$2"; source="$3"; work="$4"
[[ "${ANIMOPT_PACKAGE_TESTS:-}" == skip ]] && { echo "skipped: package tests off in this build"; exit 77; }
prefix="$work/prefix"
fail() { echo "FAIL: $step: $*"; exit 1; }
version=$(sed -n 's/.*kVersion = "\(.*\)".*/\1/p' "$source/include/animopt/version.h")
walker="$source/samples/walker.glb"
export PATH=/usr/bin:/bin:$PATH

# no_source_path FILE...: no installed file names the source tree (or the build tree
# inside it): the strings of each.
no_source_path() {
  local file
  for file in "$@"; do
    strings -a "$file" | grep -F "$source" > "$work/source-paths.txt" &&
      fail "$file names the source tree: $(head -3 "$work/source-paths.txt")"
  done
  return 0
}

# view_from TOOL THREE_DIR OUT: `view` with no ANIMOPT_THREE_DIR finds three.js beside
# the executable: a marker appended to that copy of three.min.js reaches the page.
view_from() {
  local tool="$1" three="$2" out="$3"
  [[ -f "$three/build/three.min.js" ]] || { echo "note: no three.js installed (scripts/setup): view not checked"; return 0; }
  grep -q "animopt-marker" "$three/build/three.min.js" || printf '\n// animopt-marker %s\n' "$three" >> "$three/build/three.min.js"
  rm -rf "$out"
  (unset ANIMOPT_THREE_DIR; cd / && "$tool" view "$walker" "$walker" -o "$out" > /dev/null) || fail "view exited $?"
  grep -qF "animopt-marker $three" "$out/three.min.js" || fail "view did not take three.js from $three"
  for f in index.html viewer.js models.js GLTFLoader.js OrbitControls.js three-LICENSE.txt; do
    [[ -s "$out/$f" ]] || fail "view wrote no $f"
  done
}

case "$step" in
install)
  rm -rf "$prefix" "$work/install"; mkdir -p "$work/install"
  cmake --install "$build" --prefix "$prefix" > "$work/install/log" || fail "cmake --install: $(tail -3 "$work/install/log")"
  for f in bin/animopt lib/libanimopt.a include/animopt/run.h include/animopt/gltf/gltf_io.h \
           lib/cmake/animopt/animoptConfig.cmake lib/cmake/animopt/animoptConfigVersion.cmake \
           lib/cmake/animopt/animoptTargets.cmake lib/cmake/animopt/animoptToolTargets.cmake \
           lib/cmake/animopt/animoptAssets.cmake lib/pkgconfig/animopt.pc \
           share/man/man1/animopt.1.gz share/animopt/three/build/three.min.js \
           share/animopt/three/examples/js/libs/draco/gltf/draco_decoder.js; do
    [[ -f "$prefix/$f" ]] || fail "$f is not installed"
  done
  [[ "$(ls "$prefix/include/animopt" | wc -l)" == "$(ls "$source/include/animopt" | wc -l)" ]] || fail "headers missing"
  [[ -e "$prefix/share/man/man1/animopt.1" ]] && fail "the man page is installed uncompressed too"
  cmp -s "$prefix/share/man/man1/animopt.1.gz" "$build/animopt.1.gz" || fail "the installed man page is not the build's"
  # The archive holds compiled code, not only GCC's LTO intermediate code (users link it
  # with any compiler and without the library's LTO): loadFile is a defined text symbol.
  nm -C "$prefix/lib/libanimopt.a" 2> /dev/null | grep -q " T animopt::gltf::loadFile(" ||
    fail "libanimopt.a defines no animopt::gltf::loadFile"
  # Public headers: only the standard library and animopt/ (no third-party type).
  grep -rhE '^\s*#\s*include' "$prefix/include/animopt" | grep -vE '#include (<[a-z_]+>|"animopt/[a-z_/]+\.h")$' &&
    fail "a public header includes something else"
  # Each header alone, with the compiler's standard paths but /usr/include replaced by a
  # copy that lacks every third-party header (tiny_gltf.h, nlohmann/, draco/, glm/, ...).
  sysroot="$work/install/usr-include"; mkdir -p "$sysroot"
  third_party=$(dpkg -L libtinygltf-dev nlohmann-json3-dev libdraco-dev libglm-dev libeigen3-dev libmeshoptimizer-dev \
                  libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev 2> /dev/null |
                sed -n 's|^/usr/include/\([^/]*\).*|\1|p' | sort -u)
  [[ -n "$third_party" ]] || fail "could not list the third-party headers (dpkg -L)"
  for entry in /usr/include/*; do
    name=$(basename "$entry")
    grep -qxF "$name" <<< "$third_party" || ln -sfn "$entry" "$sysroot/$name"
  done
  [[ -e "$sysroot/tiny_gltf.h" || -e "$sysroot/nlohmann" ]] && fail "the stripped include folder still has third-party headers"
  paths=()
  while read -r dir; do
    [[ "$dir" == /usr/include ]] && dir="$sysroot"
    [[ "$dir" == /usr/include/x86_64-linux-gnu ]] && dir="$sysroot/x86_64-linux-gnu"
    [[ "$dir" == /usr/local/include ]] && continue
    paths+=(-isystem "$dir")
  done < <(echo | c++ -xc++ -E -v - 2>&1 | sed -n '/^#include <...> search starts here:/,/^End of search list/p' | sed -n 's/^ //p')
  printf '#include <tiny_gltf.h>\n' > "$work/install/probe.cpp"
  c++ -std=c++17 -nostdinc "${paths[@]}" -fsyntax-only "$work/install/probe.cpp" 2> /dev/null &&
    fail "tiny_gltf.h is still reachable in the header check"
  n=0
  for header in $(cd "$prefix/include" && find animopt -name '*.h' | sort); do
    printf '#include <%s>\n' "$header" > "$work/install/alone.cpp"
    c++ -std=c++17 -nostdinc "${paths[@]}" -I"$prefix/include" -fsyntax-only "$work/install/alone.cpp" \
      > "$work/install/alone.log" 2>&1 || fail "$header does not compile alone: $(head -3 "$work/install/alone.log")"
    n=$((n + 1))
  done
  # The version file: 0.2 is refused (0.1 is accepted by the cmake step).
  mkdir -p "$work/install/v"; printf 'cmake_minimum_required(VERSION 3.16)\nproject(v LANGUAGES NONE)\nfind_package(animopt 0.2 REQUIRED)\n' > "$work/install/v/CMakeLists.txt"
  cmake -S "$work/install/v" -B "$work/install/v/build" -DCMAKE_PREFIX_PATH="$prefix" > "$work/install/v.log" 2>&1 &&
    fail "find_package(animopt 0.2) was accepted"
  grep -q "version: $version" "$work/install/v.log" || fail "find_package(animopt 0.2): $(cat "$work/install/v.log")"
  view_from "$prefix/bin/animopt" "$prefix/share/animopt/three" "$work/install/view"
  # Nothing installed names the source or build tree; a copy of the tool alone (no
  # share/ beside it) does not find the source tree's three.js, and says where it looked.
  no_source_path "$prefix/bin/animopt" "$prefix/lib/libanimopt.a"
  lone="$work/install/lone"; mkdir -p "$lone/bin"; cp "$prefix/bin/animopt" "$lone/bin/"
  (unset ANIMOPT_THREE_DIR; cd / && "$lone/bin/animopt" view "$walker" "$walker" -o "$lone/view" > /dev/null 2> "$lone/err")
  rc=$?
  expected="error: three.js not found: $lone/share/animopt/three/build/three.min.js is missing"
  [[ $rc == 1 && "$(cut -d' ' -f1-7 "$lone/err")" == "$expected" ]] || fail "a lone copy of the tool: exit $rc, $(cat "$lone/err")"
  echo "install: the layout is complete, $n public headers compile alone, 0.2 is refused, view runs, no source path"
  ;;
cmake)
  rm -rf "$work/consumer"
  cmake -S "$source/tests/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
    > "$work/consumer.log" 2>&1 || fail "configure: $(tail -5 "$work/consumer.log")"
  grep -q "animopt $version found" "$work/consumer.log" || fail "the consumer did not report animopt $version"
  cmake --build "$work/consumer" > "$work/consumer-build.log" 2>&1 || fail "build: $(tail -20 "$work/consumer-build.log")"
  "$work/consumer/animopt_consumer" "$walker" "$work/consumer/walker.glb" || fail "the consumer exited $?"
  "$prefix/bin/animopt" compare "$walker" "$work/consumer/walker.glb" > /dev/null || fail "compare: above the bound"
  ;;
pkgconfig)
  rm -rf "$work/pc"; mkdir -p "$work/pc"
  export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
  [[ "$(pkg-config --modversion animopt)" == "$version" ]] || fail "pkg-config --modversion: $(pkg-config --modversion animopt)"
  pkg-config --atleast-version=0.1 animopt || fail "pkg-config: not at least 0.1"
  # shellcheck disable=SC2046
  c++ -std=c++17 -O1 "$source/tests/consumer/main.cpp" -o "$work/pc/consumer" $(pkg-config --cflags --libs animopt) \
    > "$work/pc/log" 2>&1 || fail "compile: $(tail -20 "$work/pc/log")"
  "$work/pc/consumer" "$walker" "$work/pc/walker.glb" || fail "the consumer exited $?"
  ;;
man)
  page="$build/animopt.1"
  [[ -f "$page" ]] || fail "no $page (help2man: scripts/setup installs it)"
  text=$(sed 's/\\-/-/g; s/\\f[BIRP]//g; s/\\(\(aq\|dq\)//g' "$page")
  commands=$("$build/animopt" --help | sed -n '/^Subcommands:/,$p' | sed -n 's/^  \([a-z]\+\) .*/\1/p')
  [[ $(wc -w <<< "$commands") -ge 7 ]] || fail "fewer than 7 commands in --help: $commands"
  checked=0
  for option in $("$build/animopt" --help | grep -oE '(^|[ ,])--?[a-z][a-z0-9-]*' | tr -d ' ,' | sort -u); do
    grep -qF -- "$option" <<< "$text" || fail "the man page lacks the option $option of --help"
    checked=$((checked + 1))
  done
  for command in $commands; do
    grep -qE "^\.SS $command\$" "$page" || fail "the man page has no section for the command $command"
    section=$(sed -n "/^\.SS $command\$/,/^\.fi/p" "$page" | sed 's/\\-/-/g; s/\\e/\\/g')
    while IFS= read -r line; do
      grep -qF -- "$line" <<< "$section" || fail "$command: the man page lacks the help line: $line"
    done < <("$build/animopt" "$command" --help | sed 's/^Usage: [^ ]*animopt/Usage: animopt/' | grep .)
    for option in $("$build/animopt" "$command" --help | grep -oE '(^|[ ,])--?[a-z][a-z0-9-]*' | tr -d ' ,' | sort -u); do
      grep -qF -- "$option" <<< "$section" || fail "$command: the man page lacks $option"
      checked=$((checked + 1))
    done
  done
  [[ "$(sed -n 's/^\.TH \([A-Z]*\) .*/\1/p' "$page")" == ANIMOPT ]] || fail "no .TH ANIMOPT line"
  # The page installed: animopt.1.gz, the same text, as gzip -n -9 writes it: no file
  # name (flags 0) and no time (mtime 0) in the header, maximum compression (XFL 2).
  [[ -f "$page.gz" ]] || fail "no $page.gz"
  gzip -t "$page.gz" || fail "$page.gz is not a valid gzip file"
  cmp -s <(gzip -dc "$page.gz") "$page" || fail "$page.gz is not $page"
  header=$(od -An -tu1 -N10 "$page.gz" | xargs)
  [[ "$header" == "31 139 8 0 0 0 0 0 2 3" ]] || fail "$page.gz header: $header (expected no name, mtime 0, XFL 2, Unix)"
  grep -q "animopt $version" "$page" || fail "the man page does not name version $version"
  echo "man: $(wc -w <<< "$commands") commands and $checked options of --help are in the man page"
  ;;
assets)
  command -v ninja > /dev/null || fail "no ninja (scripts/setup installs ninja-build)"
  project="$work/assets"; rm -rf "$project"; mkdir -p "$project/src/assets"
  cp "$source/tests/package/assets/CMakeLists.txt" "$project/src/"
  source "$source/tests/package/make_inputs.sh"
  cp "$walker" "$project/src/assets/walker.glb"
  make_gltf_with_image "$prefix/bin/animopt" "$source/samples" "$project/src/assets" hero || fail "hero.gltf"
  make_gltf_with_image "$prefix/bin/animopt" "$source/samples" "$project/src/assets" "side kick" || fail "side kick.gltf"
  cmake -S "$project/src" -B "$project/build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" > "$project/configure.log" 2>&1 ||
    fail "configure: $(tail -5 "$project/configure.log")"
  out="$project/build/optimized"
  count() { ninja -C "$project/build" -n 2>&1 | grep -c "animopt: optimizing"; }
  [[ $(count) == 3 ]] || fail "a fresh build would not optimize 3 assets: $(ninja -C "$project/build" -n)"
  ninja -C "$project/build" > "$project/build1.log" 2>&1 || fail "build: $(tail -5 "$project/build1.log")"
  for f in walker.glb hero.gltf hero.bin "side kick.gltf" "side kick.bin" tex/hero.png; do
    [[ -s "$out/$f" ]] || fail "no $f built"
  done
  [[ $(count) == 0 ]] || fail "nothing changed, yet: $(ninja -C "$project/build" -n)"
  ninja -C "$project/build" | grep -q "no work to do" || fail "a second build ran something"
  stamp() { stat -c %Y.%y "$out/walker.glb" "$out/hero.gltf" "$out/side kick.gltf"; }
  before=$(stamp)
  sleep 1.1; touch "$project/src/assets/side kick.bin"
  [[ $(count) == 1 ]] || fail "after touching side kick.bin: $(ninja -C "$project/build" -n)"
  ninja -C "$project/build" -n | grep -q "optimizing assets/side kick.gltf" || fail "the wrong asset would run"
  ninja -C "$project/build" > "$project/build2.log" 2>&1 || fail "rebuild: $(tail -5 "$project/build2.log")"
  after=$(stamp)
  [[ "$(sed -n 1,2p <<< "$before")" == "$(sed -n 1,2p <<< "$after")" ]] || fail "walker or hero was rebuilt"
  [[ "$(sed -n 3p <<< "$before")" != "$(sed -n 3p <<< "$after")" ]] || fail "side kick was not rebuilt"
  sleep 1.1; touch "$project/src/assets/tex/hero.png"
  ninja -C "$project/build" -n | grep "animopt: optimizing" | grep -q "assets/hero.gltf" ||
    fail "a touched image does not rebuild its asset"
  [[ $(count) == 1 ]] || fail "after touching tex/hero.png: $(ninja -C "$project/build" -n)"
  echo "assets: 3 built, 0 after no change, 1 after a touched .bin or image"
  ;;
deb)
  command -v dpkg-deb > /dev/null || { echo "skipped: no dpkg-deb"; exit 77; }
  rm -rf "$work/deb"; mkdir -p "$work/deb"
  (cd "$build" && cpack -G DEB -B "$work/deb" > "$work/deb/cpack.log" 2>&1) || fail "cpack: $(tail -5 "$work/deb/cpack.log")"
  deb="$work/deb/animopt_${version}_amd64.deb"
  [[ -f "$deb" ]] || fail "no animopt_${version}_amd64.deb: $(ls "$work/deb")"
  depends=$(dpkg-deb -f "$deb" Depends)
  names=$(tr ',|' '\n\n' <<< "$depends" | sed 's/^ *//; s/[ (].*//')
  for lib in libc6 libstdc++6 libgcc-s1 libmeshoptimizer2d; do
    grep -qxF "$lib" <<< "$names" || fail "Depends lacks $lib: $depends"
  done
  [[ "$(dpkg-deb -f "$deb" Package) $(dpkg-deb -f "$deb" Version) $(dpkg-deb -f "$deb" Architecture)" == \
     "animopt $version amd64" ]] || fail "control: $(dpkg-deb -f "$deb")"
  root="$work/deb/root"; dpkg-deb -x "$deb" "$root" || fail "dpkg-deb -x"
  for f in usr/bin/animopt usr/lib/libanimopt.a usr/include/animopt/run.h usr/lib/cmake/animopt/animoptConfig.cmake \
           usr/lib/pkgconfig/animopt.pc usr/share/man/man1/animopt.1.gz usr/share/animopt/three/build/three.min.js; do
    [[ -f "$root/$f" ]] || fail "the package lacks /$f"
  done
  (cd "$work/deb" && "$root/usr/bin/animopt" optimize "$walker" -o walker.glb -q) || fail "the unpacked tool exited $?"
  "$root/usr/bin/animopt" compare "$walker" "$work/deb/walker.glb" > /dev/null || fail "the unpacked tool's output is above the bound"
  view_from "$root/usr/bin/animopt" "$root/usr/share/animopt/three" "$work/deb/view"
  no_source_path "$root/usr/bin/animopt" "$root/usr/lib/libanimopt.a"
  echo "deb: $(basename "$deb"), Depends: $depends"
  ;;
shared)
  # A second build of the library, from the same source: its own folder, Ninja where
  # there is one, ccache where there is one, only the library's target.
  sb="$work/shared"; rm -rf "$sb"; mkdir -p "$sb"
  options=(-DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON -DANIMOPT_BUILD_TESTS=OFF -DANIMOPT_BUILD_BENCH=OFF
           -DANIMOPT_BUILD_SAMPLES=OFF)
  command -v ninja > /dev/null && options+=(-G Ninja)
  command -v ccache > /dev/null && options+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  started=$SECONDS
  cmake -S "$source" -B "$sb/build" "${options[@]}" > "$sb/configure.log" 2>&1 || fail "configure: $(tail -5 "$sb/configure.log")"
  cmake --build "$sb/build" --target animopt_library -j "${ANIMOPT_SHARED_JOBS:-2}" > "$sb/build.log" 2>&1 ||
    fail "build: $(grep -m5 -A3 'error' "$sb/build.log")"
  built=$((SECONDS - started))
  cmake --install "$sb/build" --prefix "$sb/prefix" --component library > "$sb/install.log" 2>&1 ||
    fail "cmake --install --component library: $(tail -5 "$sb/install.log")"
  lib="$sb/prefix/lib"
  so="$lib/libanimopt.so.$version"; soname="libanimopt.so.${version%.*}"
  [[ -f "$so" && ! -L "$so" ]] || fail "no $so: $(ls "$lib")"
  [[ "$(readlink "$lib/$soname")" == "libanimopt.so.$version" ]] || fail "$soname is not a link to libanimopt.so.$version"
  [[ "$(readlink "$lib/libanimopt.so")" == "$soname" ]] || fail "libanimopt.so is not a link to $soname"
  [[ -e "$lib/libanimopt.a" || -e "$sb/prefix/bin/animopt" ]] && fail "the library component installed more than the library"
  [[ "$(readelf -d "$so" | sed -n 's/.*(SONAME).*\[\(.*\)\]$/\1/p')" == "$soname" ]] ||
    fail "SONAME: $(readelf -d "$so" | grep SONAME)"
  # The exported names: the API of include/animopt, nothing of tinygltf, Draco,
  # meshoptimizer, nlohmann-json or the standard library.
  nm -D --defined-only -C "$so" | cut -d' ' -f3- | sort > "$sb/exported.txt"
  exported=$(wc -l < "$sb/exported.txt")
  grep -vE '^((typeinfo|typeinfo name|vtable) for )?animopt::' "$sb/exported.txt" > "$sb/foreign.txt" &&
    fail "$(wc -l < "$sb/foreign.txt") exported names outside animopt, e.g. $(head -3 "$sb/foreign.txt")"
  grep -iE '^animopt::.*(tinygltf|draco::|meshopt_|nlohmann|Eigen)[^(]*\(' "$sb/exported.txt" &&
    fail "a third-party name is exported inside animopt"
  headers=$(cat $(find "$sb/prefix/include/animopt" -name '*.h'))
  # Each name (its last part before the parameters) is declared in a public header, and
  # so is the class or namespace it is in.
  undeclared=0
  while IFS= read -r name; do
    qualified=$(sed -E 's/^(typeinfo name|typeinfo|vtable) for //; s/\[abi:cxx11\]//g; s/\(.*//' <<< "$name")
    identifier=${qualified##*::}
    grep -qwF -- "$identifier" <<< "$headers" || { echo "not in include/animopt: $name"; undeclared=$((undeclared + 1)); }
    scope=${qualified%::*}; scope=${scope##*::}
    if [[ "$scope" != animopt && "$scope" != gltf ]]; then
      grep -qE "(class|struct) (ANIMOPT_API )?$scope\b" <<< "$headers" || { echo "no class $scope in include/animopt: $name"; undeclared=$((undeclared + 1)); }
    fi
  done < "$sb/exported.txt"
  [[ $undeclared == 0 ]] || fail "$undeclared exported names are not declared in include/animopt"
  # Every function the headers mark ANIMOPT_API is exported.
  missing=0
  for function in $(grep -v '^#' <<< "$headers" | grep -oE 'ANIMOPT_API [^(;]*\(' | sed -E 's/\($//; s/.*[ *&]//' | sort -u); do
    grep -qE "::$function(\[abi:cxx11\])?\(" "$sb/exported.txt" || { echo "not exported: $function"; missing=$((missing + 1)); }
  done
  [[ $missing == 0 ]] || fail "$missing functions of the API are not exported"
  # The API's number of names (nm lists a constructor twice, its C1 and C2 forms): a
  # change of the API changes it (then docs/packaging.md and this number).
  expected=145
  [[ $exported == "$expected" ]] || fail "$exported exported names, expected $expected (the API changed?)"
  readelf -d "$so" | grep -q 'NEEDED.*libmeshoptimizer' || fail "libanimopt.so does not name libmeshoptimizer"
  no_source_path "$so"
  readelf -d "$so" | grep -qE 'NEEDED.*(draco|tinygltf)' && fail "libanimopt.so needs a shared Draco or tinygltf"
  # tests/consumer on the shared library: with find_package, then with pkg-config.
  cmake -S "$source/tests/consumer" -B "$sb/consumer" -DCMAKE_PREFIX_PATH="$sb/prefix" -DCMAKE_BUILD_TYPE=Release \
    > "$sb/consumer.log" 2>&1 || fail "consumer configure: $(tail -5 "$sb/consumer.log")"
  cmake --build "$sb/consumer" > "$sb/consumer-build.log" 2>&1 || fail "consumer build: $(tail -20 "$sb/consumer-build.log")"
  readelf -d "$sb/consumer/animopt_consumer" | grep -qE "\(NEEDED\) +Shared library: \[$soname\]" ||
    fail "the consumer does not need $soname: $(readelf -d "$sb/consumer/animopt_consumer" | grep NEEDED)"
  ldd "$sb/consumer/animopt_consumer" | grep -qF "$so" || ldd "$sb/consumer/animopt_consumer" | grep -qF "$lib/$soname" ||
    fail "the consumer does not load $lib/$soname: $(ldd "$sb/consumer/animopt_consumer" | grep animopt)"
  "$sb/consumer/animopt_consumer" "$walker" "$sb/consumer/walker.glb" || fail "the consumer (find_package) exited $?"
  export PKG_CONFIG_PATH="$lib/pkgconfig"
  pkg-config --cflags animopt | grep -q -- -DANIMOPT_SHARED || fail "pkg-config --cflags: $(pkg-config --cflags animopt)"
  # A shared library's users link it alone (its dependencies are in Libs.private).
  read -ra libs <<< "$(pkg-config --libs animopt)"
  [[ ${#libs[@]} == 2 && "${libs[1]}" == -lanimopt && "$(realpath "${libs[0]#-L}")" == "$(realpath "$lib")" ]] ||
    fail "pkg-config --libs: $(pkg-config --libs animopt)"
  # shellcheck disable=SC2046
  c++ -std=c++17 -O1 "$source/tests/consumer/main.cpp" -o "$sb/pc-consumer" $(pkg-config --cflags --libs animopt) \
    > "$sb/pc.log" 2>&1 || fail "pkg-config compile: $(tail -20 "$sb/pc.log")"
  LD_LIBRARY_PATH="$lib" "$sb/pc-consumer" "$walker" "$sb/pc-walker.glb" || fail "the consumer (pkg-config) exited $?"
  echo "shared: $soname, $exported names exported (the API), library built in ${built} s, the consumer runs on it"
  ;;
*) fail "unknown step" ;;
esac
