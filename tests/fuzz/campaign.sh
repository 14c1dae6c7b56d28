#!/usr/bin/env bash
# Long fuzz campaign over the core, one core: the seeded random driver, then libFuzzer.
#   bash tests/fuzz/campaign.sh [random cases, 1e7] [libFuzzer runs, 1e6] [seed, 7]
# Builds build/cpp (Release) and build/fuzz (clang) if needed, keeps the fuzz corpus and any
# artifacts in build/campaign, and prints the record to paste into tests/fuzz/RESULTS.md.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
cases="${1:-10000000}"
runs="${2:-1000000}"
seed="${3:-7}"

cmake -S . -B build/cpp -DCMAKE_BUILD_TYPE=Release -DPREDSTOP_BUILD_TESTS=ON > /dev/null
cmake --build build/cpp --target random_core > /dev/null
cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPREDSTOP_BUILD_FUZZ=ON -DPREDSTOP_BUILD_SIM=OFF > /dev/null
cmake --build build/fuzz --target fuzz_core > /dev/null
mkdir -p build/campaign/corpus build/campaign/artifacts

started="$(date -u '+%Y-%m-%d %H:%M UTC')"
t0=$SECONDS
random_rc=0
build/cpp/tests/cpp/random_core "$cases" "$seed" > build/campaign/random.log 2>&1 || random_rc=$?
t1=$SECONDS
fuzz_rc=0
build/fuzz/tests/fuzz/fuzz_core -runs="$runs" -seed="$seed" -max_len=1024 -print_final_stats=1 \
  -artifact_prefix=build/campaign/artifacts/ build/campaign/corpus \
  > build/campaign/fuzz.log 2>&1 || fuzz_rc=$?
t2=$SECONDS

echo "date: $started"
echo "machine: $(uname -srm); $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs);" \
     "$(nproc) cores (one used)"
echo "commit: $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- cpp tests || echo ' + local changes')"
echo "command: bash tests/fuzz/campaign.sh $cases $runs $seed"
echo "random driver ($((t1 - t0)) s, exit $random_rc):"
sed -n '/^random_core:/,$p' build/campaign/random.log | sed 's/^/    /'
echo "libFuzzer ($((t2 - t1)) s, exit $fuzz_rc):"
grep -E '^(stat::|Done|INFO: Seed)|VIOLATION|ERROR|SUMMARY' build/campaign/fuzz.log | sed 's/^/    /'
echo "artifacts: $(ls build/campaign/artifacts | wc -l) (build/campaign/artifacts)"
[[ $random_rc -eq 0 && $fuzz_rc -eq 0 ]]
