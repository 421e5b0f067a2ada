#!/bin/bash
# A/B of generation time: two `denavit` binaries run alternately on the same robots, best of 3
# wall-clock runs of `denavit generate ROBOT -o FILE` each, and whether their files are identical.
#   benches/scripts/ab_generate.sh OLD_BINARY NEW_BINARY      (from the project's root)
# Build the old one from a worktree: git worktree add /tmp/old REV && (cd /tmp/old && cargo build
# --release --bin denavit); the new one is target/release/denavit.
set -u
old=${1:?the old binary}; new=${2:?the new binary}
out=$(mktemp -d)
for spec in "examples/puma560.toml" "examples/panda.toml" "examples/urdf/ur5.urdf" \
  "examples/urdf/allegro_right_hand.urdf" "tests/data/urdf/mimic_gripper.urdf" \
  "examples/urdf/solo12.urdf --floating-base" "tests/data/urdf/humanoid30.urdf --floating-base"; do
  for side in old new; do
    bin=${!side}; best=999
    for _ in 1 2 3; do
      s=$(date +%s.%N)
      # shellcheck disable=SC2086 # the spec's flags are words
      "$bin" generate $spec -o "$out/$side.rs" >/dev/null 2>&1 || echo "  $side failed on $spec"
      e=$(date +%s.%N)
      best=$(echo "t = $e - $s; if (t < $best) t else $best" | bc)
    done
    printf "%-50s %s %.3f s\n" "$spec" "$side" "$best"
  done
  cmp -s "$out/old.rs" "$out/new.rs" && echo "  same file" || echo "  files differ"
done
rm -rf "$out"
