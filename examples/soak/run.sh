#!/usr/bin/env bash
# Soak: an async run with 2 actor threads for MINUTES minutes (default 60), sampling
# the process's resident memory, open file descriptors and threads and the run's
# env-step rate every SAMPLE_S seconds (default 60) into OUT.soak.csv. Once the
# replay is full (its transitions grew by less than 1% since the previous sample)
# memory must be flat and the env-step rate stable:
#   rss_slope_mb_per_10min < 1        (least-squares slope of RSS after the fill)
#   rate_ratio in [0.8, 1.25]         (mean env steps/s, second half / first half)
#   fd and thread counts constant     (max - min after the fill)
# Prints those as `key value` lines and exits 1 when one fails.
#   examples/soak/run.sh [MINUTES]
# CONFIG  experiment file (default configs/quickstart.toml: MuJoCo, HO2)
# OUT     run folder (default runs/soak-<date>)
# SETS    further overrides, space-separated section.key=value
# HO2     the ho2 program (default: ./ho2.sh build, then build/bin/ho2)
set -euo pipefail
cd "$(dirname "$0")/../.."
minutes=${1:-60}
sample_s=${SAMPLE_S:-60}
config=${CONFIG:-configs/quickstart.toml}
out=${OUT:-runs/soak-$(date +%Y%m%d-%H%M%S)}
if [ -z "${HO2:-}" ]; then
  ./ho2.sh build
  HO2=build/bin/ho2
fi
sets=(--set runner.mode=async --set runner.actors=2 --set runner.env_steps=1000000000
      --set runner.replay_capacity=100000 --set runner.time_limit_s=$((minutes * 60)))
for s in ${SETS:-}; do sets+=(--set "$s"); done

mkdir -p "$(dirname "$out")"
"$HO2" train "$config" --out "$out" "${sets[@]}" > "$out.log" 2>&1 &
pid=$!
trap 'kill "$pid" 2>/dev/null || true' INT TERM

# The newest metrics row's value of column $1 (empty before the first row).
metric() {
  [ -f "$out/metrics.csv" ] || return 0
  awk -F, -v name="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next }
                        { v = $c } END { print v }' "$out/metrics.csv"
}

echo "minute,rss_mb,fds,threads,env_steps,replay_transitions" > "$out.soak.csv"
start=$(date +%s)
while kill -0 "$pid" 2>/dev/null; do
  sleep "$sample_s"
  kill -0 "$pid" 2>/dev/null || break
  rss_kb=$(awk '/^VmRSS:/ { print $2 }' "/proc/$pid/status")
  threads=$(awk '/^Threads:/ { print $2 }' "/proc/$pid/status")
  fds=$(ls "/proc/$pid/fd" | wc -l)
  awk -v s="$(($(date +%s) - start))" -v rss="$rss_kb" -v fds="$fds" -v th="$threads" -v env="$(metric env_steps)" \
      -v rep="$(metric replay_transitions)" 'BEGIN { printf "%.2f,%.1f,%d,%d,%s,%s\n", s / 60, rss / 1024, fds, th, env, rep }' \
      >> "$out.soak.csv"
  tail -1 "$out.soak.csv"
done
wait "$pid" || { echo "the run failed:"; tail -20 "$out.log"; exit 1; }

# Figures over the samples after the replay filled.
awk -F, '
  NR == 1 { next }
  { n++; minute[n] = $1; rss[n] = $2; fd[n] = $3; th[n] = $4; env[n] = $5; rep[n] = $6 }
  END {
    for (i = 2; i <= n && !full; i++) if (rep[i] < rep[i - 1] * 1.01) full = i
    if (!full || n - full < 3) { print "replay_full_minute none"; print "verdict too_short"; exit 1 }
    for (i = full; i <= n; i++) {
      k++; sx += minute[i]; sy += rss[i]; sxx += minute[i] ^ 2; sxy += minute[i] * rss[i]
      if (i == full || fd[i] > fdmax) fdmax = fd[i]; if (i == full || fd[i] < fdmin) fdmin = fd[i]
      if (i == full || th[i] > thmax) thmax = th[i]; if (i == full || th[i] < thmin) thmin = th[i]
    }
    slope = (k * sxy - sx * sy) / (k * sxx - sx * sx) * 10
    half = full + int((n - full) / 2)
    rate1 = (env[half] - env[full]) / (minute[half] - minute[full])
    rate2 = (env[n] - env[half]) / (minute[n] - minute[half])
    printf "samples %d\nreplay_full_minute %.1f\nrss_mb_at_fill %.1f\nrss_mb_at_end %.1f\n", n, minute[full], rss[full], rss[n]
    printf "rss_slope_mb_per_10min %.3f\nfds_range %d\nthreads_range %d\n", slope, fdmax - fdmin, thmax - thmin
    printf "env_steps_per_s_first_half %.1f\nenv_steps_per_s_second_half %.1f\nrate_ratio %.3f\n", rate1 / 60, rate2 / 60, rate2 / rate1
    ok = slope < 1 && fdmax == fdmin && thmax == thmin && rate2 / rate1 >= 0.8 && rate2 / rate1 <= 1.25
    print "verdict", ok ? "pass" : "fail"
    exit ok ? 0 : 1
  }' "$out.soak.csv"
