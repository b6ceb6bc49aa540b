#!/usr/bin/env bash
# scripts/check-layering.sh: the libraries' dependency direction, checked on the sources (run by ctest).
#   apps -> [cluster ->] [report ->] study -> storage -> evolution -> {controller, sim} -> [strictjson ->] common
# (strictjson, the one strict JSON reader, sits below controller: its layout files and storage's formats use it)
# A library may include only its own headers and those of the libraries below it, and its CMake target must
# link exactly the project libraries it includes (no more, no fewer). Also: Box2D only inside sim/src, and
# no JSON in the core's public headers. Prints every violation; exits 1 if there is one.
# Usage: scripts/check-layering.sh [ROOT]   (ROOT: the source tree, default this one)
set -euo pipefail
cd "${1:-$(dirname "$0")/..}"

# library: the project libraries it may include (besides itself).
declare -A allowed=(
  [common]=""
  [strictjson]="common"
  [sim]="common"
  [controller]="common strictjson"
  [evolution]="common strictjson sim controller"
  [storage]="common strictjson sim controller evolution"
  [study]="common strictjson sim controller evolution storage"
  [cluster]="common strictjson sim controller evolution storage"
  [report]="common strictjson sim controller evolution storage study"
)
# What each may include transitively through a public link (the CMake targets it must name directly).
declare -A target=([common]=common::common [strictjson]=strictjson::strictjson [sim]=sim::sim [controller]=controller::controller
                   [evolution]=evolution::evolution [storage]=storage::storage [study]=study::study
                   [cluster]=cluster::cluster [report]=report::report)
libraries="common strictjson sim controller evolution storage study cluster report"
failures=0
fail() { echo "layering: $*"; failures=$((failures + 1)); }

for lib in $libraries; do
  [ -d "$lib" ] || continue
  used=""
  # One line per (file, included library), in one pass.
  while read -r file header; do
    [ "$header" = "$lib" ] && continue
    case " $libraries " in *" $header "*) ;; *) continue ;; esac
    case " ${allowed[$lib]} " in
      *" $header "*) used="$used $header" ;;
      *) fail "$file includes \"$header/...\": $lib may include only: ${allowed[$lib]:-nothing}" ;;
    esac
  done < <(grep -rHE '^#include "[a-z_]+/' "$lib" --include='*.h' --include='*.cpp' \
             | sed -E 's/^([^:]+):#include "([a-z_]+)\/.*/\1 \2/' || true)

  # The target links each project library it includes directly, and none it does not include.
  [ "$lib" = common ] && continue
  links="$(tr '\n' ' ' < "$lib/CMakeLists.txt" | grep -oE "target_link_libraries\($lib [^)]*\)" || true)"
  for dep in $(tr ' ' '\n' <<< "$used" | sort -u); do
    grep -q "${target[$dep]}" <<< "$links" || fail "$lib includes \"$dep/...\" but $lib/CMakeLists.txt does not link ${target[$dep]}"
  done
  for dep in $libraries; do
    [ "$dep" = "$lib" ] && continue
    if grep -q "${target[$dep]}" <<< "$links" && ! grep -qw "$dep" <<< "$used"; then
      fail "$lib/CMakeLists.txt links ${target[$dep]} but no file of $lib includes \"$dep/...\""
    fi
  done
done

# Box2D stays behind sim's wall; the core's public headers carry no JSON.
while IFS= read -r hit; do fail "$hit: Box2D outside sim/src"; done < <(grep -rlE '#include [<"]box2d/' --include='*.h' --include='*.cpp' common controller evolution storage study cluster report apps sim/include 2>/dev/null | grep -v '^apps/bench/' || true)
while IFS= read -r hit; do fail "$hit: JSON in a public header of the core"; done < <(grep -rl 'nlohmann' common sim/include controller/include evolution/include 2>/dev/null || true)

if [ "$failures" -gt 0 ]; then
  echo "layering: $failures violation(s)"
  exit 1
fi
echo "layering: ok ($libraries)"
