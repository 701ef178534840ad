#!/usr/bin/env bash
# all_bench.sh — the "what is on" table in one run: each feature's cost against the stepper alone.
#
#   bench/all_bench.sh [BUILD_DIR] [--million] [--n N]   (from the repository root; BUILD_DIR
#                                   defaults to build/release; ~15 min for N = 10⁴, 10⁵, ~10 more
#                                   for 10⁶; --n: one N)
#
# For N = 10⁴ and 10⁵ (--million adds 10⁶: about 2.5 GB per fleet and long runs) and 1 and 2
# threads it runs the existing benches and collates one row per feature:
#   stepper alone        fleet_bench "held": guidance and control off, commands held (mixed fleet
#                        of the five StarFish configurations; uniform = N × starfish_ctd)
#   control 10 Hz        fleet_bench, guidance + control every 10 steps (dt 0.01 s)
#   control 100 Hz       fleet_bench, every step
#   world every step     fleet_world_bench "every 1, sonar /10" (uniform starfish_ctd, control
#                        10 Hz, altitude, current, collision every step, the sonar every 10th,
#                        the queries inside the step's block loop); its own reference is its
#                        "off" row (the same fleet, no world)
#   world, separate pass the same with the queries in a pass of their own at each query step
#                        ("every 1, separate": the former way, same bits), for before/after
#   navigation, EKF      nav_bench (mixed, control 10 Hz, every lane on the EKF, the DVL at
#                        5 Hz); own ref: its "truth" row. Dead reckoning likewise
#   monitor receive      not a fleet-step row: bench/monitor_bench measures the monitor's
#                        receive rate (states/s); its row goes here when it reports one
#   DDS 10 Hz, no sub    dds_fleet_bench row N (mixed, control 10 Hz, snapshots at 10 Hz of
#                        simulated time built, serialised, no subscriber matched); own ref: A
#   sleeping blocks      sleep_bench "90 % ended, by group" (mixed, control 10 Hz); own ref:
#                        "all active"
# Columns: vehicle-steps/s; "vs stepper": over the stepper alone of the same fleet kind, N and
# threads measured in this run (uniform for the world rows, mixed otherwise); "vs ref": over the
# single-vehicle reference (shoal_fleet_ref_step on one thread, fleet_bench, the same fleet kind
# at the row's control rate; 10 Hz for the rows of the other benches), so per thread it is the
# fleet's speed-up over stepping one vehicle at a time; "vs own": over the
# bench's own reference row, measured next to it; CPU%: process CPU over wall while timing as the
# bench reports it (100 per busy thread), or, where the bench gives none (sleep_bench), over its
# whole run (/usr/bin/time). The machine is shared: the load average is printed, and a row's CPU%
# below 100 × threads means it did not get its cores.
set -euo pipefail
build=build/release
million=0
only=
while [ $# -gt 0 ]; do
    case "$1" in
    --million) million=1 ;;
    --n) only=$2; shift ;;
    -*) echo "usage: bench/all_bench.sh [BUILD_DIR] [--million] [--n N]" >&2; exit 2 ;;
    *) build=$1 ;;
    esac
    shift
done
b=$build/bench
for x in fleet_bench fleet_world_bench dds_fleet_bench sleep_bench nav_bench; do
    [ -x "$b/$x" ] || { echo "all_bench: no $b/$x (build first)" >&2; exit 1; }
done
[ -f vehicle/starfish_ctd.yaml ] || { echo "all_bench: run from the repository root" >&2; exit 1; }
ns="10000 100000"
[ $million = 1 ] && ns="$ns 1000000"
[ -n "$only" ] && ns=$only
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
load() { cut -d' ' -f1 /proc/loadavg; }
# run NAME ARGS...: the bench's output in $tmp/NAME.out, its whole-run CPU% in $tmp/NAME.cpu
run() {
    local name=$1; shift
    /usr/bin/time -f '%P' -o "$tmp/$name.cpu" "$@" >"$tmp/$name.out" 2>&1 ||
        { echo "all_bench: $* failed:" >&2; tail -5 "$tmp/$name.out" >&2; exit 1; }
}
l0=$(load)
start=$(date -u +%Y-%m-%dT%H:%MZ)
for n in $ns; do
    # 3·10⁷ vehicle-steps per fleet_bench point (30 steps a call at 10⁶, where its default of
    # ~10⁶ would be one step a call: a sweep of every lane through memory per step, not what a
    # run of many steps sees) and nav_bench's 2·10⁷ per fleet (200 steps at 10⁵, 20 at 10⁶)
    run "fleet_$n" "$b/fleet_bench" --n "$n" --work 3e7
    run "world_$n" "$b/fleet_world_bench" --n "$n" --reps 2
    for t in 1 2; do
        run "dds_${n}_$t" "$b/dds_fleet_bench" --n "$n" --threads "$t" --seconds 2 --pairs 2 \
            --no-one-thread --rows N
        run "sleep_${n}_$t" "$b/sleep_bench" --n "$n" --threads "$t"
        nsteps=$((20000000 / n))
        [ $nsteps -lt 20 ] && nsteps=20
        run "nav_${n}_$t" "$b/nav_bench" --n "$n" --threads "$t" --steps "$nsteps"
    done
done
l1=$(load)

