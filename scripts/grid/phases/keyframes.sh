# scripts/grid/phases/keyframes.sh: the keyframes of the camera path by the gamma rule
# (icgrid keyframes), kept when the list there is valid. Sets keyframes[].
# shellcheck shell=bash

phase_keyframes() {
    # (a) keyframes
    t0=$(now)
    kf=$out/keyframes.txt
    want_keys=$((nkeys < nframes ? nkeys : nframes))
    keys_valid() {
        [[ -s $kf ]] || return 1
        awk -v nf="$nframes" -v want="$want_keys" '
            !/^[0-9]+$/ || $1 + 0 >= nf { bad = 1 } { n++ } END { exit !(n == want && !bad) }' "$kf"
    }
    if keys_valid; then
        ran[keyframes]=0
        skipped[keyframes]=1
    else
        if ! "$icgrid" keyframes -n "$nkeys" "$view_path" >"$kf.tmp.$$" 2>"$out/logs/keyframes.log"; then
            rm -f "$kf.tmp.$$"
            echo "pipeline: keyframes job failed; its log: $out/logs/keyframes.log" >&2
            tail -n 5 "$out/logs/keyframes.log" | sed 's/^/    | /' >&2
            exit 1
        fi
        mv -f "$kf.tmp.$$" "$kf"
        keys_valid || {
            echo "pipeline: icgrid keyframes wrote no valid list of $want_keys frames: $kf" >&2
            exit 1
        }
        ran[keyframes]=1
        skipped[keyframes]=0
    fi
    mapfile -t keyframes <"$kf"
    wall[keyframes]=$(elapsed "$t0" "$(now)")
    echo "keyframes: ${#keyframes[@]} of $nframes frames: ${keyframes[*]}"

}
