# The run whose checkpoint seeds tests/fuzz/fuzz_checkpoint.c (scripts/fuzz.sh runs it from the
# repository root, so the checkpoint names this file by a relative path and its inputs replay
# in any checkout): two StarFish for 3 s, checkpointed at 2 s.
scenario: fuzz_checkpoint
duration_s: 3
groups:
  - name: a
    vehicle: ../../vehicle/starfish_ctd.yaml
    count: 2
    placement: {line: {origin_m: [0, 0, 5], spacing_m: 10}}
    mission: {type: waypoints, waypoints: [[50, 0, 10]]}
