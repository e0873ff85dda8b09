#!/usr/bin/env bash
# Starts lcm-spy with Furrow's message types, so it decodes every furrow_lcm
# message (pose_t, vision_t, command_t, ...) field by field.
#
#   scripts/lcm_spy.sh [--dry-run] [URL]
#
# URL defaults to Furrow's udpm://239.255.76.67:7667?ttl=0. The jar of the
# generated Java types is $FURROW_LCMTYPES_JAR, or else
# build/lcmtypes/furrow_lcmtypes.jar (built by the default build when a JDK
# is found), or share/furrow/java/furrow_lcmtypes.jar beside an installed
# copy of this script. --dry-run prints the java command instead of running it.
#
# Debian's /usr/bin/lcm-spy passes -Xincgc, which Java 17 rejects, so this
# calls lcm.spy.Spy directly. lcm-spy is a Swing program: it needs a display
# (on a headless host: `Xvfb :99 & DISPLAY=:99 scripts/lcm_spy.sh`).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dry_run=0
url="udpm://239.255.76.67:7667?ttl=0"
for arg in "$@"; do
  case "$arg" in
    --dry-run) dry_run=1 ;;
    -h|--help) sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "lcm_spy: unknown option '$arg' (see --help)" >&2; exit 2 ;;
    *) url="$arg" ;;
  esac
done

lcm_jar="${LCM_JAR:-/usr/share/java/lcm.jar}"
jchart_jar="${JCHART2D_JAR:-/usr/share/java/jchart2d.jar}"
# An installed copy (share/furrow/scripts) has the jar in share/furrow/java.
default_jar="$root/build/lcmtypes/furrow_lcmtypes.jar"
[ -f "$root/java/furrow_lcmtypes.jar" ] && default_jar="$root/java/furrow_lcmtypes.jar"
types_jar="${FURROW_LCMTYPES_JAR:-$default_jar}"

fail() { echo "lcm_spy: $*" >&2; exit 1; }

if [ ! -f "$types_jar" ]; then
  hint=""
  for j in "$root"/build*/lcmtypes/furrow_lcmtypes.jar; do
    [ -f "$j" ] && hint="$hint"$'\n'"  found: FURROW_LCMTYPES_JAR=$j"
  done
  fail "no Furrow types jar at $types_jar: build it (cmake --build build; it
  needs a JDK: javac and jar, e.g. default-jdk-headless) or set
  FURROW_LCMTYPES_JAR$hint"
fi

command -v java >/dev/null 2>&1 ||
  fail "java not found (install default-jre-headless; scripts/install_deps.sh)"
[ -f "$lcm_jar" ] || fail "no $lcm_jar (install liblcm-java)"
[ -f "$jchart_jar" ] || fail "no $jchart_jar (install libjchart2d-java)"
cmd=(java -Djava.net.preferIPv4Stack=true -Xmx128m -ea
     -cp "$lcm_jar:$jchart_jar:$types_jar" lcm.spy.Spy --lcm-url "$url")
if [ "$dry_run" -eq 1 ]; then
  printf '%q ' "${cmd[@]}"
  echo
  exit 0
fi
if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ]; then
  fail "no display (DISPLAY is unset): lcm-spy is a GUI; on a headless host
  run 'Xvfb :99 &' and then 'DISPLAY=:99 $0 $*'"
fi
exec "${cmd[@]}"
