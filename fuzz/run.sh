#!/usr/bin/env bash
# Runs every fuzz target for SECONDS (default 600) each, JOBS at a time
# (default: the number of cores), and reports executions and findings.
#
#   fuzz/run.sh [SECONDS] [JOBS]
#
# Needs the nightly toolchain and cargo-fuzz (cargo install cargo-fuzz).
# Findings land in fuzz/artifacts/TARGET/; fix each and copy it to
# fuzz/regressions/TARGET/ under a name that says what it found:
# tests/fuzz_corpus.rs replays fuzz/seeds/ and fuzz/regressions/ on stable.
set -uo pipefail
cd "$(dirname "$0")"
secs=${1:-600}
jobs=${2:-$(nproc)}
targets=$(sed -n 's/^name = "\(.*\)"$/\1/p' Cargo.toml | grep -v lumina-fuzz)
cargo +nightly fuzz build --release >/dev/null 2>&1 || { echo "fuzz build failed"; cargo +nightly fuzz build --release; exit 1; }
mkdir -p logs
run() {
    t=$1
    # The working corpus starts from the committed seeds and regressions.
    mkdir -p "corpus/$t" "artifacts/$t"
    cp -n seeds/"$t"/* regressions/"$t"/* "corpus/$t"/ 2>/dev/null
    # Inputs up to 64 KiB; a run over 10 s or 2 GiB of memory is a finding.
    # A target with a dictionary (dicts/TARGET.dict) is given it.
    dict=()
    [ -f "dicts/$t.dict" ] && dict=(-dict="dicts/$t.dict")
    nice -n 10 cargo +nightly fuzz run --release "$t" "corpus/$t" -- -max_total_time="$secs" -timeout=10 \
        -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 "${dict[@]}" > "logs/$t.log" 2>&1
    echo "$t exit=$?"
}
export -f run
export secs
printf '%s\n' $targets | xargs -P "$jobs" -I{} bash -c 'run {}'
echo
printf '%-14s %12s %10s %9s\n' target executions exec/s findings
for t in $targets; do
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "logs/$t.log" | tail -1)
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "logs/$t.log" | tail -1)
    found=$(find "artifacts/$t" -type f 2>/dev/null | wc -l)
    printf '%-14s %12s %10s %9s\n' "$t" "${execs:-?}" "${rate:-?}" "$found"
done
