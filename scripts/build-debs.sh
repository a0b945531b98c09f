#!/usr/bin/env bash
# Builds the Debian packages of pushgn (README, "Installing the packages") into OUT (default
# build/debs):
#   libpushgn0     the shared libraries (prediction and planner)
#   libpushgn-dev  headers, CMake config, pkg-config files, the static and the shared libraries
#   pushgn-tools   the command line tool and the shipped default model
# Two builds: the shared libraries (build/shared, the one scripts/test.sh checks) and the static build with the tools
# (build/, the one scripts/build.sh makes; reused, not rebuilt). Dependencies come from
# dpkg-shlibdeps on the binaries, i.e. Debian's own package names. Needs dpkg-dev.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/debs}
jobs=$(nproc)
version=$(sed -n 's/^project(pushgn VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
arch=$(dpkg --print-architecture)
default_model=pushgn-general-v3.pgnw
[ -n "$version" ] || { echo "build-debs: no version in CMakeLists.txt" >&2; exit 1; }
command -v dpkg-shlibdeps > /dev/null || { echo "build-debs: needs dpkg-dev (dpkg-shlibdeps)" >&2; exit 1; }

stage=build/deb-stage
rm -rf "$stage" "$out"
mkdir -p "$out"

# The shared libraries alone, and the static build with the CLI.
cmake -S . -B build/shared -DCMAKE_BUILD_TYPE=Release -DPUSHGN_WERROR=ON -DBUILD_SHARED_LIBS=ON \
      -DPUSHGN_BUILD_TOOLS=OFF -DPUSHGN_BUILD_TESTS=OFF -DPUSHGN_BUILD_PYTHON=OFF > /dev/null
cmake --build build/shared -j"$jobs" > /dev/null
DESTDIR="$PWD/$stage/shared" cmake --install build/shared --prefix /usr > /dev/null
if [ ! -x build/tools/pushgn ]; then bash scripts/build.sh; fi
cmake --build build -j"$jobs" --target pushgn_cli > /dev/null
DESTDIR="$PWD/$stage/static" cmake --install build --prefix /usr > /dev/null
libdir=lib  # both builds' CMAKE_INSTALL_LIBDIR under a prefix given at install time

# Package trees.
lib=$stage/libpushgn0 dev=$stage/libpushgn-dev tools=$stage/pushgn-tools
mkdir -p "$lib/usr/$libdir" "$dev/usr/$libdir" "$tools/usr/bin" "$tools/usr/share/pushgn/weights"
cp -a "$stage/shared/usr/$libdir"/libpushgn*.so.* "$lib/usr/$libdir/"
cp -a "$stage/shared/usr/include" "$dev/usr/"
cp -a "$stage/shared/usr/$libdir"/libpushgn*.so "$dev/usr/$libdir/"  # the links the linker follows
cp -a "$stage/shared/usr/$libdir/cmake" "$stage/shared/usr/$libdir/pkgconfig" "$dev/usr/$libdir/"
cp -a "$stage/static/usr/$libdir"/*.a "$dev/usr/$libdir/"  # static linking: pkg-config --static
cp -a "$stage/static/usr/bin/pushgn" "$tools/usr/bin/"
cp weights/"$default_model" weights/README.md "$tools/usr/share/pushgn/weights/"
for p in "$lib" "$dev" "$tools"; do
  name=$(basename "$p")
  mkdir -p "$p/usr/share/doc/$name"
  cp LICENSE "$p/usr/share/doc/$name/copyright" 2> /dev/null || \
    printf 'pushgn: see the source repository for its licence.\n' > "$p/usr/share/doc/$name/copyright"
done

# Dependencies of a package's ELF files, in Debian's names (dpkg-shlibdeps wants a debian/control;
# the libraries of libpushgn0 itself carry no shlibs file: skipped, they are in the package).
root=$PWD
shlib_depends() {
  local tree=$1 dir files
  dir=$(mktemp -d)
  mkdir -p "$dir/debian"
  printf 'Source: pushgn\n\nPackage: x\nArchitecture: any\n' > "$dir/debian/control"
  files=$(find "$root/$tree" -type f \( -name '*.so.*' -o -path '*/bin/*' \))
  # shellcheck disable=SC2086
  (cd "$dir" && dpkg-shlibdeps -O --ignore-missing-info -l"$root/$lib/usr/$libdir" $files 2> /dev/null) |
    sed -n 's/^shlibs:Depends=//p'
  rm -rf "$dir"
}

control() {
  local tree=$1 name=$2 depends=$3 description=$4
  mkdir -p "$tree/DEBIAN"
  {
    echo "Package: $name"
    echo "Version: $version"
    echo "Architecture: $arch"
    echo "Maintainer: pushgn developers <pushgn@localhost>"
    echo "Section: science"
    echo "Priority: optional"
    [ -n "$depends" ] && echo "Depends: $depends"
    echo "Installed-Size: $(du -sk "$tree" | cut -f1)"
    echo "Homepage: https://github.com/pushgn/pushgn"
    printf 'Description: %s\n' "$description"
  } > "$tree/DEBIAN/control"
}

control "$lib" libpushgn0 "$(shlib_depends "$lib")" \
  "predict and plan pushes with a learned graph network (shared libraries)
 The pushgn runtime (libpushgn: prediction) and planner (libpushgn_planner:
 relation goals, Embree pre-filters, search)."
control "$dev" libpushgn-dev "libpushgn0 (= $version), libembree-dev" \
  "predict and plan pushes with a learned graph network (development files)
 Headers, CMake package (find_package(pushgn)), pkg-config files (pushgn,
 pushgn-planner) and the static libraries."
control "$tools" pushgn-tools "$(shlib_depends "$tools")" \
  "predict and plan pushes with a learned graph network (command line)
 The pushgn command (predict, plan, eval, datagen, ...) and the default model,
 /usr/share/pushgn/weights/$default_model."
for p in "$lib" "$dev" "$tools"; do
  dpkg-deb --root-owner-group --build "$p" "$out/$(basename "$p")_${version}_$arch.deb" > /dev/null
done
ls -1 "$out"/*.deb
