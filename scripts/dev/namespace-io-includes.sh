#!/usr/bin/env bash
# One-time migration to prefixed io includes. The public headers of orbmaint::io live in
# src/orbmaint/io/ as they are installed; this rewrites every include of them by its old,
# unprefixed name ("config.hpp", "leo/catalogue.hpp") to the installed name
# ("orbmaint/io/config.hpp"), corrects their first-line path comments, and then deletes the
# CMakeLists.txt block that kept the unprefixed names resolving. Running it again changes nothing.
#
# Usage: bash scripts/dev/namespace-io-includes.sh   (from anywhere in the repository)
set -euo pipefail
cd "$(dirname "$0")/../.."

io_root=src/orbmaint/io
[ -d "$io_root" ] || { echo "namespace-io-includes: $io_root not found" >&2; exit 1; }

# The public headers by their old names: paths relative to src/orbmaint/io ("leo/lookup.hpp").
mapfile -t headers < <(cd "$io_root" && find . -name '*.hpp' | sed 's|^\./||' | sort)
# The C++ files that may include them (the header-only core never does).
mapfile -t sources < <(find src apps tests bench python \( -name '*.cpp' -o -name '*.hpp' \) | sort)

for header in "${headers[@]}"; do
  quoted=${header//./\\.}
  # #include "leo/lookup.hpp"  ->  #include "orbmaint/io/leo/lookup.hpp"
  sed -i -E "s|^([[:space:]]*#[[:space:]]*include[[:space:]]*)\"${quoted}\"|\\1\"orbmaint/io/${header}\"|" \
    "${sources[@]}"
  # The first line names the header's own path: "// src/leo/lookup.hpp: ..." -> "// orbmaint/io/leo/lookup.hpp: ..."
  sed -i -E "1s|^// src/${quoted}:|// orbmaint/io/${header}:|" "$io_root/$header"
done

sed -i '/^# BEGIN unprefixed io includes$/,/^# END unprefixed io includes$/d' CMakeLists.txt

# Anything left that names an io header's file without the orbmaint/ prefix (for example a
# same-directory include of the bare file name) would no longer compile: list it.
left=0
for header in "${headers[@]}"; do
  name=$(basename "$header")
  if grep -nE "^[[:space:]]*#[[:space:]]*include[[:space:]]*\"([^\"]*/)?${name//./\\.}\"" "${sources[@]}" |
      grep -v '"orbmaint/'; then
    left=1
  fi
done
if [ "$left" -ne 0 ]; then
  echo "namespace-io-includes: the includes above name an io header without its prefix; fix them by hand" >&2
  exit 1
fi
echo "namespace-io-includes: ${#headers[@]} io headers, includes in ${#sources[@]} files are prefixed"