echo "all_bench: $start, load average $l0 at the start, $l1 at the end; $(grep -m1 -o '[a-z0-9]* kernel' "$tmp/fleet_${ns%% *}.out")"
printf '%-36s %8s %3s %12s %10s %8s %8s %5s\n' "row" "N" "thr" "veh-steps/s" "vs stepper" "vs ref" "vs own" "CPU%"
for n in $ns; do
    for t in 1 2; do
        f=$tmp/fleet_$n.out
        # fleet_bench: fleet N ctlHz thr steps rate RTF B/veh ref x/core %peak CPU%
        get() { awk -v k="$1" -v n="$n" -v c="$2" -v t="$t" '$1==k && $2==n && $3==c && $4==t {print $6, $12, $9}' "$f"; }
        read -r held hcpu _ <<<"$(get mixed held)"
        read -r uheld _ _ <<<"$(get uniform held)"
        read -r _ _ ref10 <<<"$(get mixed 10)"
        read -r _ _ uref10 <<<"$(get uniform 10)"
        row() { # name rate vs_own cpu reference [stepper rate]
            local st=${6:-$held}
            awk -v nm="$1" -v n="$n" -v t="$t" -v r="$2" -v o="$3" -v c="$4" -v f="$5" -v h="$st" \
                'BEGIN { printf "%-36s %8d %3d %12.4g %10.2f %8.2f %8s %5s\n", nm, n, t, r, r / h, r / f, o, c }'
        }
        row "stepper alone (held)" "$held" "-" "$hcpu" "$ref10"
        read -r r c rf <<<"$(get mixed 10)"
        row "control 10 Hz" "$r" "-" "$c" "$rf"
        read -r r c rf <<<"$(get mixed 100)"
        row "control 100 Hz" "$r" "-" "$c" "$rf"
        # fleet_world_bench: N thr mode... wall ns, slowdown, cpu ns, slowdown
        # CPU%: cpu ns over wall ns of the row (100 per busy thread)
        for mode in "every 1, sonar /10" "every 1, separate"; do
            read -r off won wcpu <<<"$(awk -v n="$n" -v t="$t" -v m="$mode" '
                $1==n && $2==t && $3=="off" && $4 ~ /^[0-9.]+$/ { off = $4 }
                $1==n && $2==t && index($0, m) { w = $(NF-3); c = $(NF-1) }
                END { printf "%s %s %.0f\n", off, w, 100 * c / w }' "$tmp/world_$n.out")"
            case $mode in *separate) nm="world every step, separate pass" ;; *) nm="world every step (uniform, 10 Hz)" ;; esac
            row "$nm" "$(awk -v w="$won" 'BEGIN{print 1e9 / w}')" \
                "$(awk -v a="$off" -v w="$won" 'BEGIN{printf "%.2f", a / w}')" "$wcpu" "$uref10" "$uheld"
        done
        # dds_fleet_bench summary: A ... thr wall/sim ...; N + begin/commit, no subscriber thr wall/sim
        read -r a nsub dcpu <<<"$(awk '
            $1=="A" && $2=="stepping" { a = $5 }
            $1=="N" && $2=="+" { w = $7; c = $(NF-2) }
            END { print a, w, c }' "$tmp/dds_${n}_$t.out")"
        row "DDS 10 Hz, no subscriber (10 Hz)" "$(awk -v n="$n" -v w="$nsub" 'BEGIN{print n * 100 / w}')" \
            "$(awk -v a="$a" -v w="$nsub" 'BEGIN{printf "%.2f", a / w}')" "$dcpu" "$ref10"
        # nav_bench: navigation veh-steps/s vs-truth; CPU% of the whole run (/usr/bin/time)
        for mode in ekf dead_reckoning; do
            read -r tr nv <<<"$(awk -v m="$mode" '$1=="truth" { a = $2 } $1==m { b = $2 } END { print a, b }' "$tmp/nav_${n}_$t.out")"
            row "navigation: $mode (10 Hz)" "$nv" "$(awk -v a="$tr" -v b="$nv" 'BEGIN{printf "%.2f", b / a}')" \
                "$(tr -d '%' <"$tmp/nav_${n}_$t.cpu")" "$ref10"
        done
        # monitor receive rate: bench/monitor_bench (states/s, not vehicle-steps/s); its row here
        # once it prints one in this table's terms
        # sleep_bench: all active thr rate 1.00x; 90 % ended, by group thr rate speedup
        read -r act slp <<<"$(awk '
            $1=="all" && $2=="active" { a = $4 }
            /ended, by group/ { s = $7 }
            END { print a, s }' "$tmp/sleep_${n}_$t.out")"
        row "sleeping: 90 % ended by group" "$slp" \
            "$(awk -v a="$act" -v s="$slp" 'BEGIN{printf "%.2f", s / a}')" \
            "$(tr -d '%' <"$tmp/sleep_${n}_$t.cpu")" "$ref10"
    done
done
echo "vs stepper: the row's vehicle-steps/s over the stepper alone (fleet_bench held, mixed; uniform for the world rows) at the same N and threads, this run."
echo "vs ref: over the single-vehicle reference (fleet_bench, one thread, same fleet kind; the row's control rate, 10 Hz for the other benches' rows)."
echo "vs own: over the bench's own reference measured next to it (world: its 'off' row; DDS: row A; navigation: truth; sleeping: all active); > 1 is faster."
echo "CPU%: as the bench reports it while timing; sleeping and navigation: the whole process (/usr/bin/time)."
