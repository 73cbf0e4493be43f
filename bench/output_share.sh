#!/bin/sh
# bench/output_share.sh GRANULAR [STEPS] [REPEATS] [DIR]: the share of a run's wall time spent
# on output (issue 27). Runs N = 8000, phi = 0.82, mu = 1 for STEPS steps (default 20000) with
# a snapshot every 100 steps and with none (first and last frame only), alternately, REPEATS
# times each (default 3), and takes the fastest of each (the machine is shared: the minimum is
# the run least disturbed); the share is (t_snapshots - t_none) / t_snapshots. Both runs
# build the same relaxed state first.
set -eu
granular=$1; steps=${2:-20000}; repeats=${3:-3}; dir=${4:-${TMPDIR:-/tmp}/granular_output_share}
mkdir -p "$dir"
t100=; t0=
for r in $(seq "$repeats"); do
  for snap in 100 0; do
    cat > "$dir/run$snap.toml" <<TOML
[system]
N = 8000
phi = 0.82
seed = 1
[contact]
mu = 1.0
[protocol]
kind = "sllod"
shear_rate = 1e-3
steps = $steps
warmup_strain = 0.0
[output]
series_interval = 100
snapshot_interval = $snap
TOML
    rm -f "$dir/run$snap.h5"
    s0=$(date +%s.%N)
    "$granular" run "$dir/run$snap.toml" -o "$dir/run$snap.h5" --threads 1 --quiet > /dev/null
    s1=$(date +%s.%N)
    t=$(echo "$s1 - $s0" | bc -l)
    eval "old=\${t$snap}"
    if [ -z "$old" ] || [ "$(echo "$t < $old" | bc -l)" = 1 ]; then eval "t$snap=$t"; fi
  done
done
size=$(stat -c %s "$dir/run100.h5")
echo "{\"steps\": $steps, \"repeats\": $repeats, \"wall_s_snapshots_every_100\": $t100, \"wall_s_no_snapshots\": $t0, \"output_share\": $(echo "($t100 - $t0) / $t100" | bc -l | cut -c1-6), \"file_mb\": $(echo "$size / 1000000" | bc -l | cut -c1-6)}"
rm -f "$dir"/run100.h5 "$dir"/run0.h5
