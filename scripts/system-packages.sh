# Sourced by the scripts that build graspmc: finds the Debian packages the build needs that are
# missing and installs them (apt-get as root, or through sudo).
#
#   source scripts/system-packages.sh
#   need_command cmake cmake      # the package that gives a command, when the command is missing
#   need_package libdart-dev      # Debian packages, when not installed
#   need_libclang                 # libclang-dev, for the qhull crate's bindgen
#   install_missing               # installs what the need_* calls found missing
#
# Then it makes sure rustup's rustfmt and clippy are there when asked: need_rust_components.

missing_packages=()

# need_command COMMAND PACKAGE: PACKAGE is needed when COMMAND is not on the PATH.
need_command() {
  command -v "$1" >/dev/null || missing_packages+=("$2")
}

# need_package PACKAGE...: each Debian package not installed is needed (checked with dpkg-query;
# on a system without dpkg they are left to the build to find).
need_package() {
  command -v dpkg-query >/dev/null || return 0
  local package
  for package in "$@"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q 'ok installed' || missing_packages+=("$package")
  done
}

# need_libclang: bindgen (used by the qhull crate) needs libclang.
need_libclang() {
  if command -v dpkg-query >/dev/null; then
    dpkg-query -W -f='${Status}' libclang-dev 2>/dev/null | grep -q 'ok installed' || missing_packages+=(libclang-dev)
  else
    ldconfig -p 2>/dev/null | grep -q 'libclang-[0-9.]*\.so' || missing_packages+=(libclang-dev)
  fi
}

# install_missing: installs every package found missing, or fails saying which and why not.
install_missing() {
  ((${#missing_packages[@]})) || return 0
  echo "installing: ${missing_packages[*]}"
  local sudo
  if [[ $(id -u) -eq 0 ]]; then sudo=(); elif command -v sudo >/dev/null; then sudo=(sudo); else
    echo "error: missing ${missing_packages[*]}, and neither root nor sudo is available to install them" >&2
    exit 1
  fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing_packages[@]}"
  missing_packages=()
}

# need_rust_components: rustfmt and clippy, through rustup when missing.
need_rust_components() {
  local component
  for component in rustfmt clippy; do
    cargo "${component/rustfmt/fmt}" --version >/dev/null 2>&1 || rustup component add "$component"
  done
}
