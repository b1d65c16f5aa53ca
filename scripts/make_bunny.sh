#!/bin/sh
# Rebuilds assets/bunny.obj from the npm registry's package "bunny" (the
# Stanford Bunny, public domain). Needs node and npm; the result is committed,
# so running the scenes does not.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd "$tmp" && npm pack --silent bunny@1.0.1 > /dev/null && tar xzf bunny-1.0.1.tgz)
node "$root/scripts/bunny_to_obj.js" "$tmp/package" > "$root/assets/bunny.obj.part"
mv "$root/assets/bunny.obj.part" "$root/assets/bunny.obj"
echo "wrote $root/assets/bunny.obj"
