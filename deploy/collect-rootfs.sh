#!/usr/bin/env bash
# Lays out a minimal root filesystem for one designate service image: the executables given, every
# shared library they load (from ldd), the dynamic loader, a non-root user (designate, uid 10001),
# /tmp, /etc/designate for configuration and /var/lib/designate for state (the audit log).
# Used by build-images.sh (no registry: from this checkout's build) and by the multi-stage
# Containerfiles in containers/ (in their build stage), so both make the same images.
#   collect-rootfs.sh OUT_DIR EXECUTABLE...
set -euo pipefail
out=${1:?usage: collect-rootfs.sh OUT_DIR EXECUTABLE...}
shift
(($# > 0)) || { echo "collect-rootfs: no executables given" >&2; exit 1; }
mkdir -p "$out/usr/local/bin" "$out/etc/designate" "$out/var/lib/designate" "$out/tmp"
chmod 1777 "$out/tmp"
for exe in "$@"; do
  [[ -x $exe ]] || { echo "collect-rootfs: '$exe' is not an executable (build it first)" >&2; exit 1; }
  cp "$exe" "$out/usr/local/bin/"
  # Debug information stays in the build tree: the images carry code only.
  if command -v strip > /dev/null; then strip --strip-debug "$out/usr/local/bin/$(basename "$exe")"; fi
  # "libx.so.1 => /path (0x...)" and "/lib64/ld-linux-x86-64.so.2 (0x...)"; the vDSO has no file.
  ldd "$exe" | awk '/=> \// {print $3} /^\t\// {print $1}' | while read -r lib; do
    [[ -e $out$lib ]] || cp --parents -L "$lib" "$out/"
  done
  if ldd "$exe" | grep -q "not found"; then
    echo "collect-rootfs: $exe needs libraries this machine lacks: $(ldd "$exe" | grep 'not found')" >&2
    exit 1
  fi
done
printf 'root:x:0:0::/root:/sbin/nologin\ndesignate:x:10001:10001::/var/lib/designate:/sbin/nologin\n' > "$out/etc/passwd"
printf 'root:x:0:\ndesignate:x:10001:\n' > "$out/etc/group"
printf 'hosts: files dns\n' > "$out/etc/nsswitch.conf"
chown -R 10001:10001 "$out/var/lib/designate"
