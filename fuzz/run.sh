#!/usr/bin/env bash
# Fuzzes the readers of untrusted input with cargo-fuzz (libFuzzer) on the stable toolchain
# (`--sanitizer none`: coverage instrumentation only, which stable rustc supports).
#
#   fuzz/run.sh [SECONDS_PER_TARGET] [TARGET ...]     (default: 60 s, all three targets)
#
# Targets: vrp_reader, sol_reader, model_metadata. Each corpus starts from the CVRPLIB files
# of ../shared/data up to 16 KiB (or the model metadata in models/) and grows in
# fuzz/corpus/TARGET (ignored by git), so a later run goes on from where the last stopped. A
# crash or a failed assertion fails the script; libFuzzer saves the input in
# fuzz/artifacts/TARGET/ (reproduce with `cargo fuzz run -s none TARGET FILE`). The number of
# executions of each target is printed at the end.
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(vrp_reader sol_reader model_metadata)
data=${NRR_SHARED_DATA:-../../shared/data}
[ -d "$data" ] || { echo "fuzz/run.sh: no CVRPLIB data at $data (set NRR_SHARED_DATA)" >&2; exit 1; }

command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --version 0.13.2 --locked

seed() {
    local target=$1 dir=corpus/$1
    [ -d "$dir" ] && return
    mkdir -p "$dir"
    case $target in
        vrp_reader) find "$data" -name '*.vrp' -size -16k -exec cp {} "$dir" \; ;;
        sol_reader) find "$data" -name '*.sol' -size -16k -exec cp {} "$dir" \; ;;
        model_metadata) cp ../models/*.json "$dir" ;;
    esac
}

cargo fuzz build -s none
summary=()
for target in "${targets[@]}"; do
    seed "$target"
    dict=()
    [ "$target" = vrp_reader ] && dict=(-dict=vrp.dict)
    log=$(mktemp)
    echo "+ fuzzing $target for ${seconds} s ($(ls "corpus/$target" | wc -l) corpus inputs)"
    if ! cargo fuzz run -s none "$target" "corpus/$target" -- \
        -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
        "${dict[@]}" >"$log" 2>&1; then
        tail -n 60 "$log" >&2
        echo "fuzz/run.sh: $target found a failure (input saved in fuzz/artifacts/$target/)" >&2
        exit 1
    fi
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
    corpus=$(ls "corpus/$target" | wc -l)
    summary+=("$target: $runs executions in ${seconds} s, no failure, corpus $corpus inputs")
    rm -f "$log"
done
printf '%s\n' "${summary[@]}"
