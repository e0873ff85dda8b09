#!/usr/bin/env bash
# LCM's udpm:// provider sends to a multicast group; the kernel needs a route
# for 224.0.0.0/4. A host with a default route has one; a host without (a
# sandbox, an offline CI runner) needs `ip route add 224.0.0.0/4 dev lo`,
# which this script adds when it is missing (as root, or with sudo).
# Safe to re-run. Exit 0 when udpm can route, 1 when it cannot.
set -euo pipefail

has_route() {
  ip route get 239.255.76.67 >/dev/null 2>&1
}

if has_route; then
  echo "multicast_route: 239.255.76.67 routes ($(ip route get 239.255.76.67 | head -1 | sed 's/ *$//'))"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  SUDO="sudo"
fi
echo "multicast_route: no route for multicast; adding 224.0.0.0/4 dev lo"
if $SUDO ip route add 224.0.0.0/4 dev lo && has_route; then
  exit 0
fi
echo "multicast_route: could not add the route; udpm:// tests will fail" >&2
exit 1
